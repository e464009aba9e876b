"""Exhaustive sizing search of the series-hybrid powertrain (PE2024 §3.2.2, Eq. 14, 20; SPEC §12.3).

Every configuration of the grid (P_ICE × P_GEN × E_bat × G) is checked against the feasibility rules
(a) P_GEN + 2 E_bat ≥ P_EM, (b) V ≤ V_allowed, (c) |P_GEN − P_ICE| ≤ 20 % of P_ICE; each feasible one gets its
optimal control by the DP on the duty cycle, and J_global = J_control,day × days × years + J_components
(Eq. 14). Infeasible configurations are kept, flagged with the rules they break. Configurations run in
parallel in a process pool; the output order is the grid order whatever the completion order.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any

import numpy as np

from fleetsim.powertrain.series_hybrid import costs, references
from fleetsim.powertrain.series_hybrid.dp import DPResult, solve_dp
from fleetsim.powertrain.series_hybrid.model import (
    DutyCycle,
    SeriesHybridConfig,
    SeriesHybridParameters,
    control_outcomes,
    ice_start_fuel_g,
)

#: Names of the feasibility rules as they appear in ``infeasible_reason``.
RULE_POWER = "a_power"  # P_GEN + 2 E_bat < P_EM
RULE_VOLUME = "b_volume"  # V > V_allowed
RULE_MISMATCH = "c_ice_generator_mismatch"  # |P_GEN − P_ICE| > 20 % of P_ICE
RULE_DP = "dp_no_feasible_control"  # the DP finds no admissible control sequence

#: Parameters that do not enter the DP (component costs, shares, lifetime, CO₂ factor of diesel): a sweep
#: over one of them reuses the DP results of the base case.
DP_INDEPENDENT_FIELDS: frozenset[str] = frozenset(
    {
        "battery_cost_eur_per_kwh",
        "ice_cost_eur_per_kw",
        "generator_cost_eur_per_kw",
        "generator_cost_fixed_eur",
        "em_cost_factor",
        "powertrain_share_hybrid",
        "powertrain_share_traditional",
        "powertrain_share_electric",
        "days_per_year",
        "years",
        "diesel_co2_kg_per_l",
        "volume_allowed_m3",
        "ice_volume_kw_per_m3",
        "machine_volume_kw_per_l_a",
        "machine_volume_kw_per_l_b",
        "battery_volume_kwh_per_m3",
        "sizing_max_power_mismatch",
        "sizing_min_battery_c_rate_for_em",
        "traditional_fuel_l_per_day",
        "traditional_powertrain_efficiency",
        "electric_powertrain_efficiency",
        "electric_battery_margin",
    }
)


@dataclass(frozen=True)
class SizingGrid:
    """The candidate sizes (PE2024 §4.1)."""

    ice_kw: tuple[float, ...]
    generator_kw: tuple[float, ...]
    battery_kwh: tuple[float, ...]
    gear_ratio: tuple[float, ...]

    @classmethod
    def from_parameters(cls, params: SeriesHybridParameters) -> SizingGrid:
        """The grid of ``parameters.yaml`` (``sizing_*``)."""
        return cls(
            tuple(params.sizing_ice_kw),
            tuple(params.sizing_generator_kw),
            tuple(params.sizing_battery_kwh),
            tuple(params.sizing_gear_ratio),
        )

    def configurations(self, em_kw: float) -> list[SeriesHybridConfig]:
        """Every combination, in the order ICE, generator, battery, gear ratio (the last varies fastest)."""
        return [
            SeriesHybridConfig(ice_kw=float(i), generator_kw=float(g), battery_kwh=float(b), gear_ratio=float(r), em_kw=em_kw)
            for i, g, b, r in itertools.product(self.ice_kw, self.generator_kw, self.battery_kwh, self.gear_ratio)
        ]

    @property
    def size(self) -> int:
        """Number of configurations."""
        return len(self.ice_kw) * len(self.generator_kw) * len(self.battery_kwh) * len(self.gear_ratio)


def violated_rules(config: SeriesHybridConfig, params: SeriesHybridParameters) -> tuple[str, ...]:
    """The feasibility rules of PE2024 §3.2.2 step 1 that a configuration breaks (empty if feasible).

    (a) P_GEN + c E_bat > P_EM with c = 2 h⁻¹ (2C), strictly higher as the paper says (SPEC §12.3: 60 kW + 2 × 10 kWh
    = 80 kW breaks it); (b) V_ICE + V_GEN + V_EM + V_BAT ≤ V_allowed (Table 6); (c) |P_GEN − P_ICE| ≤ 20 % of P_ICE
    (the paper does not say of which; the ICE drives the generator). A relative tolerance of 1e-9 absorbs round-off
    at the limits (e.g. 60 vs 50 kW is exactly 20 %; 80 kW is equality, not above, whatever the last bit).
    """
    broken = []
    if config.generator_kw + params.sizing_min_battery_c_rate_for_em * config.battery_kwh <= config.em_kw * (1 + 1e-9):
        broken.append(RULE_POWER)
    if costs.hybrid_volume_m3(config, params) > params.volume_allowed_m3 * (1 + 1e-9):
        broken.append(RULE_VOLUME)
    if abs(config.generator_kw - config.ice_kw) > params.sizing_max_power_mismatch * config.ice_kw * (1 + 1e-9):
        broken.append(RULE_MISMATCH)
    return tuple(broken)


@dataclass(frozen=True)
class DailyControl:
    """The DP outcome of one configuration on the day's cycle (what a sweep can reuse)."""

    feasible: bool
    j_control_day_eur: float
    fuel_eur_day: float
    electricity_eur_day: float
    drivability_eur_day: float
    penalty_eur_day: float
    fuel_l_per_day: float
    grid_kwh_per_day: float
    soc_end: float
    ice_starts: int

    @classmethod
    def from_dp(cls, r: DPResult) -> DailyControl:
        return cls(
            feasible=r.feasible,
            j_control_day_eur=r.j_control_eur,
            fuel_eur_day=r.fuel_eur,
            electricity_eur_day=r.electricity_eur,
            drivability_eur_day=r.drivability_eur,
            penalty_eur_day=r.penalty_eur,
            fuel_l_per_day=r.fuel_l,
            grid_kwh_per_day=r.grid_kwh,
            soc_end=float(r.soc[-1]) if r.feasible else math.nan,
            ice_starts=r.ice_starts,
        )


