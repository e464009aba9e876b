"""One scenario-year: a system on a farm through one weather season (SPEC §1, §9–§11).

:func:`run_scenario_year` is a plain function of frozen specs and a season, so any batch worker can call it. It
builds the environment, the field-tasks, the dispatcher, the energy supply and the tractors, runs the season,
checks the run's invariants (raising :class:`~fleetsim.exceptions.InvariantError` with the numbers) and returns
tidy records.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from heapq import heappush
from typing import Any

import numpy as np
import simpy
from simpy.events import NORMAL

from fleetsim.config.model import PROFILES, ModelOptions, authors_constants
from fleetsim.config.schema import FarmSpec, MannedSchedule, SystemSpec
from fleetsim.exceptions import InvariantError
from fleetsim.inputs.fieldwork import field_operations
from fleetsim.inputs.road import road_trips
from fleetsim.inputs.soil import SPRING_HOURS, SeasonSoil, season_soil
from fleetsim.physics.battery import capacity_factor, coefficients_for
from fleetsim.physics.energy import field_run_time_h
from fleetsim.physics.road import authors_road_speed_kmh
from fleetsim.powertrain import make_powertrain
from fleetsim.records import RunRecord, TaskRecord, VehicleRecord
from fleetsim.sim.charging import make_charging_policy, store_vehicle
from fleetsim.sim.dispatch import Period, make_dispatch
from fleetsim.sim.ledger import STATES, Ledger
from fleetsim.sim.supplies import SupplyContext, make_supply, supply_vehicles
from fleetsim.sim.tasks import FieldTask, TaskDef
from fleetsim.sim.tractor import MIN_RUN_H, Schedule, Tractor
from fleetsim.weather.dataset import WeatherSeason

_new_event = object.__new__

#: Relative tolerance of the energy and area balances.
BALANCE_RTOL = 1e-9

#: The ``physical`` model profile (the default of a run).
PHYSICAL = PROFILES["physical"]

#: The cycle of the authors' working-day counter (system_6170: Counter Limited 0…24, one count an hour) [h].
COUNTER_CYCLE_H = 25.0


class FleetEnv(simpy.Environment):
    """A thin ``simpy.Environment`` carrying the run's ledger (desmod style)."""

    def __init__(self, ledger: Ledger) -> None:
        super().__init__()
        self.ledger = ledger

    def timeout_at(self, at_h: float, value: Any = None) -> simpy.Event:
        """A timeout that fires at the absolute time ``at_h`` [h] (``env.timeout(at_h - now)`` would round
        ``now + (at_h − now)``): the same heap entry as :class:`simpy.Timeout` at normal priority."""
        ev = _new_event(simpy.Event)  # (Event.__init__, inlined)
        ev.env = self
        ev.callbacks = []
        ev._ok = True
        ev._value = value
        heappush(self._queue, (at_h, NORMAL, next(self._eid), ev))
        return ev

    @property
    def events_scheduled(self) -> int:
        """Number of events scheduled so far (SimPy's own event id counter)."""
        return int(repr(self._eid)[6:-1])


@dataclass
class ScenarioResult:
    """The output records of one scenario-year (:mod:`fleetsim.records`).

    ``states``: one array per :class:`~fleetsim.records.StateRecord` field; ``simulated_h``: the span the DES ran
    [h] (the season end, or earlier when every task was done) — every vehicle's state hours sum to it; it is not a
    column of ``runs``.
    """

    run: RunRecord
    vehicles: list[VehicleRecord]
    tasks: list[TaskRecord]
    states: dict[str, np.ndarray]
    simulated_h: float
    events: int = 0
    extra: dict[str, Any] = field(default_factory=dict)


