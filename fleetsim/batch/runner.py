"""A batch run of an experiment (SPEC §13, §14): plan (validate everything), execute, store, summarise.

:func:`plan_batch` reads and checks the experiment, the weather selection and the output folder without writing
anything to it; :func:`run_batch` then runs the pending scenario-years on an executor, streams each finished chunk to
the store, and rebuilds the final tables, ``summary.csv`` and ``manifest.json`` — also after an interruption
(Ctrl-C), so what was done is kept and ``--resume`` goes on from there.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import logging
import platform
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from fleetsim._version import __version__
from fleetsim.batch.executors import Executor, SerialExecutor, make_executor
from fleetsim.batch.scenarios import ScenarioYear, expand_scenarios, make_chunks
from fleetsim.batch.store import ResultsStore, write_atomic_bytes
from fleetsim.batch.summary import summarise
from fleetsim.batch.synth_cache import WeatherSelection, select_weather
from fleetsim.batch.worker import BatchContext, ChunkResult, key_fields, runs_schema, sweep_type
from fleetsim.config.experiment import (
    MODEL_PREFIX,
    Experiment,
    SweepPoint,
    expand_points,
    load_experiment,
    point_model,
    swept_paths,
)
from fleetsim.config.model import profile_name
from fleetsim.exceptions import ConfigError

log = logging.getLogger(__name__)

#: How the seed of every scenario-year is made (written to the manifest).
SEED_SCHEME = "numpy.random.SeedSequence(seed, spawn_key=(system_index, point_index, season_index, replicate))"


@dataclass(frozen=True)
class BatchPlan:
    """A validated batch: nothing has been written yet."""

    experiment: Experiment
    weather: WeatherSelection
    points: tuple[SweepPoint, ...]
    swept: tuple[str, ...]
    scenarios: tuple[ScenarioYear, ...]
    context: BatchContext
    config_hash: str
    out_dir: Path
    resume: bool
    #: things a user should know before trusting the results (short seasons, implausible precipitation)
    warnings: tuple[str, ...] = ()

    @property
    def systems(self) -> list[str]:
        return [s.name for s in self.experiment.spec.systems]


@dataclass
class BatchOutcome:
    """What a batch did."""

    out_dir: Path
    status: str
    n_total: int
    n_ok: int
    n_error: int
    n_resumed: int
    n_run: int
    wall_s: float
    tables: dict[str, int]
    summary: pd.DataFrame
    manifest: dict[str, Any] = field(default_factory=dict)
    #: the signal that stopped an interrupted run ("SIGINT" or "SIGTERM"), None otherwise
    signal: str | None = None


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the driver so that it stops like on Ctrl-C (the pool shut down, what is stored kept)."""


def _on_sigterm(signum, frame) -> None:  # noqa: ARG001 - the signal module's signature
    raise Terminated()


