"""Benchmarks (SPEC §15): measured figures with stable names; never a pass/fail test.

Figures (``fleetsim bench --json FILE`` writes them):

- ``scenario_year_ms_median`` per system of the base case under its model profile (``lagnelov2020``;
  ``..._physical``: under ``physical``): wall time of the DES of one scenario-year, the season's soil/workability
  precomputed (it is shared by every system of a season; its own time is ``season_soil_ms_median``), and
  ``scenario_year_timeouts_median``: the same × the raw SimPy timeout rate of the run (SimPy-timeout equivalents);
- ``events_per_s``: SimPy events processed by the base-case DES per second, ``raw_simpy_timeouts_per_s``: bare
  ``env.timeout`` throughput measured in the same process, and their ratio ``event_ratio``;
- ``table3_wall_s``: wall time of the Table 3 factorial on all cores — measured in full with ``full=True``, else
  on a stated sample of seasons and extrapolated (``table3_extrapolated``);
- ``dp_cycle_s`` per SoC grid and ``sizing_wall_s`` for the series-hybrid DP and sizing;
- ``peak_rss_mb``: peak resident memory of this process and its worker processes (``peak_rss_mb_after``: the peak
  so far after each part, to tell which part set it).
"""

from __future__ import annotations

import logging
import resource
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import simpy

from fleetsim.paths import EXPERIMENTS_DIR
from fleetsim.powertrain.series_hybrid.model import SeriesHybridConfig

log = logging.getLogger(__name__)

__all__ = ["TARGETS", "bench_base_case", "bench_dp", "bench_sizing", "bench_table3", "format_figures", "peak_rss_mb",
           "raw_simpy_timeouts_per_s", "run_all"]

#: The SPEC §15 targets (2 cores; the scenario-year ones in SimPy-timeout equivalents), printed beside the figures;
#: a key "name[part]" sets the target of one part of a figure (the diesel systems' scenario-years).
TARGETS = {
    "scenario_year_timeouts_median": ("≤", 10_000.0),
    "scenario_year_timeouts_median[Diesel-24]": ("≤", 3_000.0),
    "scenario_year_timeouts_median[Diesel-10]": ("≤", 3_000.0),
    "event_ratio": ("≥", 0.5),
    "table3_wall_s": ("≤", 600.0),
    "dp_cycle_s_0.01": ("≤", 0.5),
    "sizing_wall_s": ("≤", 120.0),
    "peak_rss_mb": ("≤", 1024.0),
}


def raw_simpy_timeouts_per_s(n_timeouts: int = 200_000, n_processes: int = 4) -> float:
    """Throughput of bare ``yield env.timeout(1)`` loops in plain SimPy [events/s]."""
    per = n_timeouts // n_processes

    def loop(env: simpy.Environment):
        for _ in range(per):
            yield env.timeout(1.0)

    env = simpy.Environment()
    for _ in range(n_processes):
        env.process(loop(env))
    t0 = time.perf_counter()
    env.run()
    return per * n_processes / (time.perf_counter() - t0)


def _base_case_times(exp, seasons) -> tuple[dict[str, float], float, int, float]:
    """Median DES time per scenario-year per system [ms], median soil time [ms], events and DES seconds."""
    from fleetsim.config.experiment import expand_points
    from fleetsim.inputs.soil import season_soil
    from fleetsim.sim.scenario import run_scenario_year

    points = expand_points(exp)
    soil_ms = []
    soils: dict[tuple[str, int], Any] = {}  # per farm soil settings (a model profile may change them) and season
    for p in points:
        key = p.farm.soil_model.model_dump_json()
        for i, s in enumerate(seasons):
            if (key, i) not in soils:
                t0 = time.perf_counter()
                soils[(key, i)] = season_soil(p.farm, s)
                soil_ms.append((time.perf_counter() - t0) * 1e3)
    per_system: dict[str, float] = {}
    events = 0
    des_s = 0.0
    for p in points:
        key = p.farm.soil_model.model_dump_json()
        times = []
        run_scenario_year(p.farm, p.system, seasons[0], soil=soils[(key, 0)], model=p.model)  # warm the caches
        for i, s in enumerate(seasons):
            t0 = time.perf_counter()
            res = run_scenario_year(p.farm, p.system, s, soil=soils[(key, i)], model=p.model)
            dt = time.perf_counter() - t0
            times.append(dt)
            events += res.events
            des_s += dt
        per_system[p.system.name] = statistics.median(times) * 1e3
    return per_system, statistics.median(soil_ms), events, des_s