def task_definitions(farm: FarmSpec, period_end_task: bool = False) -> list[TaskDef]:
    """The field-tasks in work order: slot by slot, fields in order n (SPEC §3).

    ``period_end_task`` (model option, the authors' field chart chart_301): after a period's last slot the chart
    re-enters the period with task X_last + 1 on field 1, so each period ends with one extra field-task — the next
    slot's operation for the first field's crop, on the first field (past the last slot, the task switch's last
    port: the last slot again). No extra task where that crop has no operation there (the chart skips it).
    """
    fields = sorted(farm.fields, key=lambda f: f.n)
    slots = farm.slots
    out: list[TaskDef] = []
    for s, slot in enumerate(slots, start=1):
        for f in fields:
            op = slot.operations.get(f.crop)
            if op is not None:
                out.append(TaskDef(len(out), slot.period, s, f.n, f.crop, op, f.area_ha, f.distance_km))
        if period_end_task and (s == len(slots) or slots[s].period != slot.period):
            x = min(s + 1, len(slots))  # X_last + 1; past the end, the switch's last port
            first = fields[0]
            op = slots[x - 1].operations.get(first.crop)
            if op is not None:
                out.append(TaskDef(len(out), slot.period, x, first.n, first.crop, op, first.area_ha,
                                   first.distance_km, extra=True))
    return out


class FleetAgeing:
    """The batteries' capacity factor under ``battery_ageing`` (system_5122): f(c) with c = the cycles at the season
    start + the fleet's charges (CC) or swaps (BES) so far / the number of batteries."""

    def __init__(self, ledger: Ledger, n_batteries: int, cycles_at_start: float, coefficients: tuple[float, ...]):
        self.accounts = ledger.accounts
        self.n_batteries = n_batteries
        self.cycles_at_start = cycles_at_start
        self.coefficients = coefficients

    def cycles(self) -> float:
        done = sum(a.charges + a.swaps for a in self.accounts)
        return self.cycles_at_start + done / self.n_batteries

    def factor(self) -> float:
        return capacity_factor(self.cycles(), self.coefficients)


def battery_run_of(vehicle, model: ModelOptions) -> str:
    """The ``battery_run`` option as it applies to ``vehicle`` (battery-electric only; the others: the wheel chain)."""
    return model.battery_run if vehicle.powertrain == "battery_electric" else "wheel_chain"


def road_speed_of(model: ModelOptions) -> float | None:
    """The constant road speed of ``road_speed: authors_constant`` [km/h], or None for the paper's cruise profile."""
    if model.road_speed != "authors_constant":
        return None
    c = authors_constants()
    return authors_road_speed_kmh(c["road_accel_distance_km"], c["road_accel_time_h"])


def season_end_h(farm: FarmSpec, season: WeatherSeason) -> float:
    end = float(season.n_hours)
    return min(end, farm.season_end_h) if farm.season_end_h is not None else end


def field_tasks(env: simpy.Environment, farm: FarmSpec, season: WeatherSeason, soil: SeasonSoil,
                ops: Mapping[str, Any], model: ModelOptions,
                task_defs: tuple[tuple[TaskDef, str], ...] | None = None) -> tuple[list[FieldTask], list[Period]]:
    """The season's field-tasks in work order and the periods that hold them (SPEC §3); ``ops``: the field operation
    of each operation name (:func:`fleetsim.inputs.fieldwork.field_operations`); ``task_defs``: the definitions
    with each one's workability criterion (:attr:`StaticParts.task_defs`; made from the farm when None)."""
    if task_defs is None:
        task_defs = tuple((d, str(farm.workability.criterion(d.operation)))
                          for d in task_definitions(farm, model.period_end_task))
    tasks: list[FieldTask] = []
    by_period: dict[str, list[FieldTask]] = {p.name: [] for p in farm.periods}
    for d, criterion in task_defs:
        w = soil.workability[criterion]
        # the next_hour table as a plain list, one per criterion and season, shared by its tasks
        t = FieldTask(env, d, ops[d.operation], w, w.next_hour_list)
        tasks.append(t)
        by_period[d.period].append(t)
    periods = []
    for p in farm.periods:
        opens = None if p.opens == "first_workable" else float(season.hour_of_date(p.opens))
        periods.append(Period(p.name, opens, by_period[p.name]))
    return tasks, periods