def solve_configuration(
    config: SeriesHybridConfig, cycle: DutyCycle, params: SeriesHybridParameters, soc_step: float
) -> DPResult:
    """The DP of one configuration on the cycle (PE2024 §3.2.2 steps 2–3)."""
    outcomes = control_outcomes(config, cycle, params)
    return solve_dp(
        outcomes, config.battery_kwh, params, soc_step=soc_step, start_fuel_g=ice_start_fuel_g(config, params)
    )


def configuration_row(
    config: SeriesHybridConfig, params: SeriesHybridParameters, control: DailyControl | None
) -> dict[str, Any]:
    """One row of ``configurations.parquet`` (SPEC §13.1) from the rules and the DP outcome.

    ``j_control_eur`` is the lifetime control cost J_control,day × days × years (so that
    j_total = j_control + j_components); ``j_control_day_eur`` the day's. Infeasible rows have
    ``j_total_eur`` = ∞ (PE2024: P = ∞) and NaN for what was not computed.
    """
    broken = list(violated_rules(config, params))
    if control is not None and not control.feasible:
        broken.append(RULE_DP)
    lifetime_days = params.days_per_year * params.years
    j_comp = costs.hybrid_j_components_eur(config, params)
    nan = math.nan
    ok = not broken
    have = control is not None and control.feasible
    j_control = control.j_control_day_eur * lifetime_days if have else nan
    return {
        "ice_kw": config.ice_kw,
        "generator_kw": config.generator_kw,
        "battery_kwh": config.battery_kwh,
        "gear_ratio": config.gear_ratio,
        "feasible": ok,
        "infeasible_reason": ",".join(broken),
        "volume_m3": costs.hybrid_volume_m3(config, params),
        "j_total_eur": j_control + j_comp if ok else math.inf,
        "j_control_eur": j_control,
        "j_components_eur": j_comp,
        "fuel_l_per_day": control.fuel_l_per_day if have else nan,
        "grid_kwh_per_day": control.grid_kwh_per_day if have else nan,
        "co2_t_lifetime": (
            references.lifetime_co2_t(control.fuel_l_per_day, control.grid_kwh_per_day, params) if have else nan
        ),
        "j_control_day_eur": control.j_control_day_eur if have else nan,
        "fuel_eur_day": control.fuel_eur_day if have else nan,
        "electricity_eur_day": control.electricity_eur_day if have else nan,
        "drivability_eur_day": control.drivability_eur_day if have else nan,
        "penalty_eur_day": control.penalty_eur_day if have else nan,
        "soc_end": control.soc_end if have else nan,
        "ice_starts": control.ice_starts if have else 0,
    }


