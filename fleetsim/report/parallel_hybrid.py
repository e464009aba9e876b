"""Figures of a parallel-hybrid study results folder (``kind: parallel_hybrid_study``; matplotlib, Agg backend).

:func:`make_study_report` reads only what the run stored — ``variants.parquet`` and ``manifest.json`` (the prices
with their ranges, the tractors' rated power and annual hours, each variant's machine price) — and draws, for each
row crop tractor's best variant (the lowest hybrid LCC), two maps over the engine price × battery price plane of
the book's ranges (B2022 §VI-A-1: 50–300 €/kW × 50–250 €/kWh), like B2022's Fig. 12–13:

- ``lcc_map``: LCC_hyb − LCC_conv [k€], a filled contour with the break-even line (0) drawn;
- ``payback_map``: the payback time of the hybrid against the conventional tractor [years].

Both are recomputed analytically from the stored row: the Capex is linear in the prices (B2022 §VI-A: engine_kw ×
c_e + battery_kwh × c_b + em_rated_kw × c_m + converter_peak_kw × c_pe; the conventional tractor's rated_kw × c_e),
the Opex does not depend on them, the LCC is Eq. 7 (:func:`fleetsim.economics.life_cycle_cost`) over the service
life / the annual hours, the payback :func:`fleetsim.economics.payback_years`.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from numpy.typing import ArrayLike  # noqa: E402

from fleetsim.economics import life_cycle_cost, payback_years  # noqa: E402

KIND = "parallel_hybrid_study"
#: The tractors whose maps are drawn (B2022 draws its price maps for the row crop tractors).
MAP_TRACTORS: tuple[str, ...] = ("row_crop_medium", "row_crop_heavy")
#: Grid points per axis of the maps.
MAP_POINTS = 61


def is_study_results(out_dir: Path) -> bool:
    """A parallel-hybrid study results folder: ``variants.parquet`` and a manifest of that kind."""
    out_dir = Path(out_dir)
    if not ((out_dir / "variants.parquet").is_file() and (out_dir / "manifest.json").is_file()):
        return False
    try:
        return json.loads((out_dir / "manifest.json").read_text(encoding="utf-8")).get("kind") == KIND
    except (OSError, ValueError):
        return False


@dataclass(frozen=True)
class PriceMapInputs:
    """What the maps of one variant need: its sizes [kW, kWh], Opex [€/year], the conventional tractor, the
    fixed prices and the finance terms."""

    tractor: str
    variant: str
    engine_kw: float
    battery_kwh: float
    em_rated_kw: float
    converter_peak_kw: float
    opex_eur_per_year: float
    rated_kw: float
    conventional_opex_eur_per_year: float
    motor_per_kw: float
    converter_per_kw: float
    discount_rate: float
    years: float

    @classmethod
    def from_stored(cls, row: pd.Series, manifest: dict[str, Any]) -> PriceMapInputs:
        """From a row of ``variants.parquet`` and the run's ``manifest.json``."""
        prices = manifest["prices"]
        tractor = manifest["tractors"][row["tractor"]]
        motor = next(v["motor_per_kw"] for v in manifest["variants"]
                     if v["tractor"] == row["tractor"] and v["variant"] == row["variant"])
        return cls(str(row["tractor"]), str(row["variant"]), float(row["engine_kw"]), float(row["battery_kwh"]),
                   float(row["em_rated_kw"]), float(row["converter_peak_kw"]), float(row["opex_eur_per_year"]),
                   float(tractor["rated_kw"]), float(row["conventional_opex_eur_per_year"]), float(motor),
                   float(prices["components.power_electronics_per_kw"]["value"]),
                   float(prices["finance.discount_rate"]["value"]),
                   float(prices["finance.service_life_h"]["value"]) / float(tractor["hours_per_year"]))

    def capex_eur(self, engine_per_kw: ArrayLike, battery_per_kwh: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Capex of the hybrid and of the conventional tractor [€] at the given engine [€/kW] and battery [€/kWh]
        prices (B2022 §VI-A)."""
        ce = np.asarray(engine_per_kw, dtype=float)
        cb = np.asarray(battery_per_kwh, dtype=float)
        hybrid = (self.engine_kw * ce + self.battery_kwh * cb + self.em_rated_kw * self.motor_per_kw
                  + self.converter_peak_kw * self.converter_per_kw)
        return hybrid, self.rated_kw * ce + 0.0 * cb

    def lcc_difference_eur(self, engine_per_kw: ArrayLike, battery_per_kwh: ArrayLike) -> np.ndarray:
        """LCC_hyb − LCC_conv [€] (Eq. 7; < 0: the hybrid costs less over its life)."""
        hybrid, conventional = self.capex_eur(engine_per_kw, battery_per_kwh)
        return (life_cycle_cost(hybrid, self.opex_eur_per_year, self.discount_rate, self.years)
                - life_cycle_cost(conventional, self.conventional_opex_eur_per_year, self.discount_rate, self.years))

    def payback_years(self, engine_per_kw: ArrayLike, battery_per_kwh: ArrayLike) -> np.ndarray:
        """The hybrid's payback time against the conventional tractor [years] (0: no dearer to buy; inf: never)."""
        hybrid, conventional = self.capex_eur(engine_per_kw, battery_per_kwh)
        return payback_years(hybrid, self.opex_eur_per_year, conventional, self.conventional_opex_eur_per_year,
                             self.discount_rate)


def best_variants(variants: pd.DataFrame, tractors: Sequence[str] = MAP_TRACTORS) -> pd.DataFrame:
    """Each of ``tractors``' variant with the lowest LCC (in the order of ``tractors``; a tractor not studied is
    left out)."""
    rows = [variants.loc[variants.loc[variants["tractor"] == t, "lcc_eur"].idxmin()]
            for t in tractors if (variants["tractor"] == t).any()]
    return pd.DataFrame(rows)


def price_axes(manifest: dict[str, Any], n: int = MAP_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """The engine [€/kW] and battery [€/kWh] prices of the maps: the book's ranges (its value alone without one)."""
    axes = []
    for entry in ("components.engine_per_kw", "components.battery_per_kwh"):
        p = manifest["prices"][entry]
        low = p["low"] if p["low"] is not None else p["value"]
        high = p["high"] if p["high"] is not None else p["value"]
        axes.append(np.linspace(low, high, n) if high > low else np.array([low]))
    return axes[0], axes[1]


def _standard(manifest: dict[str, Any]) -> tuple[float, float]:
    prices = manifest["prices"]
    return prices["components.engine_per_kw"]["value"], prices["components.battery_per_kwh"]["value"]


def plot_lcc_map(inputs: Sequence[PriceMapInputs], manifest: dict[str, Any], path: Path) -> Path:
    """ΔLCC = LCC_hyb − LCC_conv [k€] over engine × battery price, the 0 line and the standard prices marked."""
    ce, cb = price_axes(manifest)
    e, b = np.meshgrid(ce, cb)
    fig, axes = plt.subplots(1, len(inputs), figsize=(5.6 * len(inputs), 4.6), squeeze=False)
    for ax, m in zip(axes[0], inputs, strict=True):
        d = m.lcc_difference_eur(e, b) / 1e3
        span = max(float(np.abs(d).max()), 1e-9)
        filled = ax.contourf(e, b, d, levels=np.linspace(-span, span, 21), cmap="RdBu_r")
        if d.min() < 0.0 < d.max():
            zero = ax.contour(e, b, d, levels=[0.0], colors="black", linewidths=1.4)
            ax.clabel(zero, fmt="ΔLCC = 0", fontsize=8)
        fig.colorbar(filled, ax=ax, label="LCC hybrid − conventional [k€]")
        _mark_standard(ax, manifest)
        ax.set_title(f"{m.tractor}, {m.variant}: ΔLCC over {m.years:.1f} years")
        ax.set_xlabel("engine price [€/kW]")
        ax.set_ylabel("battery price [€/kWh]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_payback_map(inputs: Sequence[PriceMapInputs], manifest: dict[str, Any], path: Path) -> Path:
    """The payback time [years] over engine × battery price, capped at the service life (beyond: it does not pay
    back within the tractor's life, or never)."""
    ce, cb = price_axes(manifest)
    e, b = np.meshgrid(ce, cb)
    fig, axes = plt.subplots(1, len(inputs), figsize=(5.6 * len(inputs), 4.6), squeeze=False)
    for ax, m in zip(axes[0], inputs, strict=True):
        pbt = np.minimum(m.payback_years(e, b), m.years * 1.0001)
        filled = ax.contourf(e, b, pbt, levels=np.linspace(0.0, m.years, 13), cmap="viridis_r", extend="max")
        if pbt.max() > 0.0:
            lines = ax.contour(e, b, pbt, levels=[0.5, 1, 2, 5], colors="white", linewidths=0.7)
            ax.clabel(lines, fmt="%g y", fontsize=7)
        fig.colorbar(filled, ax=ax, label=f"payback [years] (≥ {m.years:.1f}: not within the service life)")
        _mark_standard(ax, manifest)
        ax.set_title(f"{m.tractor}, {m.variant}: payback time")
        ax.set_xlabel("engine price [€/kW]")
        ax.set_ylabel("battery price [€/kWh]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _mark_standard(ax: Any, manifest: dict[str, Any]) -> None:
    ce, cb = _standard(manifest)
    ax.plot([ce], [cb], marker="*", ms=11, color="gold", mec="black", ls="none", label="standard prices")
    ax.legend(loc="upper right", fontsize=7)


def make_study_report(out_dir: Path, *, formats: Sequence[str] = ("png",),
                      progress: Callable[[str], None] | None = None) -> list[Path]:  # fmt: skip
    """Draw ``lcc_map`` and ``payback_map`` of a study results folder into ``<out_dir>/figures/``; returns the
    written files (none when the study has no row crop tractor)."""
    out_dir = Path(out_dir)
    manifest = json.loads((out_dir / "manifest.json").read_text(encoding="utf-8"))
    variants = pd.read_parquet(out_dir / "variants.parquet")
    inputs = [PriceMapInputs.from_stored(row, manifest) for _, row in best_variants(variants).iterrows()]
    if not inputs:
        return []
    figdir = out_dir / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    if progress is not None:
        progress(f"drawing figures into {figdir} …")
    written = []
    for stem, draw in (("lcc_map", plot_lcc_map), ("payback_map", plot_payback_map)):
        for fmt in formats:
            written.append(draw(inputs, manifest, figdir / f"{stem}.{fmt}"))
        if progress is not None:
            progress(f"drew {stem}")
    return written