def config_hash(exp: Experiment, weather: WeatherSelection) -> str:
    """SHA-256 of everything that decides the results: the experiment (less its name, description, output folder
    and season selection text), the resolved farm, the selected seasons' data and indices, and fleetsim's version."""
    payload = {
        "experiment": exp.spec.model_dump(mode="json", exclude={"name", "description", "out", "seasons"}),
        "farm": exp.farm.model_dump(mode="json"),
        "weather": weather.content_hash,
        "seasons": [[i, s.label] for i, s in weather.seasons],
        "fleetsim": __version__,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()


def plan_batch(
    path: str | Path,
    *,
    out: str | Path | None = None,
    weather: str | Path | None = None,
    seasons: str | int | None = None,
    resume: bool = True,
    force: bool = False,
) -> BatchPlan:
    """Validate the experiment, the weather and the output folder; raise a FleetsimError before writing anything.

    The output folder must be new, empty or a fleetsim results folder (``force``: any folder, whose other files are
    left alone); it, or the nearest existing folder above it, must be writable.

    Parameters
    ----------
    path : the experiment file.
    out : output folder (default: the experiment's ``out`` or ``results/<name>``).
    weather : a dataset folder replacing the experiment's (``--weather``).
    seasons : a selection replacing the experiment's (``--seasons``: ``A-B``, ``A,B,…``, ``all`` or N).
    resume : keep and skip stored scenario-years (a config-hash mismatch is an error).
    """
    exp = load_experiment(path, weather_override=weather)
    spec = exp.spec
    sel = select_weather(
        exp.weather_path, spec.seasons if seasons is None else seasons, file=exp.path,
        field="seasons" if seasons is None else "--seasons",
    )
    points = tuple(expand_points(exp))
    swept = tuple(swept_paths(exp))
    types = tuple(sweep_type(list(spec.sweep.parameters[p].values)) for p in swept) if spec.sweep else ()
    scenarios = tuple(expand_scenarios(points, [(i, s.label) for i, s in sel.seasons], spec.replicates))
    chash = config_hash(exp, sel)
    out_dir = exp.out_dir(out)
    check_out_dir(out_dir, force=force, file=exp.path if out is None else "command line")
    ResultsStore(out_dir).check_resume(chash, resume)
    ctx = BatchContext(
        token=chash,
        seed=spec.seed,
        draft_spread=spec.draft_spread,
        keep_states=spec.states,
        swept=swept,
        sweep_types=types,
        points={(p.system_index, p.point_index): p for p in points},
        seasons=dict(sel.seasons),
        scenarios=scenarios,
    )
    return BatchPlan(exp, sel, points, swept, scenarios, ctx, chash, out_dir, resume, weather_warnings(exp, sel))


def check_out_dir(out_dir: Path, *, force: bool = False, file: Any = "command line") -> None:
    """Refuse (:class:`ConfigError`, nothing written) an output folder that is a file, an existing folder that is not
    a fleetsim results folder (unless ``force``), or a place this process cannot write to."""
    field = "--out" if file == "command line" else "out"
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError(file, field, str(out_dir), "is a file, not a folder: choose a folder for the results")
    if out_dir.is_dir() and not force:
        ours = (out_dir / "manifest.json").is_file() or (out_dir / "parts" / "config.json").is_file()
        others = sorted(p.name for p in out_dir.iterdir() if not p.name.startswith("."))
        if others and not ours:
            shown = ", ".join(others[:4]) + (", …" if len(others) > 4 else "")
            raise ConfigError(file, field, str(out_dir),
                              f"the folder holds files that are not fleetsim results ({shown}): choose another folder, "
                              "or --force to write the results into it anyway (its other files are left alone)")
    probe = out_dir if out_dir.is_dir() else next((p for p in out_dir.parents if p.exists()), Path("."))
    if not probe.is_dir():
        raise ConfigError(file, field, str(out_dir), f"{probe} is a file, so the results folder cannot be made")
    try:
        with tempfile.NamedTemporaryFile(dir=probe, prefix=".fleetsim-write-test-"):
            pass
    except OSError as exc:
        raise ConfigError(file, field, str(out_dir), f"cannot write in {probe}: {exc.strerror or exc}") from None


def weather_warnings(exp: Experiment, sel: WeatherSelection) -> tuple[str, ...]:
    """Seasons that end before one of the farm's dated periods opens (its work will be left undone), and seasons
    whose precipitation looks implausible (fleetsim.weather.dataset.implausible_seasons)."""
    from fleetsim.weather.dataset import implausible_seasons

    seasons = [s for _, s in sel.seasons]
    out = []
    dated = [p for p in exp.farm.periods if p.opens != "first_workable"]
    for season in seasons:
        for p in dated:
            opens = season.hour_of_date(p.opens)
            if season.n_hours <= opens:
                out.append(f"season {season.label} ends at hour {season.n_hours}, before the farm's {p.name} period "
                           f"opens (hour {opens}): that work will be left undone")
                break
    out += [f"implausible precipitation: {line}" for line in implausible_seasons(seasons)]
    return tuple(out)


def _season_start(sel: WeatherSelection) -> str | dict[str, str]:
    """The seasons' start "MM-DD" for the manifest: one value, or per season label when they differ."""
    starts = {s.label: s.season_start for _, s in sel.seasons}
    values = set(starts.values())
    return values.pop() if len(values) == 1 else starts


def _choose_executor(name: str, workers: int | None, scheduler: str | None, n_pending: int) -> Executor:
    if name == "local" and (n_pending <= 1 or workers == 1):
        return SerialExecutor()
    return make_executor(name, workers=workers, scheduler=scheduler)


def run_batch(
    plan: BatchPlan,
    *,
    executor: str = "local",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    on_chunk: Callable[[ChunkResult], None] | None = None,
) -> BatchOutcome:
    """Run the plan's pending scenario-years and write the results store (SPEC §13.1, §14).

    ``progress`` shows a progress bar on stderr (when it is a terminal); ``on_chunk`` is called after each chunk
    is stored. A Ctrl-C stops the run, keeps every stored chunk, rebuilds the tables of what is done and returns
    with ``status == "interrupted"``.
    """
    from tqdm import tqdm

    started = dt.datetime.now(dt.timezone.utc)
    t0 = time.perf_counter()
    store = ResultsStore(plan.out_dir)
    store.open(plan.config_hash, plan.resume)
    done = store.done_orders()
    pending = [sc for sc in plan.scenarios if sc.order not in done]
    ex = _choose_executor(executor, workers, scheduler, len(pending))
    chunks = make_chunks(pending, n_total=len(pending), workers=ex.workers)
    log.info("%d scenario-years, %d stored, %d to run in %d chunks on %s×%d",
             len(plan.scenarios), len(done), len(pending), len(chunks), ex.name, ex.workers)
    systems = {(p.system_index, p.point_index): p.system_name for p in plan.points}
    status = "complete"
    n_run = 0
    bar = tqdm(total=len(plan.scenarios), initial=len(done), unit="scenario-year", file=sys.stderr,
               disable=None if progress else True, dynamic_ncols=True, smoothing=0.05)
    results = ex.run(plan.context, [tuple(sc.order for sc in c) for c in chunks])
    stopped_by = None
    previous = _install_sigterm()
    try:
        for res in results:
            first = plan.scenarios[res.orders[0]]
            store.write_chunk(systems[(first.system_index, first.point_index)], res)
            n_run += len(res.orders)
            bar.update(len(res.orders))
            if on_chunk is not None:
                on_chunk(res)
    except KeyboardInterrupt as exc:
        status = "interrupted"
        stopped_by = "SIGTERM" if isinstance(exc, Terminated) else "SIGINT"
    finally:
        try:
            results.close()  # stops the pool or the Dask client
        except KeyboardInterrupt:  # a second signal while stopping: stop anyway, the store is consistent
            pass
        bar.close()
        try:
            outcome = _finish(plan, store, ex, started, t0, status, len(done), n_run)
        finally:
            store.close()
            _restore_sigterm(previous)
    outcome.signal = stopped_by
    return outcome


def _install_sigterm():
    """SIGTERM → :class:`Terminated` in the driver (only the main thread can install a handler)."""
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _on_sigterm)