def bench_base_case(n_seasons: int | None = 10, experiment: Path | None = None, weather: Path | None = None) -> dict[str, Any]:
    """DES time per scenario-year per system and events per second on the base case, under its own model profile
    (``lagnelov2020``) and under ``physical``; each time also × the raw SimPy timeout rate of the same process
    (``_timeouts``: the cost in SimPy-timeout equivalents, which moves less than seconds on a shared machine)."""
    from fleetsim.config.experiment import Experiment, load_experiment
    from fleetsim.weather.dataset import WeatherDataset

    exp = load_experiment(experiment or EXPERIMENTS_DIR / "uppsala_base.yaml", weather_override=weather)
    seasons = WeatherDataset.load(exp.weather_path).select(exp.spec.seasons)
    if n_seasons is not None:
        seasons = seasons[:n_seasons]
    per_system, soil_ms, events, des_s = _base_case_times(exp, seasons)
    physical = Experiment(exp.spec.model_copy(update={"model_profile": "physical"}), exp.path, exp.farm,
                          exp.farm_path, exp.weather_path)
    per_physical, _, _, _ = _base_case_times(physical, seasons)
    raw = raw_simpy_timeouts_per_s()
    eps = events / des_s
    return {
        "n_seasons": len(seasons),
        "model_profile": exp.spec.model_profile,
        "scenario_year_ms_median": per_system,
        "scenario_year_timeouts_median": {k: v / 1e3 * raw for k, v in per_system.items()},
        "scenario_year_ms_median_physical": per_physical,
        "scenario_year_timeouts_median_physical": {k: v / 1e3 * raw for k, v in per_physical.items()},
        "season_soil_ms_median": soil_ms,
        "events_per_s": eps,
        "raw_simpy_timeouts_per_s": raw,
        "event_ratio": eps / raw,
    }


def bench_table3(full: bool = False, sample_seasons: int = 1, workers: int | None = None, progress: bool = False) -> dict[str, Any]:
    """Wall time of the Table 3 factorial on the local process pool (all cores by default).

    Without ``full`` only the first ``sample_seasons`` seasons are run for every sweep point; the full 30-season
    time is extrapolated linearly in the number of scenario-years (a scenario-year's cost does not depend on how
    many others run).
    """
    from fleetsim.batch import plan_batch, run_batch

    path = EXPERIMENTS_DIR / "table3_sweep.yaml"
    with tempfile.TemporaryDirectory(prefix="fleetsim-bench-") as tmp:
        full_plan = plan_batch(path, out=Path(tmp) / "full", resume=False)
        n_full = len(full_plan.scenarios)
        if full:
            plan = full_plan
        else:
            labels = [s.label for _, s in full_plan.weather.seasons][:sample_seasons]
            plan = plan_batch(path, out=Path(tmp) / "sample", seasons=",".join(labels), resume=False)
        t0 = time.perf_counter()
        outcome = run_batch(plan, executor="local", workers=workers, progress=progress)
        wall = time.perf_counter() - t0
    n = len(plan.scenarios)
    return {
        "table3_scenario_years": n_full,
        "table3_sample_scenario_years": n,
        "table3_sample_wall_s": wall,
        "table3_wall_s": wall if full else wall * n_full / n,
        "table3_extrapolated": not full,
        "table3_errors": outcome.n_error,
    }


#: The configuration timed by :func:`bench_dp` (a mid-grid, feasible one).
BENCH_CONFIG = SeriesHybridConfig(ice_kw=50.0, generator_kw=50.0, battery_kwh=40.0, gear_ratio=0.25)


def bench_dp(
    soc_steps: Sequence[float] = (0.05, 0.01, 0.001),
    *,
    seed: int = 2024,
    config: SeriesHybridConfig | None = None,
    repeats: int = 1,
) -> dict[str, float]:
    """Wall time of one DP solve (backward + forward) of the generated 8-h day per SoC grid [s].

    Returns
    -------
    dict
        ``dp_cycle_s_<step>`` (best of ``repeats``) for every step, ``control_outcomes_s`` (the model's
        SoC-independent outcomes, computed once and not included) and ``dp_cycle_steps``.
    """
    from fleetsim.powertrain.series_hybrid.dp import solve_dp
    from fleetsim.powertrain.series_hybrid.duty_cycle import generate_vineyard_day
    from fleetsim.powertrain.series_hybrid.model import control_outcomes, ice_start_fuel_g, load_parameters

    config = BENCH_CONFIG if config is None else config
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
    from fleetsim.powertrain.series_hybrid.duty_cycle import generate_vineyard_day
    from fleetsim.powertrain.series_hybrid.model import load_parameters
    from fleetsim.powertrain.series_hybrid.sizing import SizingGrid, run_sizing

    params = load_parameters()
    cycle = generate_vineyard_day(seed, params)
    t0 = time.perf_counter()
    run_sizing(cycle, params, SizingGrid.from_parameters(params), soc_step, workers=workers)
    return time.perf_counter() - t0