def grid_multiplier_of(vehicle, battery_run: str) -> float:
    """Grid kWh per kWh put into a battery × this [-]: under ``battery_run: eq2_window`` the authors' energy block
    (system_4725; L2020 Eq. 16), grid = wheel energy / (η_m η_t η_b η_c), i.e. the battery kWh put back
    (wheel / η_b) / (η_c η_m η_t); 1 otherwise."""
    if battery_run != "eq2_window":
        return 1.0
    assert vehicle.battery is not None
    return 1.0 / (vehicle.battery.motor_efficiency * vehicle.transmission_efficiency)


def fleet_ageing(system: SystemSpec, model: ModelOptions, authors: Mapping[str, Any], ledger: Ledger,
                 n_batteries: int) -> FleetAgeing:
    """The batteries' ageing under ``battery_ageing`` (system_5122): the authors' cubic for this charger power and
    battery, over ``n_batteries`` batteries from ``battery_cycles_at_start``."""
    battery = system.vehicles.battery
    assert battery is not None
    coefficients = coefficients_for(authors["ageing_coefficients"], system.energy_supply.charger_power_kw,
                                    battery.rated_kwh, authors["ageing_c_rate_limits"])
    return FleetAgeing(ledger, n_batteries, model.battery_cycles_at_start, coefficients)


@dataclass(frozen=True)
class StaticParts:
    """What a scenario-year builds from its specs alone, the same in every season: the powertrain, the field
    operations, the road trips and the field-task definitions with the workability criterion of each
    (:func:`static_parts`). All of it is read-only during a run."""

    powertrain: Any
    ops: Mapping[str, Any]
    trips: Mapping[int, Any]
    task_defs: tuple[tuple[TaskDef, str], ...]
    battery_run: str


#: The last few :class:`StaticParts` by the identity of their specs (a batch chunk runs one sweep point over many
#: seasons): (farm, system, model, parts); the specs are kept, so an id is never reused while its entry lives.
_STATIC: dict[tuple[int, int, int], tuple[FarmSpec, SystemSpec, ModelOptions, StaticParts]] = {}
_STATIC_MAX = 16


def static_parts(farm: FarmSpec, system: SystemSpec, model: ModelOptions,
                 draft_factors: Mapping[str, float] | None = None) -> StaticParts:
    """The season-independent parts of a scenario-year of ``system`` on ``farm`` under ``model``; kept for the
    last few spec triples unless ``draft_factors`` (a Monte Carlo replicate's own draft) are given."""
    key = (id(farm), id(system), id(model))
    hit = _STATIC.get(key) if draft_factors is None else None
    if hit is not None and hit[0] is farm and hit[1] is system and hit[2] is model:
        return hit[3]
    vehicle = system.vehicles
    battery_run = battery_run_of(vehicle, model)
    defs = tuple((d, str(farm.workability.criterion(d.operation))) for d in task_definitions(farm, model.period_end_task))
    parts = StaticParts(powertrain=make_powertrain(store_vehicle(system), farm, draft_factors, battery_run=battery_run),
                        ops=field_operations(farm, vehicle, draft_factors),
                        trips=road_trips(farm, vehicle, road_speed_of(model)), task_defs=defs, battery_run=battery_run)
    if draft_factors is None:
        if len(_STATIC) >= _STATIC_MAX:
            _STATIC.pop(next(iter(_STATIC)))
        _STATIC[key] = (farm, system, model, parts)
    return parts


