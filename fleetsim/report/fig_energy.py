"""The energy figure: energy bought per season (grid and diesel in one unit) and the CO₂ it emits."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter

from fleetsim.report.results import Results
from fleetsim.report.style import (
    common_notes,
    note,
)
from fleetsim.report.tables import (
    season_means,
    spread,
)


# --------------------------------------------------------------------------- 5. energy
def energy_factors() -> dict[str, float]:
    """The factors of the energy figure: diesel's energy content [kWh/L] from the physics constants (ρ H, L2020
    §2.8), and the CO₂ factors of PE2024 (§3.2.2 and its input table: 2.624 kg per litre burned, grid α g/kWh)."""
    # imported here: the series-hybrid package (and its numba kernels) only when the energy figure is drawn
    from fleetsim.physics.energy import diesel_energy_per_litre_kwh
    from fleetsim.powertrain.series_hybrid import load_parameters
    from fleetsim.refdata.physics_defaults import load_physics_defaults

    d = load_physics_defaults()
    pe = load_parameters()
    rho, h = float(d["diesel_density_kg_per_l"]), float(d["diesel_net_calorific_value_mj_per_kg"])
    return {
        "diesel_density_kg_per_l": rho,
        "diesel_mj_per_kg": h,
        "diesel_kwh_per_l": diesel_energy_per_litre_kwh(rho, h),
        "diesel_co2_kg_per_l": float(pe.diesel_co2_kg_per_l),
        "grid_co2_kg_per_kwh": float(pe.grid_emission_factor_g_per_kwh) / 1000.0,
    }


def energy_table(res: Results, factors: dict[str, float]) -> pd.DataFrame:
    """Per system at its base point, per season means: grid energy and diesel as energy [MWh] and CO₂ [t]."""
    out = []
    for s in res.systems:
        rows = res.base_rows(s)
        if rows.empty:
            continue
        per = season_means(rows, ["grid_energy_kwh", "diesel_l", "wheel_energy_kwh"])
        none = pd.Series(0.0, index=per.index)
        grid = per["grid_energy_kwh"].astype(float).fillna(0.0) if "grid_energy_kwh" in per else none
        diesel = per["diesel_l"].astype(float).fillna(0.0) if "diesel_l" in per else none
        out.append(pd.DataFrame({
            "system": s, "season": per["season"],
            "grid_kwh": grid, "diesel_l": diesel,
            "wheel_mwh": per["wheel_energy_kwh"].astype(float) / 1000.0 if "wheel_energy_kwh" in per else np.nan,
            "grid_mwh": grid / 1000.0, "diesel_mwh": diesel * factors["diesel_kwh_per_l"] / 1000.0,
            "grid_co2_t": grid * factors["grid_co2_kg_per_kwh"] / 1000.0,
            "diesel_co2_t": diesel * factors["diesel_co2_kg_per_l"] / 1000.0,
        }))
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()


def fig_energy(res: Results) -> Figure | None:
    """Per system: the energy bought per season in one unit [MWh] (grid electricity and diesel by its energy
    content, stacked) and the CO₂ it emits [t], means over seasons with the interquartile range of the total."""
    factors = energy_factors()
    table = energy_table(res, factors)
    if table.empty:
        return None
    systems = list(dict.fromkeys(table["system"]))
    table = table.assign(energy_mwh=table["grid_mwh"] + table["diesel_mwh"],
                         co2_t=table["grid_co2_t"] + table["diesel_co2_t"])
    by_system = table.groupby("system", sort=False)
    means = by_system.mean(numeric_only=True).reindex(systems)
    at_wheels = means["wheel_mwh"] / means["energy_mwh"].replace(0.0, np.nan)
    shares = [f"{s} {v:.0%}" for s, v in at_wheels.items() if np.isfinite(v)]
    wheels = f" Share of it that reaches the wheels: {', '.join(shares)}." if shares else ""
    fig = Figure(figsize=(max(7.5, 2.5 + 1.7 * len(systems)), 4.6), layout="constrained")
    axes = fig.subplots(1, 2)
    pos = np.arange(len(systems))
    parts = {  # the total's column, then its sources stacked
        "energy": ("energy_mwh", (("grid_mwh", "grid electricity", "#377eb8"), ("diesel_mwh", "diesel", "#a6761d"))),
        "co2": ("co2_t", (("grid_co2_t", "from grid electricity", "#377eb8"),
                          ("diesel_co2_t", "from diesel", "#a6761d"))),
    }
    for ax, key, ylabel, unit in ((axes[0], "energy", "energy bought [MWh per season]", "MWh"),
                                  (axes[1], "co2", "CO$_2$ [t per season]", "t")):
        total, sources = parts[key]
        bottom = np.zeros(len(systems))
        for col, label, colour in sources:
            vals = means[col].to_numpy(dtype=float)
            if np.any(vals > 0):
                ax.bar(pos, vals, bottom=bottom, width=0.6, color=colour, label=label, edgecolor="white", linewidth=0.5)
            bottom += vals
        spreads = [spread(by_system.get_group(s)[total]) for s in systems]
        q1, q3 = (np.array([sp[i] for sp in spreads], dtype=float) for i in (2, 3))
        ax.errorbar(pos, (q1 + q3) / 2, yerr=(q3 - q1) / 2, fmt="none", ecolor="black", capsize=4, linewidth=1)
        top = float(np.nanmax(np.concatenate([bottom, q3]))) or 1.0
        for i, s in enumerate(systems):
            text = f"{bottom[i]:,.1f} {unit}"
            if key == "energy":
                grid_kwh, diesel_l = means.at[s, "grid_kwh"], means.at[s, "diesel_l"]
                text += (f"\n{grid_kwh:,.0f} kWh" if grid_kwh > 0 else "") + (f"\n{diesel_l:,.0f} L" if diesel_l > 0 else "")
            ax.text(pos[i], max(bottom[i], q3[i]) + 0.02 * top, text, ha="center", va="bottom", fontsize=8)
        ax.set_ylim(0, top * 1.25)
        ax.set_xticks(pos, systems, rotation=0 if len(systems) <= 5 else 30)
        ax.set_ylabel(ylabel)
        ax.yaxis.set_major_formatter(_thousands)
        ax.grid(axis="y", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="upper right", frameon=False)
        ax.set_title("energy bought (one unit for electricity and diesel)" if key == "energy" else "CO$_2$ emitted",
                     fontsize=10)
    fig.suptitle(res.title(f"{res.experiment}: energy and CO$_2$ per season (mean over seasons)"), fontsize=12)
    note(fig, [
        "Bars: mean over seasons, stacked by source; error bars: interquartile range of the total over seasons.",
        f"Diesel counted by its energy content, {factors['diesel_kwh_per_l']:.2f} kWh per litre "
        f"({factors['diesel_density_kg_per_l']:g} kg/L × {factors['diesel_mj_per_kg']:g} MJ/kg); grid electricity at "
        "the meter, charger losses included. This is the energy bought at the farm, not primary energy (the "
        "sources give no primary-energy factor of the grid)." + wheels,
        f"CO$_2$: {factors['diesel_co2_kg_per_l']:.3f} kg per litre of diesel burned and "
        f"{1000 * factors['grid_co2_kg_per_kwh']:.0f} g per grid kWh, the factors of Perez Estevez et al. (2024); "
        "a farm's own grid factor can be far lower or higher (data/series_hybrid/parameters.yaml).",
    ] + common_notes(res, used_base=True))
    return fig


def _thousands_fmt(value: float, _pos: int) -> str:
    return f"{value:,.0f}"


_thousands = FuncFormatter(_thousands_fmt)