def peak_rss_mb() -> float:
    """Peak resident set size of this process and of its (waited-for) children [MB]."""
    scale = 1024.0 if sys.platform != "darwin" else 1024.0 * 1024.0
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / scale
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / scale
    return max(own, children)


def run_all(
    *,
    parts: tuple[str, ...] = ("base", "table3", "dp", "sizing"),
    full: bool = False,
    n_seasons: int | None = 10,
    weather: Path | None = None,
    workers: int | None = None,
    progress: bool = False,
    report: Callable[[str], None] = lambda _msg: None,
) -> dict[str, Any]:
    """Every benchmark asked for, as one flat dict of stable names."""
    out: dict[str, Any] = {}
    after: dict[str, float] = {}  # peak memory so far after each part (the peak only grows)
    if "base" in parts:
        report("base case: DES per scenario-year and events per second …")
        out.update(bench_base_case(n_seasons=n_seasons, weather=weather))
        after["base"] = peak_rss_mb()
    if "table3" in parts:
        report("Table 3 factorial " + ("(full) …" if full else "(sample of seasons, extrapolated) …"))
        out.update(bench_table3(full=full, workers=workers, progress=progress))
        after["table3"] = peak_rss_mb()
    if "dp" in parts:
        report("series-hybrid DP on the 8-h cycle …")
        dp = bench_dp()
        out["dp_cycle_s"] = {k[len("dp_cycle_s_"):]: v for k, v in dp.items() if k.startswith("dp_cycle_s_")}
        out["dp_control_outcomes_s"] = dp["control_outcomes_s"]
        out["dp_cycle_steps"] = int(dp["dp_cycle_steps"])
        after["dp"] = peak_rss_mb()
    if "sizing" in parts:
        report("series-hybrid sizing search …")
        out["sizing_wall_s"] = bench_sizing(workers=workers)
        after["sizing"] = peak_rss_mb()
    out["peak_rss_mb"] = peak_rss_mb()
    out["peak_rss_mb_after"] = after
    return out


def _unit(key: str) -> str:
    if key.endswith("_ms_median") or key.endswith("_ms_median_physical"):
        return "ms"
    if "_timeouts_median" in key:
        return "tmo"
    if key.endswith("_per_s"):
        return "1/s"
    if key.endswith("_s"):
        return "s"
    if key.endswith("_mb"):
        return "MB"
    return ""


def format_figures(fig: dict[str, Any]) -> str:
    """A readable table of the figures with the SPEC §15 targets and the ratio to each."""
    rows: list[tuple[str, Any, str, tuple[str, float] | None]] = []
    for key, value in fig.items():
        if isinstance(value, dict):
            for sub, v in value.items():
                if key == "dp_cycle_s":
                    rows.append((f"dp_cycle_s[{sub}]", v, "s", TARGETS.get(f"dp_cycle_s_{sub}")))
                elif key == "peak_rss_mb_after":
                    rows.append((f"peak_rss_mb after {sub}", v, "MB", None))
                else:
                    rows.append((f"{key}[{sub}]", v, _unit(key), TARGETS.get(f"{key}[{sub}]", TARGETS.get(key))))
        else:
            rows.append((key, value, _unit(key), TARGETS.get(key)))
    lines = []
    for name, value, unit, target in rows:
        shown = f"{value:>12.4g}" if isinstance(value, float) else f"{value!s:>12}"
        text = f"{name:<34} {shown} {unit:<4}"
        if target is not None and isinstance(value, (int, float)) and not isinstance(value, bool):
            op, t = target
            ok = value <= t if op == "≤" else value >= t
            text += f"  target {op} {t:g}: {value / t:.2f}× target, {'met' if ok else 'missed'}"
        lines.append(text)
    return "\n".join(lines)
