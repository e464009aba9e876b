"""What a batch worker runs: a chunk of scenario-years → tidy Arrow tables (SPEC §13.1, §14).

The :class:`BatchContext` (specs of every sweep point, the selected weather seasons, the scenario list) goes to each
worker once — the process pool's initializer, or one broadcast ``scatter`` on Dask — and a task carries only the
``order`` numbers of its scenario-years. Per-season soil and workability are computed once per worker process and
reused by every system and sweep point (:func:`season_soil_cached`).

A scenario-year that raises is recorded as an ``error`` row (the exception's type and message, NaN metrics) and
the chunk goes on.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyarrow as pa

from fleetsim.batch.costs import failed_cost, scenario_cost
from fleetsim.batch.scenarios import ScenarioYear, scenario_generator, sweep_values
from fleetsim.config.experiment import SweepPoint
from fleetsim.config.prices import PriceBook
from fleetsim.config.schema import FarmSpec
from fleetsim.inputs.fieldwork import draft_spread_factors
from fleetsim.inputs.soil import SeasonSoil, season_soil
from fleetsim.records import (
    RECORDS,
    CostRecord,
    Record,
    RunRecord,
    StateRecord,
    TaskRecord,
    VehicleRecord,
    arrow_columns,
    arrow_fields,
)
from fleetsim.weather.dataset import WeatherSeason

log = logging.getLogger(__name__)

#: The four tidy tables of SPEC §13.1, in the store's order: one record type each (:data:`fleetsim.records.RECORDS`).
TABLES: tuple[str, ...] = tuple(RECORDS)

#: runs.parquet after the key columns: the metrics of SPEC §13.1, in order, with their Arrow types
#: (declared once, by :class:`fleetsim.records.RunRecord`).
RUN_METRICS: tuple[tuple[str, pa.DataType], ...] = tuple((n, c.arrow) for n, c in RunRecord.columns())

#: Internal column of the stored parts (the canonical order); dropped from the final tables.
ORDER_COLUMN = "_order"


@dataclass(frozen=True)
class BatchContext:
    """Everything a worker needs, sent once per worker.

    Attributes
    ----------
    token : the experiment's config hash (names the context in a worker's caches).
    seed : the experiment seed (SPEC §2).
    draft_spread : draw a draft factor per operation within the ASAE range for each scenario-year (SPEC §5).
    keep_states : keep every state change (``states.parquet``); large sweeps may leave it out.
    swept : the swept config paths (one key column each).
    sweep_types : the Arrow type of each swept column.
    points : every sweep point, keyed by (system_index, point_index).
    seasons : the selected seasons, keyed by their dataset index.
    scenarios : every scenario-year, indexed by ``order``.
    """

    token: str
    seed: int
    draft_spread: bool
    keep_states: bool
    swept: tuple[str, ...]
    sweep_types: tuple[pa.DataType, ...]
    points: Mapping[tuple[int, int], SweepPoint]
    seasons: Mapping[int, WeatherSeason]
    scenarios: tuple[ScenarioYear, ...]
    #: the experiment's price book (``prices:``): the runs get the cost columns (fleetsim.batch.costs)
    prices: PriceBook | None = None


@dataclass
class ChunkResult:
    """The tables of one chunk (each with the key columns and ``_order``) and its counts."""

    orders: tuple[int, ...]
    tables: dict[str, pa.Table]
    n_ok: int
    n_error: int


# ------------------------------------------------------------------------------------------------ per-process state
_SOIL: dict[tuple[str, str, int], SeasonSoil] = {}


def watch_parent(pid: int, every_s: float = 0.5) -> None:
    """End this process (``os._exit``) as soon as process ``pid`` is gone: a daemon thread polls it."""
    import os
    import threading
    import time

    def alive() -> bool:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:  # exists, owned by someone else
            return True
        return True

    def watch() -> None:
        while alive():
            time.sleep(every_s)
        os._exit(1)

    threading.Thread(target=watch, name="fleetsim-parent-watchdog", daemon=True).start()


def season_soil_cached(token: str, farm: FarmSpec, season_index: int, season: WeatherSeason) -> SeasonSoil:
    """The season's workability for the farm's soil settings, computed once per worker process.

    Unlike the bounded cache of :func:`fleetsim.inputs.soil.season_soil`, this one holds every selected season of
    the batch (a few hundred kB each), so runs of hundreds of seasons do not recompute the balance per point.
    """
    soil_key = farm.model_dump_json(include={"soil", "soil_model", "workability"})
    key = (token, soil_key, season_index)
    hit = _SOIL.get(key)
    if hit is None:
        if _SOIL and next(iter(_SOIL))[0] != token:
            _SOIL.clear()  # a new batch in the same process
        hit = _SOIL[key] = season_soil(farm, season)
    return hit


# ------------------------------------------------------------------------------------------------ the chunk
def run_chunk(ctx: BatchContext, orders: Sequence[int]) -> ChunkResult:
    """Run the scenario-years ``orders`` (all of one system) and return their tables."""
    from fleetsim.sim.scenario import run_scenario_year

    runs: list[RunRecord] = []
    costs: list[CostRecord] = []
    vehicles: list[tuple[ScenarioYear, list[VehicleRecord]]] = []
    tasks: list[tuple[ScenarioYear, list[TaskRecord]]] = []
    states: list[tuple[ScenarioYear, dict[str, np.ndarray]]] = []
    n_ok = n_error = 0
    for order in orders:
        sc = ctx.scenarios[order]
        point = ctx.points[(sc.system_index, sc.point_index)]
        season = ctx.seasons[sc.season_index]
        try:
            soil = season_soil_cached(ctx.token, point.farm, sc.season_index, season)
            factors = draft_spread_factors(point.farm, scenario_generator(ctx.seed, sc)) if ctx.draft_spread else None
            res = run_scenario_year(point.farm, point.system, season, soil=soil, draft_factors=factors, model=point.model)
        except Exception as exc:  # noqa: BLE001 - any failure of one scenario-year is recorded, the batch goes on
            log.info("scenario-year %s failed: %s", sc.key, exc)
            runs.append(RunRecord.failed(f"{type(exc).__name__}: {exc}"))
            if ctx.prices is not None:
                costs.append(failed_cost())
            n_error += 1
        else:
            runs.append(res.run)
            if ctx.prices is not None:
                costs.append(scenario_cost(point.farm, point.system, ctx.prices, res.run, res.vehicles, res.tasks,
                                           stop_h=res.simulated_h, bes_pool=point.model.bes_pool))
            vehicles.append((sc, res.vehicles))
            tasks.append((sc, res.tasks))
            if ctx.keep_states:
                states.append((sc, res.states))
            n_ok += 1
    scs = [ctx.scenarios[o] for o in orders]
    tables = {
        "runs": _runs_table(ctx, scs, runs, costs),
        "vehicles": _records_table(ctx, VehicleRecord, vehicles),
        "tasks": _records_table(ctx, TaskRecord, tasks),
        "states": _states_table(ctx, states),
    }
    return ChunkResult(tuple(orders), tables, n_ok, n_error)


def run_chunk_remote(ctx: BatchContext, orders: Sequence[int]) -> ChunkResult:
    """The Dask task (the context arrives once per worker as a scattered future)."""
    return run_chunk(ctx, orders)


# ------------------------------------------------------------------------------------------------ Arrow tables
def key_fields(ctx: BatchContext) -> list[pa.Field]:
    """The key columns every table starts with: system, one per swept path, season, replicate."""
    return [
        pa.field("system", pa.string()),
        *(pa.field(p, t) for p, t in zip(ctx.swept, ctx.sweep_types)),
        pa.field("season", pa.string()),
        pa.field("replicate", pa.int64()),
    ]


def runs_schema(ctx: BatchContext) -> pa.Schema:
    """The schema of runs.parquet (SPEC §13.1); with a price book, the cost columns after the run record's."""
    costs = arrow_fields(CostRecord) if ctx.prices is not None else []
    return pa.schema([*key_fields(ctx), *arrow_fields(RunRecord), *costs])


