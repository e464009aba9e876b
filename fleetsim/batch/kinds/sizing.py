"""The series-hybrid sizing kind (``kind: series_hybrid_sizing``; SPEC §12.3, §13, §13.1).

PE2024's two-level optimisation: every configuration of the sizing grid is checked against the feasibility rules,
each feasible one gets its optimal control by the DP on the duty cycle, and J_global (Eq. 14) picks the optimum;
an optional one-at-a-time ``sweep:`` re-runs the sizing at every point (PE2024's sensitivity study).

Work units are DP solves, one per (parameter set, configuration): the base parameters first, then each sweep point
that needs DP results of its own (a point of a DP-independent parameter on the base's SoC grid reuses the base's,
as :func:`fleetsim.powertrain.series_hybrid.sizing.run_sweep` does). ``finish`` assembles the rows with
:func:`~fleetsim.powertrain.series_hybrid.sizing.run_sizing` from the solved units (nothing is solved twice), solves
the optimum once more for its 1-s trajectory, and writes ``configurations.parquet``, ``summary.json``,
``trajectory.parquet``, ``sweep.parquet`` (with a sweep) and ``manifest.json`` into a temporary folder that takes
the output folder's place only when everything is written: an interrupted or failed run leaves no half folder and
keeps nothing (the search is rerun whole; docs/batch.md). The figures are drawn by fleetsim.report.sizing.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import hashlib
import json
import math
import os
import shutil
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from fleetsim._version import __version__
from fleetsim.batch.executors import Executor, Task
from fleetsim.batch.kinds.base import ExperimentKind, PlanOptions
from fleetsim.batch.outdir import check_out_dir, is_results_folder
from fleetsim.config.load import read_yaml
from fleetsim.validation import shown_value
from fleetsim.config.sizing import SizingExperimentSpec
from fleetsim.exceptions import ConfigError
from fleetsim.paths import REPO_ROOT
from fleetsim.powertrain.series_hybrid import duty_cycle as dc
from fleetsim.powertrain.series_hybrid.dp import DPResult, soc_grid
from fleetsim.powertrain.series_hybrid.model import (
    DutyCycle,
    SeriesHybridConfig,
    SeriesHybridParameters,
    load_parameters,
)
from fleetsim.powertrain.series_hybrid.sizing import (
    DP_INDEPENDENT_FIELDS,
    DailyControl,
    SizingGrid,
    SizingResult,
    reference_rows,
    run_sizing,
    solve_configuration,
    sweep_points,
    sweep_row,
    violated_rules,
)

#: The numeric fields of ``parameters.yaml`` a ``params:`` or ``sweep:`` entry may name.
NUMERIC_FIELDS: frozenset[str] = frozenset(
    f.name for f in dataclasses.fields(SeriesHybridParameters) if f.type in ("float", float)
)
_SOC_STEPS = "allowed: 0.001 … 0.1 dividing 0.85 (e.g. 0.05, 0.01, 0.005, 0.001)"


# ------------------------------------------------------------------------------------------------------ the plan
@dataclass(frozen=True)
class SweepPointPlan:
    """One sweep point: the parameter, its value, its parameter set (index into the context) and whether it reuses
    the DP outcomes of the base parameters (a DP-independent parameter on the base's SoC grid)."""

    name: str
    value: float
    variant: int
    reuse_base: bool


@dataclass(frozen=True)
class SizingContext:
    """What every DP unit needs, sent once per worker: the cycle, the parameter sets (0: the base, then one per
    sweep point), each set's SoC step [-] and the units (parameter set, configuration) in plan order."""

    cycle: DutyCycle
    variants: tuple[SeriesHybridParameters, ...]
    steps: tuple[float, ...]
    units: tuple[tuple[int, SeriesHybridConfig], ...]


@dataclass(frozen=True)
class SizingPlan:
    """A validated sizing experiment with its parameters, cycle, grid and DP units resolved; nothing written yet."""

    path: Path
    spec: SizingExperimentSpec
    params: SeriesHybridParameters
    cycle: DutyCycle
    grid: SizingGrid
    config_hash: str
    out_dir: Path
    soc_step: float
    sweep: tuple[SweepPointPlan, ...]
    context: SizingContext
    force: bool = False
    warnings: tuple[str, ...] = ()

    @property
    def kind(self) -> str:
        return "series_hybrid_sizing"

    @property
    def name(self) -> str:
        return self.spec.name


def check_soc_step(value: float, file: Any, field_name: str) -> float:
    """A SoC step the DP accepts (it divides the SoC window), else a ConfigError naming ``field_name``."""
    try:
        soc_grid(value)
    except ValueError as exc:
        raise ConfigError(file, field_name, value, f"{exc}; {_SOC_STEPS}") from None
    return value


def _check_names(names: Sequence[str], file: Any, field_name: str, shown: Any) -> None:
    for name in names:
        if name not in NUMERIC_FIELDS:
            raise ConfigError(file, field_name, shown_value(shown),
                              f"unknown parameter {name!r}; allowed: numeric fields of parameters.yaml")


def _check_spec(spec: SizingExperimentSpec, data: dict[str, Any], path: Path) -> None:
    """The checks that need the powertrain's data (the DP's SoC window, the parameters' numeric fields)."""
    check_soc_step(data.get("soc_step", spec.soc_step), path, "soc_step")
    _check_names(list(spec.params), path, "params", data.get("params"))
    if spec.sweep is not None:
        raw = data.get("sweep") or {}
        check_soc_step(raw.get("soc_step", spec.sweep.soc_step), path, "sweep.soc_step")
        _check_names(list(spec.sweep.parameters), path, "sweep.parameters", raw.get("parameters"))


def _resolve(value: str, relative_to: Path) -> Path:
    """A path in the file: absolute, or relative to the working folder, the file's folder, the repository."""
    p = Path(value)
    if p.is_absolute():
        return p
    for base in (Path.cwd(), relative_to.parent, REPO_ROOT):
        if (base / p).exists():
            return base / p
    return relative_to.parent / p


def _inputs(spec: SizingExperimentSpec, path: Path) -> tuple[SeriesHybridParameters, SizingGrid, DutyCycle]:
    """The parameters (file and overrides), the sizing grid and the duty cycle of the experiment."""
    if spec.parameters_file is not None:
        pfile = _resolve(spec.parameters_file, path)
        if not pfile.is_file():
            raise ConfigError(path, "parameters_file", spec.parameters_file, f"file not found (looked for {pfile})")
        params = load_parameters(pfile)
    else:
        params = load_parameters()
    if spec.params:
        params = dataclasses.replace(params, **{k: float(v) for k, v in spec.params.items()})
    g = spec.grid
    base = SizingGrid.from_parameters(params)
    grid = SizingGrid(
        tuple(g.ice_kw) if g.ice_kw else base.ice_kw,
        tuple(g.generator_kw) if g.generator_kw else base.generator_kw,
        tuple(g.battery_kwh) if g.battery_kwh else base.battery_kwh,
        tuple(g.gear_ratio) if g.gear_ratio else base.gear_ratio,
    )
    if spec.duty_cycle_csv is not None:
        csv = _resolve(spec.duty_cycle_csv, path)
        if not csv.is_file():
            raise ConfigError(path, "duty_cycle_csv", spec.duty_cycle_csv, f"file not found (looked for {csv})")
        cycle = dc.read_duty_cycle_csv(csv)
    else:
        cycle = dc.generate_vineyard_day(spec.seed, params)
    return params, grid, cycle


def _feasible(grid: SizingGrid, params: SeriesHybridParameters) -> list[SeriesHybridConfig]:
    """The grid's configurations that pass the rules under ``params``, in grid order (those the DP solves)."""
    return [c for c in grid.configurations(params.em_rated_kw) if not violated_rules(c, params)]


def _units(spec: SizingExperimentSpec, params: SeriesHybridParameters, grid: SizingGrid, cycle: DutyCycle,
           step: float) -> tuple[SizingContext, tuple[SweepPointPlan, ...]]:  # fmt: skip
    """The DP units of the base and of every sweep point, as run_sizing and run_sweep would solve them."""
    variants, steps = [params], [step]
    units: list[tuple[int, SeriesHybridConfig]] = [(0, c) for c in _feasible(grid, params)]
    base_solved = {c for _, c in units}
    points: list[SweepPointPlan] = []
    if spec.sweep is not None:
        sweep_step = spec.sweep.soc_step
        same_grid = math.isclose(sweep_step, step)
        for name, value in sweep_points(spec.sweep.parameters):
            p = dataclasses.replace(params, **{name: value})
            reuse = same_grid and name in DP_INDEPENDENT_FIELDS
            variants.append(p)
            steps.append(sweep_step)
            k = len(variants) - 1
            units += [(k, c) for c in _feasible(grid, p) if not (reuse and c in base_solved)]
            points.append(SweepPointPlan(name, value, k, reuse))
    return SizingContext(cycle, tuple(variants), tuple(steps), tuple(units)), tuple(points)


def plan(path: Path, spec: SizingExperimentSpec, options: PlanOptions) -> SizingPlan:
    """Validate a sizing experiment and resolve its inputs and DP units; write nothing.

    Raises
    ------
    ConfigError
        Naming the file (or the command line), the field, the value and what is allowed.
    """
    for option, value in (("--weather", options.weather), ("--seasons", options.seasons)):
        if value is not None:
            raise ConfigError("command line", option, str(value),
                              "a series_hybrid_sizing experiment has no weather or seasons (it runs one duty cycle)")
    data = read_yaml(path)
    _check_spec(spec, data, path)
    params, grid, cycle = _inputs(spec, path)
    digest = hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]
    if options.out is not None:
        out_dir = Path(options.out)
    else:
        out_dir = Path(spec.out) if spec.out else Path("results") / spec.name
    check_out_dir(out_dir, force=options.force, file=path if options.out is None else "command line")
    context, points = _units(spec, params, grid, cycle, spec.soc_step)
    return SizingPlan(path, spec, params, cycle, grid, digest, out_dir, spec.soc_step, points, context, options.force)