def run_scenario_year(
    farm: FarmSpec,
    system: SystemSpec,
    season: WeatherSeason,
    *,
    soil: SeasonSoil | None = None,
    draft_factors: Mapping[str, float] | None = None,
    model: ModelOptions | None = None,
) -> ScenarioResult:
    """Simulate ``system`` on ``farm`` through ``season`` and return its records (SPEC §11).

    ``soil``: the season's precomputed workability (computed and cached when None); ``draft_factors``: per-operation
    draft multipliers of a Monte Carlo replicate (:func:`fleetsim.inputs.fieldwork.draft_spread_factors`); ``model``: the
    model options the DES reads (SPEC §16, :class:`fleetsim.config.model.ModelOptions`; default ``physical``). The
    spec-level options (mass, areas, soil) are expected to be applied to ``farm`` and ``system`` already
    (:func:`fleetsim.config.model.apply_model`).
    """
    model = model if model is not None else PHYSICAL
    soil = soil if soil is not None else season_soil(farm, season)
    vehicle = system.vehicles
    n = vehicle.count
    ledger = Ledger(n, supply_vehicles(system.energy_supply))
    env = FleetEnv(ledger)
    electric = vehicle.powertrain == "battery_electric"
    parts = static_parts(farm, system, model, draft_factors)
    battery_run = parts.battery_run
    powertrain = parts.powertrain
    authors = authors_constants() if model != PHYSICAL else None
    trips = parts.trips

    tasks, periods = field_tasks(env, farm, season, soil, parts.ops, model, parts.task_defs)
    carry = model.field_runs == "fixed_carry_over"
    dispatcher = make_dispatch(system.dispatch, env, periods, carry_over=carry)
    charging = make_charging_policy(system, model)
    supply = make_supply(system.energy_supply, SupplyContext(env, ledger, powertrain, n, charging=charging,
                                                             grid_multiplier=grid_multiplier_of(vehicle, battery_run),
                                                             bes_pool=model.bes_pool))
    if carry and not getattr(supply, "supports_carry_over", True):
        raise ValueError(f"energy supply {system.energy_supply.kind!r} cannot run the carry-over field runs of "
                         "field_runs: fixed_carry_over (batch.checks refuses the combination before a batch runs)")
    schedule = Schedule(system.schedule.hours_per_day if isinstance(system.schedule, MannedSchedule) else None,
                        counter_h=COUNTER_CYCLE_H if model.working_day == "counter_25h" else None)
    ageing = None
    if model.battery_ageing and electric:
        assert authors is not None
        ageing = fleet_ageing(system, model, authors, ledger, supply.battery_count(n))
    run_fraction = (authors["run_fraction_min"], authors["run_fraction_max"]) if authors is not None else (0.2, 1.0)

    end_h = season_end_h(farm, season)
    for v in range(n):
        ledger.set_state(v, "idle", 0.0)
    tractors = [
        Tractor(v, env, powertrain=powertrain, dispatcher=dispatcher, supply=supply, ledger=ledger, trips=trips,
                schedule=schedule, charging=charging, carry_over=carry, run_fraction=run_fraction, ageing=ageing)
        for v in range(n)
    ]
    dispatcher.attach(tractors)
    for tr in tractors:
        supply.attach(tr)
    dispatcher.start()
    stop = env.all_of([tr.process for tr in tractors]) | env.timeout(end_h)
    env.run(until=stop)
    stop_h = min(env.now, end_h)
    supply.close(stop_h)
    ledger.close(stop_h)
    for tr in tractors:
        tr.close(stop_h)

    check_invariants(ledger, tasks, tractors, supply, n)
    return _records(farm, system, season, soil, ledger, tasks, periods, tractors, stop_h, env.events_scheduled)


def unreachable_task(farm: FarmSpec, system: SystemSpec, model: ModelOptions | None = None) -> str | None:
    """Why a full store cannot do one field run of some task (its round trip alone takes all of it), or None.

    The same arithmetic as the DES's run limit (L2020 Eq. 14) on a full store: deterministic, so a sweep point
    that would fail in every season is rejected before anything runs. Series hybrids are checked by their run.
    """
    model = model if model is not None else PHYSICAL
    vehicle = system.vehicles
    if vehicle.powertrain == "series_hybrid":
        return None
    powertrain = make_powertrain(store_vehicle(system), farm, None, battery_run=battery_run_of(vehicle, model))
    trips = road_trips(farm, vehicle, road_speed_of(model))
    ops = field_operations(farm, vehicle)
    full = powertrain.full_store()
    for d in task_definitions(farm, model.period_end_task):
        capacity = powertrain.wheel_capacity_kwh(full, d.operation)
        trip = trips[d.field_n]
        if field_run_time_h(capacity, trip.wheel_energy_kwh, ops[d.operation].field_power_kw) <= MIN_RUN_H:
            return (f"a full store gives {capacity:.3f} kWh at the wheels, the round trip to field {d.field_n} "
                    f"({trip.distance_km:g} km) alone takes {2 * trip.wheel_energy_kwh:.3f} kWh: no field run is possible")
    return None