# ------------------------------------------------------------------------------------ the process pool
_WORKER_STATE: dict[str, Any] = {}


def _init_worker(cycle: DutyCycle, params: SeriesHybridParameters, soc_step: float) -> None:
    _WORKER_STATE.update(cycle=cycle, params=params, soc_step=soc_step)


def _solve_in_worker(index: int, config: SeriesHybridConfig) -> tuple[int, DailyControl]:
    s = _WORKER_STATE
    return index, DailyControl.from_dp(solve_configuration(config, s["cycle"], s["params"], s["soc_step"]))


def solve_daily_controls(
    configs: Sequence[SeriesHybridConfig],
    cycle: DutyCycle,
    params: SeriesHybridParameters,
    soc_step: float,
    *,
    workers: int | None = None,
    on_done: Callable[[int], None] | None = None,
) -> list[DailyControl]:
    """The DP outcome of every configuration, in the order given.

    Parameters
    ----------
    workers
        Processes; ``None`` = all cores; 1 = in this process (no pool).
    on_done
        Called with the number of configurations finished so far (for a progress bar).
    """
    n_workers = (os.cpu_count() or 1) if workers is None else max(1, int(workers))
    results: list[DailyControl | None] = [None] * len(configs)
    if n_workers == 1 or len(configs) <= 1:
        for i, config in enumerate(configs):
            results[i] = DailyControl.from_dp(solve_configuration(config, cycle, params, soc_step))
            if on_done:
                on_done(i + 1)
    else:
        with ProcessPoolExecutor(
            max_workers=min(n_workers, len(configs)), initializer=_init_worker, initargs=(cycle, params, soc_step)
        ) as pool:
            futures = [pool.submit(_solve_in_worker, i, c) for i, c in enumerate(configs)]
            for done, future in enumerate(as_completed(futures), start=1):
                i, control = future.result()
                results[i] = control
                if on_done:
                    on_done(done)
    return [r for r in results if r is not None]


@dataclass(frozen=True)
class SizingResult:
    """Every configuration's row (grid order) and the index of the optimum (``None`` if none is feasible)."""

    rows: list[dict[str, Any]]
    optimum_index: int | None
    controls: dict[SeriesHybridConfig, DailyControl]

    @property
    def optimum(self) -> dict[str, Any] | None:
        """The row of the minimum J_total among feasible configurations."""
        return None if self.optimum_index is None else self.rows[self.optimum_index]


