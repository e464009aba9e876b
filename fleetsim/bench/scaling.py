"""``fleetsim bench --scaling``: how the cost of a scenario-year grows with the work, and a sweep with the workers.

Two measurements (issue 11):

1. **Cost against the work.** The base case's CC and BES systems (model profile ``lagnelov2020``), one parameter
   at a time as in ``experiments/sensitivity.yaml``: N_V ∈ 1…5, E_R ∈ 25…150 kWh, P_C ∈ 10…100 kW. Per point the
   median DES time per scenario-year [ms] and its cost in SimPy-timeout equivalents [tmo] (each scenario-year
   between two raw bursts, :meth:`fleetsim.bench.core.RawRates.interleaved`), its SimPy events and its
   replenishments (charges or swaps). ``events_per_replenishment`` is the least-squares slope of events against
   replenishments over every point of a system (with its intercept and r²): the cost grows with the charges.
2. **A fixed sweep against the workers.** The CC points of the Table 3 factorial (375) over one season, run
   serially, on a local pool of 2 workers and on a 2-worker Dask cluster (its start-up included) — wall time
   [s] and the same at 1 M raw timeouts/s (the raw rate measured just before and after each run).

:func:`draw_scaling` draws both (``--figure FILE``); :func:`format_scaling` prints the tables.
"""

from __future__ import annotations

import functools
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from fleetsim.bench.core import RawRates, at_1m
from fleetsim.paths import EXPERIMENTS_DIR

__all__ = ["SCALING_PARAMETERS", "bench_scaling", "draw_scaling", "format_scaling"]

#: The swept config paths of part 1 and their short names (the sensitivity experiment's values).
SCALING_PARAMETERS = {
    "vehicles.count": "N_V",
    "vehicles.battery.rated_kwh": "E_R [kWh]",
    "energy_supply.charger_power_kw": "P_C [kW]",
}

#: The systems of part 1.
SCALING_SYSTEMS = ("CC", "BES")


def _work_points(n_seasons: int):
    """The sweep points of part 1 (CC, BES × one-at-a-time N_V, E_R, P_C) and the seasons."""
    from fleetsim.config.experiment import Experiment, expand_points, load_experiment
    from fleetsim.weather.dataset import WeatherDataset

    exp = load_experiment(EXPERIMENTS_DIR / "sensitivity.yaml")
    spec = exp.spec
    assert spec.sweep is not None
    sweep = spec.sweep.model_copy(update={"parameters": {k: v for k, v in spec.sweep.parameters.items()
                                                         if k in SCALING_PARAMETERS}})
    spec = spec.model_copy(update={"systems": tuple(s for s in spec.systems if s.name in SCALING_SYSTEMS), "sweep": sweep})
    exp = Experiment(spec, exp.path, exp.farm, exp.farm_path, exp.weather_path)
    seasons = WeatherDataset.load(exp.weather_path).select(spec.seasons)[:n_seasons]
    return expand_points(exp), seasons


def bench_work(n_seasons: int = 3, raw: RawRates | None = None,
               report: Callable[[str], None] = lambda _m: None) -> list[dict[str, Any]]:
    """Part 1: one row per system and swept value (each parameter's values include the base case's)."""
    from fleetsim.inputs.soil import season_soil
    from fleetsim.sim.scenario import run_scenario_year

    raw = raw if raw is not None else RawRates()
    points, seasons = _work_points(n_seasons)
    soils = {i: season_soil(points[0].farm, s) for i, s in enumerate(seasons)}
    rows = []
    for p in points:
        run_scenario_year(p.farm, p.system, seasons[0], soil=soils[0], model=p.model)  # warm the caches
        runs = raw.interleaved([functools.partial(run_scenario_year, p.farm, p.system, s, soil=soils[i], model=p.model)
                                for i, s in enumerate(seasons)])
        (path, value), = p.values  # one parameter varies at a time
        row = {
            "system": p.system_name,
            "parameter": SCALING_PARAMETERS[path],
            "value": value,
            "ms_median": statistics.median(dt for _, dt, _ in runs) * 1e3,
            "norm_tmo": statistics.median(cost for _, _, cost in runs),
            "events": statistics.mean(res.events for res, _, _ in runs),
            "replenishments": statistics.mean(res.run.charges + res.run.swaps for res, _, _ in runs),
        }
        rows.append(row)
        report(f"  {row['system']:4s} {row['parameter']:10s} {row['value']!s:>6}: {row['norm_tmo']:8.0f} tmo, "
               f"{row['events']:7.0f} events, {row['replenishments']:6.0f} replenishments")
    return rows


def _fit(rows: list[dict[str, Any]], system: str) -> dict[str, float]:
    """Least squares of events against replenishments over a system's rows."""
    x = np.array([r["replenishments"] for r in rows if r["system"] == system], dtype=float)
    y = np.array([r["events"] for r in rows if r["system"] == system], dtype=float)
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    r2 = 1.0 - float(residual @ residual) / float(((y - y.mean()) ** 2).sum())
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2}