def check_invariants(ledger: Ledger, tasks: list[FieldTask], tractors: list[Tractor], supply, n: int) -> None:
    """The invariants of SPEC §15, checked on every run; a broken one raises with the numbers."""
    ledger.check_time()
    # energy drawn = energy put back + (initial stored − final stored)
    initial = supply.initial_energy(n)
    final = supply.stored_energy(tractors)
    drawn_b = sum(a.battery_drawn_kwh for a in ledger.accounts)
    drawn_f = sum(a.fuel_drawn_l for a in ledger.accounts)
    for what, drawn, back, init, fin in (
        ("battery energy (kWh)", drawn_b, ledger.battery_charged_kwh, initial.battery_kwh, final.battery_kwh),
        ("diesel (L)", drawn_f, ledger.fuel_refuelled_l, initial.fuel_l, final.fuel_l),
    ):
        expected = back + init - fin
        if abs(drawn - expected) > BALANCE_RTOL * max(1.0, abs(drawn), abs(init)):
            raise InvariantError(f"{what} balance broken: drawn {drawn:.9g}, recharged {back:.9g} + stored "
                                 f"{init:.9g} → {fin:.9g} gives {expected:.9g}")
    supply.check(tractors)
    # area worked + area unfinished = area required
    worked = sum(a.field_area_ha for a in ledger.accounts)
    unfinished = sum(t.remaining_at_end() for t in tasks)
    required = sum(t.defn.area_ha for t in tasks)
    if abs(worked + unfinished - required) > 1e-6 * max(required, 1.0):
        raise InvariantError(f"area balance broken: worked {worked:.9g} ha + unfinished {unfinished:.9g} ha ≠ "
                             f"required {required:.9g} ha")


def active_hours(periods: list[Period], stop_h: float) -> float:
    """T_D in hours (SPEC §11): from the season start (t = 0) to the completion of the last task, less the idle
    gaps between periods — the authors' ``Days = (Clock − T_1 − T_2 − T_3)/24`` (system_1666), which counts the
    wait for the first workable hour of spring. A period still open at ``stop_h`` counts to ``stop_h``; so does a
    first period that never opened (its soil never became workable): the whole season was spent waiting."""
    worked = [p for p in periods if p.tasks]
    if not worked:
        return 0.0
    if worked[0].opened_h is None:
        return stop_h
    active_h = 0.0
    for i, p in enumerate(worked):
        if p.opened_h is not None:
            start = 0.0 if i == 0 else p.opened_h
            active_h += (p.done_h if p.done_h is not None else stop_h) - start
    return active_h


def _period_days(p: Period, stop_h: float) -> float:
    """A period's own field-tasks, opening to completion (a period-end re-entry task is not one of them) [d]."""
    if p.opened_h is None or p.tasks_done_h is None:
        return math.nan
    return (p.tasks_done_h - p.opened_h) / 24.0


def _records(farm, system, season, soil, ledger: Ledger, tasks, periods, tractors, stop_h: float, events: int) -> ScenarioResult:
    """The run's output records (:mod:`fleetsim.records`): its run, vehicle and task records and its state columns."""
    unfinished_ha = [t.remaining_at_end() for t in tasks]
    wheel_ops: dict[str, float] = {}
    for a in ledger.accounts:
        for k, val in a.wheel_field_kwh.items():
            wheel_ops[k] = wheel_ops.get(k, 0.0) + val
    return ScenarioResult(run=run_record(farm, soil, ledger, tasks, periods, stop_h, unfinished_ha),
                          vehicles=ledger.vehicle_records(), tasks=task_records(tasks, unfinished_ha),
                          states=ledger.state_columns(), simulated_h=stop_h, events=events,
                          extra={"wheel_field_kwh_by_operation": wheel_ops})