def run_sizing(
    cycle: DutyCycle,
    params: SeriesHybridParameters,
    grid: SizingGrid,
    soc_step: float,
    *,
    workers: int | None = None,
    reuse: dict[SeriesHybridConfig, DailyControl] | None = None,
    on_done: Callable[[int, int], None] | None = None,
) -> SizingResult:
    """PE2024's two-level optimisation: the rules, the DP of each feasible configuration, Eq. 14.

    Parameters
    ----------
    reuse
        DP outcomes already known (a sweep over a DP-independent parameter); only the others are solved.
    on_done
        Called with (finished, to solve).
    """
    configs = grid.configurations(params.em_rated_kw)
    known = dict(reuse or {})
    to_solve = [c for c in configs if not violated_rules(c, params) and c not in known]
    solved = solve_daily_controls(
        to_solve, cycle, params, soc_step, workers=workers,
        on_done=(lambda k: on_done(k, len(to_solve))) if on_done else None,
    )  # fmt: skip
    known.update(zip(to_solve, solved))
    rows = [configuration_row(c, params, known.get(c) if not violated_rules(c, params) else None) for c in configs]
    j = np.array([r["j_total_eur"] if r["feasible"] else np.inf for r in rows])
    best = int(np.argmin(j)) if np.isfinite(j).any() else None
    return SizingResult(rows=rows, optimum_index=best, controls=known)


def reference_rows(params: SeriesHybridParameters) -> dict[str, dict[str, Any]]:
    """The traditional and all-electric references (PE2024 §3.1.1, §3.2.2) as summary dicts."""
    out = {}
    for ref in (references.traditional_reference(params), references.electric_reference(params)):
        d = ref.as_dict()
        out[str(d.pop("name"))] = d
    return out


def sweep_points(sweep: dict[str, Iterable[float]]) -> list[tuple[str, float]]:
    """One-at-a-time sweep points (parameter name, value), in the order given."""
    return [(name, float(v)) for name, values in sweep.items() for v in values]


def run_sweep(
    cycle: DutyCycle,
    params: SeriesHybridParameters,
    grid: SizingGrid,
    sweep: dict[str, Sequence[float]],
    soc_step: float,
    *,
    workers: int | None = None,
    base: SizingResult | None = None,
    on_point: Callable[[str, float], None] | None = None,
) -> list[dict[str, Any]]:
    """PE2024's sensitivity study, one input at a time: the best architecture at every value.

    Each point re-runs the sizing with the parameter replaced (the DP results of ``base`` are reused when the
    parameter does not enter the DP). Rows: ``parameter``, ``value``, the hybrid optimum (sizes, J, CO₂),
    the traditional and electric J and CO₂, and ``best`` (the architecture of least J_total).
    """
    rows = []
    for name, value in sweep_points(sweep):
        if on_point:
            on_point(name, value)
        p = dataclasses.replace(params, **{name: value})
        reuse = base.controls if base is not None and name in DP_INDEPENDENT_FIELDS else None
        result = run_sizing(cycle, p, grid, soc_step, workers=workers, reuse=reuse)
        rows.append(sweep_row(name, value, result, p))
    return rows


def sweep_row(name: str, value: float, result: SizingResult, params: SeriesHybridParameters) -> dict[str, Any]:
    """One row of ``sweep.parquet``: the point, the hybrid optimum (sizes, J, CO₂), the traditional and electric
    J and CO₂ under ``params`` (the point's parameters), and ``best`` (the architecture of least J_total)."""
    refs = reference_rows(params)
    opt = result.optimum
    row: dict[str, Any] = {"parameter": name, "value": value}
    for key in ("ice_kw", "generator_kw", "battery_kwh", "gear_ratio", "j_total_eur", "co2_t_lifetime",
                "fuel_l_per_day", "grid_kwh_per_day"):  # fmt: skip
        row[f"hybrid_{key}"] = opt[key] if opt else math.nan
    for ref_name, ref in refs.items():
        row[f"{ref_name}_j_total_eur"] = ref["j_total_eur"]
        row[f"{ref_name}_co2_t_lifetime"] = ref["co2_t_lifetime"]
    candidates = {"hybrid": row["hybrid_j_total_eur"], **{k: v["j_total_eur"] for k, v in refs.items()}}
    row["best"] = min(candidates, key=lambda k: candidates[k] if math.isfinite(candidates[k]) else math.inf)
    return row