# ------------------------------------------------------------------------------------------------------ the units
@dataclass(frozen=True)
class SizingChunk:
    """The DP outcomes of a chunk of units (``orders``: their numbers in the plan)."""

    orders: tuple[int, ...]
    controls: tuple[DailyControl, ...]


def solve_units(ctx: SizingContext, orders: Sequence[int]) -> SizingChunk:
    """The DP of each unit (PE2024 §3.2.2 steps 2–3): a pure function of the context and the unit numbers."""
    controls = []
    for order in orders:
        variant, config = ctx.units[order]
        dp = solve_configuration(config, ctx.cycle, ctx.variants[variant], ctx.steps[variant])
        controls.append(DailyControl.from_dp(dp))
    return SizingChunk(tuple(orders), tuple(controls))


# ------------------------------------------------------------------------------------------------------ the run
@dataclass
class SizingOutcome:
    """What a sizing run did: its ``summary.json`` and ``manifest.json``."""

    out_dir: Path
    status: str
    n_total: int
    n_run: int
    wall_s: float
    summary: dict[str, Any]
    manifest: dict[str, Any] = field(default_factory=dict)
    n_error: int = 0
    signal: str | None = None


@dataclass
class SizingSession:
    """One run of a sizing plan: the DP outcomes as they arrive, by unit number."""

    plan: SizingPlan
    solved: dict[int, DailyControl] = field(default_factory=dict)
    n_done: int = 0
    unit: str = "cfg"
    resumable: bool = False

    @property
    def task(self) -> Task:
        return solve_units

    @property
    def context(self) -> SizingContext:
        return self.plan.context

    @property
    def n_total(self) -> int:
        return len(self.plan.context.units)

    @property
    def label(self) -> str:
        return f"{self.plan.name}: configurations"

    def chunks(self, workers: int) -> list[tuple[int, ...]]:  # noqa: ARG002 - one DP per task balances any pool
        return [(i,) for i in range(self.n_total)]

    def add(self, result: SizingChunk) -> None:
        self.solved.update(zip(result.orders, result.controls))

    def finish(self, ex: Executor, started: dt.datetime, t0: float, status: str, n_run: int) -> SizingOutcome:
        plan = self.plan
        if status == "complete" and len(self.solved) < self.n_total:
            status = "incomplete"  # a chunk failed: its error goes on up, the search is not assembled
        if status != "complete":  # nothing is kept of an interrupted or failed search
            return SizingOutcome(plan.out_dir, status, self.n_total, n_run, time.perf_counter() - t0, {})
        result, best, sweep_rows = self._results()
        wall = time.perf_counter() - t0
        summary = _summary(plan, result, best, wall)
        manifest = _manifest(plan, result, ex, started, wall)
        write_results(plan, result, best, sweep_rows, summary, manifest)
        return SizingOutcome(plan.out_dir, status, self.n_total, n_run, wall, summary, manifest)

    def close(self) -> None:
        pass

    def _controls(self, variant: int) -> dict[SeriesHybridConfig, DailyControl]:
        units = self.plan.context.units
        return {units[i][1]: c for i, c in sorted(self.solved.items()) if units[i][0] == variant}

    def _results(self) -> tuple[SizingResult, DPResult | None, list[dict[str, Any]] | None]:
        """The base sizing, the optimum's DP (for its trajectory) and the sweep rows, from the solved units."""
        plan = self.plan
        ctx = plan.context
        result = run_sizing(ctx.cycle, plan.params, plan.grid, plan.soc_step, workers=1, reuse=self._controls(0))
        best = None
        if result.optimum is not None:
            o = result.optimum
            config = SeriesHybridConfig(o["ice_kw"], o["generator_kw"], o["battery_kwh"], o["gear_ratio"],
                                        em_kw=plan.params.em_rated_kw)  # fmt: skip
            best = solve_configuration(config, ctx.cycle, plan.params, plan.soc_step)
        if plan.spec.sweep is None:
            return result, best, None
        rows = []
        for point in plan.sweep:
            p = ctx.variants[point.variant]
            known = {**(result.controls if point.reuse_base else {}), **self._controls(point.variant)}
            point_result = run_sizing(ctx.cycle, p, plan.grid, ctx.steps[point.variant], workers=1, reuse=known)
            rows.append(sweep_row(point.name, point.value, point_result, p))
        return result, best, rows


