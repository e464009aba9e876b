"""Timing figures of the series-hybrid DP and sizing search (SPEC §15; ``fleetsim bench`` prints them).

The functions return numbers and print nothing. Wall-clock times depend on the machine and its load.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from fleetsim.powertrain.series_hybrid.duty_cycle import generate_vineyard_day
from fleetsim.powertrain.series_hybrid.dp import solve_dp
from fleetsim.powertrain.series_hybrid.model import (
    SeriesHybridConfig,
    control_outcomes,
    ice_start_fuel_g,
    load_parameters,
)
from fleetsim.powertrain.series_hybrid.sizing import SizingGrid, run_sizing

#: The configuration timed by :func:`bench_dp` (a mid-grid, feasible one).
BENCH_CONFIG = SeriesHybridConfig(ice_kw=50.0, generator_kw=50.0, battery_kwh=40.0, gear_ratio=0.25)


def bench_dp(
    soc_steps: Sequence[float] = (0.05, 0.01, 0.001),
    *,
    seed: int = 2024,
    config: SeriesHybridConfig = BENCH_CONFIG,
    repeats: int = 1,
) -> dict[str, float]:
    """Wall time of one DP solve (backward + forward) of the generated 8-h day per SoC grid [s].

    Returns
    -------
    dict
        ``dp_cycle_s_<step>`` (best of ``repeats``) for every step, ``control_outcomes_s`` (the model's
        SoC-independent outcomes, computed once and not included) and ``dp_cycle_steps``.
    """
    params = load_parameters()
    cycle = generate_vineyard_day(seed, params)
    t0 = time.perf_counter()
    outcomes = control_outcomes(config, cycle, params)
    out: dict[str, float] = {"control_outcomes_s": time.perf_counter() - t0, "dp_cycle_steps": float(len(cycle.time_s))}
    start = ice_start_fuel_g(config, params)
    # the process's first solve loads numba's compiled kernels (~0.6 s once): not part of a solve's time
    solve_dp(outcomes, config.battery_kwh, params, soc_step=max(soc_steps), start_fuel_g=start)
    for step in soc_steps:
        best = float("inf")
        for _ in range(max(1, repeats)):
            t0 = time.perf_counter()
            solve_dp(outcomes, config.battery_kwh, params, soc_step=step, start_fuel_g=start)
            best = min(best, time.perf_counter() - t0)
        out[f"dp_cycle_s_{step:g}"] = best
    return out


def bench_sizing(soc_step: float = 0.01, workers: int | None = None, *, seed: int = 2024) -> float:
    """Wall time of the full sizing search (648 configurations of PE2024 §4.1) on the generated day [s]."""
    params = load_parameters()
    cycle = generate_vineyard_day(seed, params)
    t0 = time.perf_counter()
    run_sizing(cycle, params, SizingGrid.from_parameters(params), soc_step, workers=workers)
    return time.perf_counter() - t0