def bench_workers(raw: RawRates | None = None, n_workers: int = 2,
                  report: Callable[[str], None] = lambda _m: None) -> list[dict[str, Any]]:
    """Part 2: the CC points of the Table 3 factorial over one season, serially, on a local pool and on a Dask
    cluster of ``n_workers`` workers."""
    from fleetsim.batch import plan_batch, run_batch
    from fleetsim.config.experiment import Experiment, load_experiment

    raw = raw if raw is not None else RawRates()
    exp = load_experiment(EXPERIMENTS_DIR / "table3_sweep.yaml")
    spec = exp.spec.model_copy(update={"systems": tuple(s for s in exp.spec.systems if s.name == "CC")})
    exp = Experiment(spec, exp.path, exp.farm, exp.farm_path, exp.weather_path)
    rows = []
    with tempfile.TemporaryDirectory(prefix="fleetsim-scaling-") as tmp:
        for executor, workers in (("serial", 1), ("local", n_workers), ("dask", n_workers)):
            plan = plan_batch(exp, out=Path(tmp) / f"{executor}{workers}", seasons="1", resume=False)

            def block(plan=plan, executor=executor, workers=workers) -> float:
                t0 = time.perf_counter()
                run_batch(plan, executor=executor, workers=workers)
                return time.perf_counter() - t0

            wall, rate = raw.bracketed(block)
            rows.append({"executor": executor, "workers": workers, "scenario_years": len(plan.scenarios),
                         "wall_s": wall, "wall_s_norm": at_1m(wall, rate)})
            report(f"  {executor:6s} × {workers}: {wall:6.1f} s ({at_1m(wall, rate):6.1f} s at 1 M/s)")
    return rows


def bench_scaling(n_seasons: int = 3, *, workers: int = 2, raw: RawRates | None = None,
                  report: Callable[[str], None] = lambda _m: None) -> dict[str, Any]:
    """Both parts: ``scaling_work`` rows, ``events_per_replenishment`` per system, ``scaling_workers`` rows."""
    raw = raw if raw is not None else RawRates()
    report("scaling: cost per scenario-year against N_V, E_R and P_C …")
    work = bench_work(n_seasons, raw, report)
    report(f"scaling: a fixed sweep serially, on {workers} local workers and on a {workers}-worker Dask cluster …")
    by_workers = bench_workers(raw, workers, report)
    return {
        "scaling_seasons": n_seasons,
        "scaling_work": work,
        "events_per_replenishment": {s: _fit(work, s) for s in SCALING_SYSTEMS},
        "scaling_workers": by_workers,
        **raw.figures(),
    }


def format_scaling(fig: dict[str, Any]) -> str:
    """The two tables of :func:`bench_scaling` and the fits, as Markdown."""
    lines = ["| system | parameter | value | ms / scenario-year | tmo / scenario-year | events | replenishments |",
             "|---|---|---|---|---|---|---|"]
    for r in fig["scaling_work"]:
        lines.append(f"| {r['system']} | {r['parameter']} | {r['value']:g} | {r['ms_median']:.1f} | {r['norm_tmo']:,.0f} | "
                     f"{r['events']:,.0f} | {r['replenishments']:,.0f} |")
    lines += ["", "| system | events per replenishment | intercept | r² |", "|---|---|---|---|"]
    for s, f in fig["events_per_replenishment"].items():
        lines.append(f"| {s} | {f['slope']:.2f} | {f['intercept']:.0f} | {f['r2']:.3f} |")
    lines += ["", "| executor | workers | scenario-years | wall [s] | wall at 1 M/s [s] |", "|---|---|---|---|---|"]
    for r in fig["scaling_workers"]:
        lines.append(f"| {r['executor']} | {r['workers']} | {r['scenario_years']} | {r['wall_s']:.1f} | "
                     f"{r['wall_s_norm']:.1f} |")
    return "\n".join(lines)


def _label(ax, xlabel: str, ylabel: str) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def draw_scaling(fig: dict[str, Any], path: Path) -> Path:
    """The scaling figure: cost per scenario-year against N_V, E_R and P_C; events against replenishments; the
    fixed sweep's wall time per executor."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    work = fig["scaling_work"]
    figure, axes = plt.subplots(2, 3, figsize=(13, 7.5), constrained_layout=True)
    for ax, parameter in zip(axes[0], SCALING_PARAMETERS.values(), strict=True):
        for s, marker in zip(SCALING_SYSTEMS, ("o", "s"), strict=True):
            rows = sorted((r for r in work if r["system"] == s and r["parameter"] == parameter), key=lambda r: r["value"])
            ax.plot([r["value"] for r in rows], [r["norm_tmo"] for r in rows], marker=marker, label=s)
        ax.axhline(10_000, color="grey", ls="--", lw=0.8, label="target 10,000 tmo")
        _label(ax, parameter, "cost per scenario-year [SimPy-timeout equivalents]")
    ax = axes[1][0]
    for s, marker in zip(SCALING_SYSTEMS, ("o", "s"), strict=True):
        rows = [r for r in work if r["system"] == s]
        x = np.array([r["replenishments"] for r in rows])
        ax.scatter(x, [r["events"] for r in rows], marker=marker, label=s)
        f = fig["events_per_replenishment"][s]
        xs = np.linspace(0, x.max(), 2)
        ax.plot(xs, f["slope"] * xs + f["intercept"], lw=0.8, label=f"{s}: {f['slope']:.2f} events per replenishment")
    _label(ax, "replenishments (charges or swaps) per scenario-year", "SimPy events per scenario-year")
    ax = axes[1][1]
    for s, marker in zip(SCALING_SYSTEMS, ("o", "s"), strict=True):
        rows = [r for r in work if r["system"] == s]
        ax.scatter([r["events"] for r in rows], [r["norm_tmo"] for r in rows], marker=marker, label=s)
    _label(ax, "SimPy events per scenario-year", "cost per scenario-year [tmo]")
    ax = axes[1][2]
    rows = fig["scaling_workers"]
    labels = [f"{r['executor']} × {r['workers']}" for r in rows]
    ax.bar(labels, [r["wall_s_norm"] for r in rows], color=["#888", "#4a7", "#47a"][: len(rows)])
    ax.set_ylabel("wall time at 1 M raw timeouts/s [s]")
    ax.set_title(f"{rows[0]['scenario_years']} scenario-years (Table 3, CC, one season)", fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    figure.suptitle("fleetsim bench --scaling: cost per scenario-year and workers")
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path