def open_session(plan: SizingPlan) -> SizingSession:
    """A fresh session: a sizing run keeps nothing of an earlier one (its folder is written whole at the end)."""
    return SizingSession(plan)


# ------------------------------------------------------------------------------------------------------ outputs
def finite(x: Any) -> Any:
    """JSON-safe value: non-finite floats become null, numpy scalars Python numbers."""
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(float(x)) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, dict):
        return {k: finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [finite(v) for v in x]
    return x


def trajectory_frame(cycle: DutyCycle, r: DPResult) -> pd.DataFrame:
    """1-s rows of the optimum: time_s, u1, u2, soc (at the start of the step), the loads and the powers [kW]."""
    p = r.powers_kw
    n = r.u1.size
    zeros = np.zeros(n)
    return pd.DataFrame(
        {
            "time_s": np.asarray(cycle.time_s, float),
            "operation": np.asarray(cycle.operation).astype(str),
            "u1": r.u1.astype(np.int64),
            "u2": r.u2_names.astype(str),
            "soc": r.soc[:-1],
            "traction_kw": np.asarray(cycle.traction_kw, float),
            "pto_kw": np.asarray(cycle.pto_kw, float),
            "hydraulic_kw": np.asarray(cycle.hydraulic_kw, float),
            "ice_kw": p.get("ice_kw", zeros),
            "generator_kw": p.get("generator_kw", zeros),
            "battery_kw": p.get("battery_kw", zeros),
            "battery_chem_kw": p["battery_chem_kw"],
            "fuel_g": r.fuel_g,
        }
    )


def _summary(plan: SizingPlan, result: SizingResult, best: DPResult | None, wall_s: float) -> dict[str, Any]:
    refs = reference_rows(plan.params)
    opt = dict(result.optimum) if result.optimum else None
    if opt is not None and best is not None:
        opt["soc_end"] = float(best.soc[-1])
        opt["forward_corrections"] = best.forward_corrections
    rows = result.rows
    return finite(
        {
            "experiment": plan.spec.name,
            "soc_step": plan.soc_step,
            "seed": plan.spec.seed,
            "cycle_s": float(len(plan.cycle.time_s) * plan.cycle.dt_s),
            "n_configurations": len(rows),
            "n_feasible": int(sum(r["feasible"] for r in rows)),
            "n_solved": len(result.controls),
            "wall_s": wall_s,
            "optimum": opt,
            "traditional": refs["traditional"],
            "electric": refs["electric"],
        }
    )


def _manifest(plan: SizingPlan, result: SizingResult, ex: Executor, started: dt.datetime,
              wall_s: float) -> dict[str, Any]:  # fmt: skip
    return finite(
        {
            "fleetsim_version": __version__,
            "experiment": str(plan.path),
            "config_hash": plan.config_hash,
            "kind": plan.kind,
            "seed": plan.spec.seed,
            "duty_cycle": plan.cycle.source,
            "parameters": plan.params.source,
            "soc_step": plan.soc_step,
            "executor": ex.name,
            "workers": ex.workers,
            "started": started.isoformat(),
            "finished": dt.datetime.now(dt.timezone.utc).isoformat(),
            "wall_s": wall_s,
            "n_configurations": len(result.rows),
            "n_solved": len(result.controls),
        }
    )


def write_results(plan: SizingPlan, result: SizingResult, best: DPResult | None,
                  sweep_rows: list[dict[str, Any]] | None, summary: dict[str, Any],
                  manifest: dict[str, Any]) -> None:  # fmt: skip
    """The tables of SPEC §13.1, the summary and the manifest, put in place of the output folder at once."""

    def write(tmp: Path) -> None:
        pd.DataFrame(result.rows).to_parquet(tmp / "configurations.parquet", index=False)
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        if best is not None:
            trajectory_frame(plan.cycle, best).to_parquet(tmp / "trajectory.parquet", index=False)
        if sweep_rows is not None:
            pd.DataFrame(sweep_rows).to_parquet(tmp / "sweep.parquet", index=False)
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n", encoding="utf-8")

    write_atomically(plan.out_dir, write, keep_others=plan.force)


def write_atomically(out: Path, write: Callable[[Path], None], *, keep_others: bool = False) -> None:
    """Call ``write(tmp_dir)``, then put ``tmp_dir`` in place of ``out`` (an older fleetsim folder is replaced).

    ``keep_others`` (``--force`` into a folder that is not a results folder): the written files are moved into
    ``out`` one by one instead, so its other files are left alone.
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it private; the result folder is an ordinary one
    try:
        write(tmp)
        if out.is_dir() and keep_others and not is_results_folder(out):
            for item in sorted(tmp.iterdir()):
                os.replace(item, out / item.name)
            tmp.rmdir()
        elif out.exists():
            old = out.parent / f".{out.name}.old-{os.getpid()}"
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


KIND = ExperimentKind("series_hybrid_sizing", plan, open_session)