def _restore_sigterm(previous) -> None:
    if previous is not None:
        signal.signal(signal.SIGTERM, previous)


def _finish(plan: BatchPlan, store: ResultsStore, ex: Executor, started: dt.datetime, t0: float, status: str,
            n_resumed: int, n_run: int) -> BatchOutcome:
    keys = pa.schema(key_fields(plan.context))
    tables = store.consolidate({"runs": runs_schema(plan.context), "vehicles": keys, "tasks": keys, "states": keys})
    runs = pq.read_table(plan.out_dir / "runs.parquet").to_pandas()
    summary = summarise(runs, plan.swept)
    summary.insert(1, "model_profile", _row_profiles(plan, summary))
    tmp = plan.out_dir / ".summary.csv.tmp"
    summary.to_csv(tmp, index=False)
    tmp.replace(plan.out_dir / "summary.csv")
    n_ok = int((runs["status"] == "ok").sum()) if len(runs) else 0
    n_error = len(runs) - n_ok
    if status == "complete" and len(runs) < len(plan.scenarios):
        status = "incomplete"
    finished = dt.datetime.now(dt.timezone.utc)
    wall = time.perf_counter() - t0
    exp = plan.experiment
    manifest = {
        "fleetsim_version": __version__,
        "experiment": {"name": exp.name, "file": str(exp.path.resolve()), "farm": str(exp.farm_path.resolve())},
        "config_hash": plan.config_hash,
        "seed": exp.spec.seed,
        "seeds": {"scheme": SEED_SCHEME, "replicates": exp.spec.replicates, "draft_spread": exp.spec.draft_spread,
                  "season_index": "position of the season in the weather dataset"},
        "systems": plan.systems,
        "model_profile": exp.spec.model_profile,
        "model_options": exp.model.model_dump(mode="json"),
        "model_overrides": exp.spec.model_options.model_dump(mode="json", exclude_none=True),
        "swept": list(plan.swept),
        "swept_paths": list(plan.swept),
        "base": base_values(exp, plan.swept),
        "sweep_mode": exp.spec.sweep.mode if exp.spec.sweep else None,
        "sweep_points": len(plan.points),
        "weather": {
            "folder": str(plan.weather.folder.resolve()),
            "name": plan.weather.name,
            "content_hash": plan.weather.content_hash,
            "kind": plan.weather.metadata.get("kind") or (plan.weather.metadata.get("provenance") or {}).get("kind"),
            "generated": plan.weather.generated,
            "seasons": plan.weather.labels,
            "season_start": _season_start(plan.weather),
        },
        "executor": ex.name,
        "workers": ex.workers,
        "started": started.isoformat(timespec="seconds"),
        "finished": finished.isoformat(timespec="seconds"),
        "wall_s": round(wall, 3),
        "status": status,
        "warnings": list(plan.warnings),
        "counts": {"scenario_years": len(plan.scenarios), "ok": n_ok, "error": n_error,
                   "pending": len(plan.scenarios) - len(runs), "run_now": n_run, "resumed": n_resumed},
        "tables": tables,
        "platform": {"python": platform.python_version(), "numpy": np.__version__, "pyarrow": pa.__version__,
                     "pandas": pd.__version__},
    }
    write_atomic_bytes(plan.out_dir / "manifest.json", json.dumps(manifest, indent=2).encode())
    return BatchOutcome(plan.out_dir, status, len(plan.scenarios), n_ok, n_error, n_resumed, n_run, wall, tables,
                        summary, manifest)