def run_record(farm: FarmSpec, soil: SeasonSoil, ledger: Ledger, tasks: list[FieldTask], periods: list[Period],
               stop_h: float, unfinished_ha: list[float]) -> RunRecord:
    """The :class:`~fleetsim.records.RunRecord` of a finished run (SPEC §11); a metric the record does not declare,
    or one it declares and this leaves out, raises :class:`~fleetsim.records.RecordFieldError`.

    ``unfinished_ha``: each task's area left at ``stop_h`` [ha] (``FieldTask.remaining_at_end``, in task order)."""
    hours = ledger.state_hours()[:ledger.n_tractors]  # the fleet's (a mobile supply's service vehicles follow)
    days = hours / 24.0
    by_name = {p.name: p for p in periods}
    spring = periods[0] if periods else None
    field_transport_h = hours[:, STATES.index("field_work")].sum() + hours[:, STATES.index("transport")].sum()
    waits = ledger.queue_waits
    acc = ledger.accounts
    spring_end = min(SPRING_HOURS, soil.n_hours)
    run: dict[str, Any] = {
        "complete": all(t.completed_h is not None for t in tasks),
        "t_d_days": active_hours(periods, stop_h) / 24.0,
        "t_spring_days": (
            (spring.tasks_done_h - spring.opened_h) / 24.0
            if spring is not None and spring.tasks_done_h is not None and spring.opened_h is not None else math.nan
        ),
        "t_summer_days": _period_days(by_name["summer"], stop_h) if "summer" in by_name else math.nan,
        "t_autumn_days": _period_days(by_name["autumn"], stop_h) if "autumn" in by_name else math.nan,
        "first_workable_h": soil.tillage.next_workable_time_h(0.0),
        "grid_energy_kwh": ledger.grid_kwh,
        "diesel_l": sum(a.fuel_drawn_l for a in acc),
        "wheel_energy_kwh": sum(a.wheel_road_kwh + sum(a.wheel_field_kwh.values()) for a in acc),
        "charges": sum(a.charges for a in acc),
        "swaps": sum(a.swaps for a in acc),
        "refuels": sum(a.refuels for a in acc),
        "queue_wait_h_mean": float(np.mean(waits)) if waits else 0.0,
        "queue_length_max": ledger.queue_length_max,
        "hours_per_ha": field_transport_h / farm.total_area_ha,
        "unfinished_ha": sum(unfinished_ha),
    }
    for i, s in enumerate(STATES):
        run[f"{s}_days"] = float(days[:, i].mean())
    run["workable_fraction_tillage"] = soil.tillage.workable_fraction()
    run["workable_fraction_ploughing"] = soil.ploughing.workable_fraction()
    run["workable_fraction_tillage_spring"] = soil.tillage.workable_fraction(0, spring_end)
    run["workable_fraction_ploughing_spring"] = soil.ploughing.workable_fraction(0, spring_end)
    return RunRecord.from_mapping(run)


def task_records(tasks: list[FieldTask], unfinished_ha: list[float]) -> list[TaskRecord]:
    """One :class:`~fleetsim.records.TaskRecord` per field-task, in the task list's order."""
    out = []
    for t, left_ha in zip(tasks, unfinished_ha, strict=True):
        d, op = t.defn, t.op
        out.append(TaskRecord(
            task=d.index, period=d.period, slot=d.slot, field=d.field_n, crop=d.crop, operation=d.operation,
            extra=d.extra, area_ha=d.area_ha, distance_km=d.distance_km, width_m=op.width_m,
            field_power_kw=op.field_power_kw, work_rate_ha_per_h=op.work_rate_ha_per_h,
            opened_h=t.opened_h if t.opened_h is not None else math.nan,
            completed_h=t.completed_h if t.completed_h is not None else math.nan,
            unfinished_ha=left_ha,
        ))
    return out
