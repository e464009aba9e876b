"""Finishing a sizing run: the session that collects the DP units, assembles the rows and writes the folder.

``finish`` assembles the rows with :func:`~fleetsim.powertrain.series_hybrid.sizing.run_sizing` from the solved
units (nothing is solved twice), solves the optimum once more for its 1-s trajectory, and writes
``configurations.parquet``, ``summary.json``, ``trajectory.parquet``, ``sweep.parquet`` (with a sweep) and
``manifest.json`` into a temporary folder that takes the output folder's place only when everything is written: an
interrupted or failed run leaves no half folder and keeps nothing (the search is rerun whole; docs/batch.md).
"""

from __future__ import annotations

import datetime as dt
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from fleetsim._version import __version__
from fleetsim.batch.executors import Executor, Task
from fleetsim.batch.kinds.base import WholeRunSession
from fleetsim.batch.kinds.sizing.planning import SizingPlan
from fleetsim.batch.kinds.sizing.units import SizingChunk, solve_units
from fleetsim.batch.outdir import write_atomically
from fleetsim.powertrain.series_hybrid.dp import DPResult
from fleetsim.powertrain.series_hybrid.model import DutyCycle, SeriesHybridConfig
from fleetsim.powertrain.series_hybrid.sizing import (
    DailyControl,
    SizingResult,
    reference_rows,
    run_sizing,
    solve_configuration,
    sweep_row,
)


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
class SizingSession(WholeRunSession):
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
    def label(self) -> str:
        return f"{self.plan.name}: configurations"

    def chunks(self, workers: int) -> list[tuple[int, ...]]:  # noqa: ARG002 - one DP per task balances any pool
        return [(i,) for i in range(self.n_total)]

    def add(self, result: SizingChunk) -> None:
        self.solved.update(zip(result.orders, result.controls))

    def finish(self, ex: Executor, started: dt.datetime, t0: float, status: str, n_run: int) -> SizingOutcome:
        plan = self.plan
        status = self.settled(status, len(self.solved))
        if status != "complete":  # nothing is kept of an interrupted or failed search
            return SizingOutcome(plan.out_dir, status, self.n_total, n_run, time.perf_counter() - t0, {})
        result, best, sweep_rows = self._results()
        wall = time.perf_counter() - t0
        summary = _summary(plan, result, best, wall)
        manifest = _manifest(plan, result, ex, started, wall)
        write_results(plan, result, best, sweep_rows, summary, manifest)
        return SizingOutcome(plan.out_dir, status, self.n_total, n_run, wall, summary, manifest)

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