def _keys(ctx: BatchContext, sc: ScenarioYear) -> list[Any]:
    point = ctx.points[(sc.system_index, sc.point_index)]
    return [point.system_name, *sweep_values(point, ctx.swept), sc.season, sc.replicate]


def _key_columns(ctx: BatchContext, items: Sequence[tuple[ScenarioYear, int]]) -> dict[str, pa.Array]:
    """Key columns for ``n`` rows of each scenario-year in ``items`` [(scenario, n)]."""
    counts = np.array([n for _, n in items], dtype=np.int64)
    rows = pa.array(np.repeat(np.arange(len(items), dtype=np.int64), counts))
    keys = [_keys(ctx, sc) for sc, _ in items]
    out = {f.name: pa.array([k[j] for k in keys], type=f.type).take(rows) for j, f in enumerate(key_fields(ctx))}
    out[ORDER_COLUMN] = pa.array(np.repeat(np.array([sc.order for sc, _ in items], dtype=np.int64), counts))
    return out


def _runs_table(ctx: BatchContext, scs: Sequence[ScenarioYear], rows: Sequence[RunRecord],
                costs: Sequence[CostRecord] = ()) -> pa.Table:
    cols = _key_columns(ctx, [(sc, 1) for sc in scs])
    cols.update(arrow_columns(RunRecord, rows))
    if ctx.prices is not None:
        cols.update(arrow_columns(CostRecord, costs))
    schema = runs_schema(ctx).append(pa.field(ORDER_COLUMN, pa.int64()))
    return pa.table(cols, schema=schema)


def _records_table(ctx: BatchContext, record: type[Record], items: Sequence[tuple[ScenarioYear, Sequence[Record]]]) -> pa.Table:
    """A tidy table of per-vehicle or per-task records: the key columns, then the record's declared columns.

    A chunk without records (every run failed) has the key columns only; the store writes no part for it.
    """
    cols = _key_columns(ctx, [(sc, len(recs)) for sc, recs in items])
    rows = [r for _, recs in items for r in recs]
    if rows:
        cols.update(arrow_columns(record, rows))
    return pa.table(cols)


def _states_table(ctx: BatchContext, items: Sequence[tuple[ScenarioYear, dict[str, np.ndarray]]]) -> pa.Table:
    """The state changes (:class:`~fleetsim.records.StateRecord` columns, handed over as arrays)."""
    cols = _key_columns(ctx, [(sc, len(st["vehicle"])) for sc, st in items])
    for f in arrow_fields(StateRecord):
        dtype = object if pa.types.is_string(f.type) else f.type.to_pandas_dtype()
        parts = [np.asarray(st[f.name], dtype=dtype) for _, st in items]
        cols[f.name] = pa.array(np.concatenate(parts) if parts else np.array([], dtype=dtype), type=f.type)
    return pa.table(cols)


def sweep_type(values: Sequence[Any]) -> pa.DataType:
    """The Arrow type of a swept column from all its values: int64, float64, bool or (mixed) string."""
    if values and all(isinstance(v, bool) for v in values):
        return pa.bool_()
    if values and all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return pa.int64()
    if values and all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return pa.float64()
    return pa.string()