def _row_profiles(plan: BatchPlan, summary: pd.DataFrame) -> list[str]:
    """The model profile of each summary row: its point's options named (``custom`` where options differ from both
    profiles, e.g. an ablation point)."""
    model_paths = [p for p in plan.swept if p.startswith(MODEL_PREFIX)]
    if not model_paths:
        return [profile_name(plan.experiment.model)] * len(summary)
    out = []
    for _, row in summary.iterrows():
        combo = tuple((p, row[p]) for p in model_paths if row[p] is not None and not (isinstance(row[p], float) and np.isnan(row[p])))
        out.append(profile_name(point_model(plan.experiment, combo, plan.experiment.path)))
    return out


def base_values(exp: Experiment, swept: tuple[str, ...]) -> dict[str, dict[str, Any]]:
    """Per system, the value of every swept path in the system as written (its base case) — for the report to
    tell a one-at-a-time variation from the base; a path the system lacks, or ``farm.fields.X`` whose fields
    differ, is left out."""
    out: dict[str, dict[str, Any]] = {}
    model = exp.model
    for system in exp.spec.systems:
        values: dict[str, Any] = {}
        for path in swept:
            if path.startswith(MODEL_PREFIX):  # the experiment's profile and its options
                name = path[len(MODEL_PREFIX):]
                values[path] = exp.spec.model_profile if name == "profile" else getattr(model, name, None)
                continue
            parts = path.split(".")
            if parts[0] == "farm":
                if len(parts) == 3 and parts[1] == "fields":
                    vals = {getattr(f, parts[2], None) for f in exp.farm.fields}
                    if len(vals) == 1 and None not in vals:
                        values[path] = vals.pop()
                    continue
                cur: Any = exp.farm
                parts = parts[1:]
            else:
                cur = system
            for part in parts:
                cur = getattr(cur, part, None)
                if cur is None:
                    break
            if cur is not None and isinstance(cur, int | float | str | bool):
                values[path] = cur
        out[system.name] = values
    return out


def run_experiment(path: str | Path, *, out: str | Path | None = None, weather: str | Path | None = None,
                   seasons: str | int | None = None, resume: bool = True, executor: str = "local",
                   workers: int | None = None, scheduler: str | None = None, progress: bool = False) -> BatchOutcome:
    """:func:`plan_batch` then :func:`run_batch`."""
    plan = plan_batch(path, out=out, weather=weather, seasons=seasons, resume=resume)
    return run_batch(plan, executor=executor, workers=workers, scheduler=scheduler, progress=progress)
