"""The tractor process (SPEC §9, §10).

Repeat until no work is left: (1) no open field-task → ``idle``; (2) the schedule forbids work → ``rest``;
(3) the task is not workable → ``weather`` (one timeout to the next workable hour, or until the task changes);
(4) drive to the field (``transport``); (5) work for the run limit of L2020 Eq. 14 (``field_work``); (6) drive
back (``transport``); (7) if the charging policy says so, queue and recharge, swap or refuel (``charge_queue``,
``charge``).
The process asks its policies at these decision points — the dispatcher which task (1), the charging policy
whether to replenish (7) and, if it has the optional question, whether to replenish before a wait (2, 3), the
supply how (7) — and physics (precomputed per scenario) how long and how much; it never tests which class it
holds. Steps (4)–(6) are one timeout (the task interrupts it when the fleet completes
the task first; a carry-over run, when the dispatcher brings its arrival home forward) and (7) is one more (the
supply's queue is scheduled on arrival): a scenario-year costs about two SimPy events per replenishment
(docs/performance.md).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import simpy

from fleetsim.exceptions import InvariantError, PhysicsError
from fleetsim.physics.energy import field_run_time_h
from fleetsim.physics.road import RoadTrip
from fleetsim.powertrain.base import Powertrain, Store
from fleetsim.sim.carry_over import CarryOverRuns
from fleetsim.sim.charging import PROPORTIONAL, ChargingPolicy
from fleetsim.sim.dispatch import Dispatch
from fleetsim.sim.field_service import FieldServiceRuns
from fleetsim.sim.ledger import IDLE, REST, WEATHER, Ledger
from fleetsim.sim.supplies.base import Supply

_tuple_new = tuple.__new__  # Store(...) without the NamedTuple's keyword-default __new__

#: A field run shorter than this is not started (a manned window too short to reach the field and work).
MIN_RUN_H = 1e-9

#: A vehicle home with less than −this in its store [kWh] ran out on the way (round-off allowed).
STRANDED_KWH = 1e-9

#: What :meth:`Tractor._wait_before_run` returns when the dispatcher has finished: the process ends.
_FINISHED = object()

#: What :meth:`Tractor._wait_before_run` returns when the charging policy replenishes before a wait.
_REPLENISH = object()


@dataclass(frozen=True)
class Schedule:
    """When a vehicle may leave the farm (SPEC §10; model option ``working_day``).

    ``hours_per_day`` None: autonomous 24 h; else a manned window of that many hours per calendar day.
    ``counter_h`` (``working_day: counter_25h``): the authors' gate instead (system_6170, system_6187) — a counter
    of ``counter_h`` = 25 hours (0…24) opens the gate while it is below the working hours (``hours_per_day``, or
    24 for autonomous vehicles); runs are capped at the working hours and not cut at the window's end.
    """

    hours_per_day: float | None = None
    counter_h: float | None = None

    @functools.cached_property  # asked twice per field run under the counter: computed once
    def working_hours(self) -> float:
        """The gate's open hours per counter cycle, and the cap on a run [h]."""
        return 24.0 if self.hours_per_day is None else self.hours_per_day

    def closed_until(self, now_h: float) -> float | None:
        """The 25-h counter's gate: None while it is open at ``now_h``, else the time it opens again [h]."""
        cycle = self.counter_h
        assert cycle is not None
        k = math.floor(now_h / cycle)
        if now_h - k * cycle < self.working_hours:
            return None
        return (k + 1) * cycle


class Tractor(CarryOverRuns, FieldServiceRuns):
    """One vehicle: its store, its process and its share of the ledger."""

    def __init__(
        self,
        vehicle_id: int,
        env: simpy.Environment,
        *,
        powertrain: Powertrain,
        dispatcher: Dispatch,
        supply: Supply,
        ledger: Ledger,
        trips: dict[int, RoadTrip],
        schedule: Schedule,
        charging: ChargingPolicy = PROPORTIONAL,
        carry_over: bool = False,
        run_fraction: tuple[float, float] = (0.2, 1.0),
        ageing=None,
    ) -> None:
        self.id = vehicle_id
        self.env = env
        self.powertrain = powertrain
        self.dispatcher = dispatcher
        self.supply = supply
        self.charging = charging
        self._charge_while_waiting = getattr(charging, "charge_while_waiting", None)
        # the policy's optional run planning on departure (queue_aware) and the reserve a normal run keeps [kWh]
        self._plan_run = getattr(charging, "plan_run", None)
        held = getattr(charging, "held_back_wheel_kwh", None)
        self._held_kwh = held(powertrain) if held is not None else 0.0
        self.ledger = ledger
        self.account = ledger.accounts[vehicle_id]
        self.trips = trips
        self.schedule = schedule
        self.store: Store = powertrain.full_store()
        self._full = self.store
        self.battery = None  # set by a battery-exchange supply (Supply.attach)
        # a supply that serves the tractor in the field (mobile exchange): the field it stands on after a run
        # (None: at the farm) and its announcement to the supply (field_service.py)
        self._field_service = bool(getattr(supply, "serves_in_field", False))
        self.at_field: int | None = None
        self.field_request = None
        self._run: tuple | None = None  # (task, start_h, rate, run_h) while working or driving home
        self.window_day = -1
        self.window_end_h = -math.inf
        # the schedule's gates: the authors' 25-h counter, or a manned calendar window
        self._counter = schedule.counter_h is not None
        self._manned = schedule.hours_per_day is not None and not self._counter
        # the charging policy kept the store after the last run (it did not replenish)
        self._kept_store = False
        # field_runs: fixed_carry_over — the run in progress: its planned leave and arrival [h], its segments
        # [[task or None, start_h, end_h], …], the task it left for, and the wheel energy it left the field with
        # for the field work and the trip home [kWh]
        self.carry_over = carry_over
        self.run_fraction = run_fraction  # the clamp of the run fraction (system_3096 Saturation1: 0.2…1)
        self.ageing = ageing  # battery_ageing: the capacity factor of the fleet's batteries (None: no ageing)
        self._leave = math.inf
        self._home_h = math.inf  # the arrival home of a carry-over run [h]
        self._waiting_h = math.inf  # the time its timeout fires (before _home_h when carry_to moved it later) [h]
        self._arrival = math.inf
        self._segs: list[list] = []
        self._carried = False  # carry_to changed the run in progress (its segments are more than its own task)
        self._run_task = None
        self._budget_kwh = 0.0
        # a linear draw (battery-electric, diesel) is one division, _draw_battery or _draw_fuel in place of _draw:
        # wheel kWh per unit of the store field it draws from [kWh/kWh] or [kWh/L]; None: the powertrain's own draw
        # (series hybrid)
        linear = powertrain.linear_draw()
        self._wheel_kwh_per_unit = None if linear is None else linear.divisor
        if linear is not None:
            self._draw = self._draw_battery if linear.store_field == "battery_kwh" else self._draw_fuel
        self.process = env.process(self.run())

    # ------------------------------------------------------------------ the schedule
    def _manned_gate(self) -> float | None:
        """Manned schedule: None if work may start now, else the time the vehicle rests until (next midnight)."""
        now = self.env.now
        day = math.floor(now / 24.0)
        if self.window_day == day and now >= self.window_end_h:
            return (day + 1) * 24.0
        return None

    def _open_window(self) -> None:
        now = self.env.now
        day = math.floor(now / 24.0)
        if self.window_day != day:
            self.window_day = day
            assert self.schedule.hours_per_day is not None
            self.window_end_h = min(now + self.schedule.hours_per_day, (day + 1) * 24.0)

    # ------------------------------------------------------------------ the process
    def run(self):
        """The vehicle's process: (1)–(3) wait for a task it may work, (4)–(6) one field run, (7) replenish."""
        env, vid = self.env, self.id
        next_task = self.dispatcher.next_task
        trips = self.trips
        while True:
            task = next_task(vid, env._now)
            if self.at_field is not None and not self._stays_at_field(task):
                yield from self._drive_home()  # (in-field service: it cannot go on where it stands)
                continue
            wait = self._wait_before_run(task)
            if wait is not None:
                if wait is _FINISHED:
                    return
                if wait is _REPLENISH:
                    yield from self._replenish()
                else:
                    yield wait
                continue
            trip = trips[task.defn.field_n]
            cap_h = self._schedule_cap_h(task, trip)
            if cap_h is None:  # a manned window too short for a run: rest until midnight
                now = env._now
                self.ledger.set_state(vid, REST, now)
                yield env.timeout(math.floor(now / 24.0) * 24.0 + 24.0 - now)
                continue
            if self._kept_store and not self._can_run(task, trip):
                # the charging policy kept a store too low for this run: replenish first
                yield from self._replenish()
                continue
            if self.carry_over:  # the authors' field server: a fixed run that goes on with the next task
                yield from self._carry_run(task, trip, cap_h)
            elif self._field_service:  # the supply comes to the field: the run ends there (field_service.py)
                yield from self._service_run(task, trip, cap_h)
                if self.at_field is not None:
                    yield from self._replenish()
                    continue
            else:
                yield from self._field_run(task, trip, cap_h)
            if self.charging.when_to_leave(self, env._now):
                yield from self._replenish()
            else:
                self._kept_store = True

    def _wait_before_run(self, task):
        """Steps (1)–(3): the event to wait for before the vehicle may leave for ``task`` (its state is set), None
        if it may leave now, or ``_FINISHED`` when the dispatcher has no work left."""
        env, vid, disp = self.env, self.id, self.dispatcher
        set_state = self.ledger.set_state
        if task is None:
            # before the season's first period opens the fleet waits for workable soil (part of T_D)
            set_state(vid, WEATHER if disp.before_start else IDLE, env._now)
            return _FINISHED if disp.finished else disp.changed
        if task.completed_h is not None:
            # completed at this very instant: the dispatcher opens the next task (or closes the period) next
            return disp.changed
        now = env._now
        if self._manned:
            rest_until_h = self._manned_gate()
            if rest_until_h is not None:
                if self._charges_before_wait(now):
                    return _REPLENISH
                set_state(vid, REST, now)
                return env.timeout(rest_until_h - now)
        elif self._counter:
            rest_until_h = self.schedule.closed_until(now)
            if rest_until_h is not None:
                if self._charges_before_wait(now):
                    return _REPLENISH
                set_state(vid, REST, now)
                return env.timeout_at(rest_until_h)
        workable_h = self._next_workable_h(task, now)
        if workable_h > now:
            if self._charges_before_wait(now):
                return _REPLENISH
            set_state(vid, WEATHER, now)
            if workable_h == math.inf:
                return disp.changed
            return env.timeout(workable_h - now) | disp.changed
        return None

    def _charges_before_wait(self, now_h: float) -> bool:
        """Whether the charging policy replenishes the store (not full) before a wait begins (its optional
        ``charge_while_waiting``; never under the study's policies)."""
        ask = self._charge_while_waiting
        return ask is not None and self.store != self._full and ask(self, now_h)

    @staticmethod
    def _next_workable_h(task, now_h: float) -> float:
        """The first workable hour of ``task`` at or after ``now_h`` [h] (``now_h`` itself when workable, inf when
        none is left in the record): :meth:`Workability.next_workable_time_h` on the task's plain-list copy."""
        hour = int(now_h)
        if hour >= task.n_hours:
            return math.inf
        next_workable_hour = task.next_hour[hour]
        if next_workable_hour == hour:
            return now_h
        return math.inf if next_workable_hour >= task.n_hours else float(next_workable_hour)

    def _schedule_cap_h(self, task, trip: RoadTrip) -> float | None:
        """The schedule's cap on the run [h]: the counter's working hours, or what brings a manned vehicle back
        and replenished when its calendar window closes (None: too short for a run), or no cap (inf)."""
        if self._counter:
            return self.schedule.working_hours
        if self._manned:
            self._open_window()
            cap_h = self._window_run_h(trip, task.op.field_power_kw, task.defn.operation)
            return None if cap_h <= MIN_RUN_H else cap_h
        return math.inf

    def _field_run(self, task, trip: RoadTrip, cap_h: float):
        """Steps (4)–(6) in one timeout: to the field, field work until the run limit (L2020 Eq. 14, capped at
        ``cap_h``) and back to the farm.

        The vehicle registers with the task now as a worker from its arrival to its run limit; the task interrupts
        it if it is done earlier. (The trip's energy is drawn with the way back, once home.)
        """
        env, ledger, vid = self.env, self.ledger, self.id
        now = env._now
        run_h = (task.run_limit_h if (task.run_limit_h is not None and self.store == self._full)
                 else self._run_limit_h(task, trip))
        run_h = min(run_h, cap_h)
        if self._plan_run is not None:
            run_h = self._planned_run_h(task, trip, run_h, cap_h, now)
        trip_h = trip.time_h
        rate = task.op.work_rate_ha_per_h
        start = now + trip_h
        leave = start + run_h
        departed = ledger.plan_run(vid, now, start, leave)
        task.register(rate, start, leave, self.process)
        self._run = (task, start, rate, run_h)
        try:
            yield env.timeout_at(start + (run_h + trip_h))
            worked_h = run_h
        except simpy.Interrupt:  # the fleet completed the field-task
            now = env._now
            if now < start:
                # still on the road: it arrives, finds the task done and drives back
                ledger.drop_planned(vid, departed)
                self._run = None
                yield env.timeout_at(start + trip_h)
                worked_h = None
            else:
                worked_h = now - start
                self._run = (task, start, rate, worked_h)
                ledger.move_last(vid, now)
                yield env.timeout(trip_h)
        if worked_h is not None:
            self._run = None
            self._book_field_work(task, rate, worked_h)
        self._book_road(2.0 * trip.wheel_energy_kwh)
        if self._plan_run is not None:  # (a policy planned the run: check it left the store above zero)
            self._check_stranded()

    def _check_stranded(self) -> None:
        """A store below zero (beyond round-off) means the vehicle ran out of energy on its way home or to its
        swap: an InvariantError."""
        if self.store.battery_kwh < -STRANDED_KWH:
            raise InvariantError(f"vehicle {self.id} has {self.store.battery_kwh:.6g} kWh left: it ran out of "
                                 "energy before reaching the farm or its swap (a stranded vehicle)")

    def _planned_run_h(self, task, trip: RoadTrip, run_h: float, cap_h: float, now_h: float) -> float:
        """The charging policy's run in place of ``run_h`` (:meth:`QueueAwareCharging.plan_run`), checked: never
        longer than the whole store allows with both trips (L2020 Eq. 14 on all of it), nor than ``cap_h``."""
        planned_h = self._plan_run(self, task, trip, run_h, cap_h, now_h)
        most_h = field_run_time_h(self._capacity_kwh(task.defn.operation), trip.wheel_energy_kwh,
                                  task.op.field_power_kw)
        if not 0.0 < planned_h <= min(most_h, cap_h) * (1.0 + 1e-12):
            raise InvariantError(f"vehicle {self.id}: the charging policy planned a {planned_h:.6g}-h run on field "
                                 f"{task.defn.field_n}; the store allows {most_h:.6g} h with both trips, the "
                                 f"schedule {cap_h:.6g} h")
        return planned_h

    def _replenish(self):
        """Step (7): recharge, swap or refuel — in two halves around one event where the supply books it on
        arrival, else through the supply's own process."""
        self._kept_store = False
        supply = self.supply
        booked = supply.book(self)
        if booked is not None:
            done, token = booked
            yield done
            supply.finish(self, token)
        else:
            yield from supply.replenish(self)

    # ------------------------------------------------------------------ energy
    def _capacity_kwh(self, operation: str) -> float:
        """The wheel energy the store can deliver now [kWh]; with battery ageing, × the batteries' capacity factor."""
        capacity = self.powertrain.wheel_capacity_kwh(self.store, operation)
        if self.ageing is not None:
            capacity *= self.ageing.factor()
        return capacity

    def _run_limit_h(self, task, trip: RoadTrip) -> float:
        """L2020 Eq. 14: (E_wheel,now − 2 E_road(n)) / P_field [h]; the same for every run that leaves with a full
        store, so it is kept per task (not with battery ageing: the capacity falls as the season goes on)."""
        full = self.store == self._full and self.ageing is None
        if full and task.run_limit_h is not None:
            return task.run_limit_h
        run_h = self._store_run_h(task, trip, self._capacity_kwh(task.defn.operation) - self._held_kwh)
        if full:
            task.run_limit_h = run_h
        return run_h

    def _store_run_h(self, task, trip: RoadTrip, capacity_kwh: float) -> float:
        """L2020 Eq. 14 on ``capacity_kwh`` at the wheels [h]; a field the store cannot work raises."""
        run_h = field_run_time_h(capacity_kwh, trip.wheel_energy_kwh, task.op.field_power_kw)
        if run_h <= MIN_RUN_H:
            self._unreachable(task, trip, capacity_kwh)
        return run_h

    def _can_run(self, task, trip: RoadTrip) -> bool:
        """Whether the store holds enough for a field run on ``task`` (L2020 Eq. 14 above :data:`MIN_RUN_H`)."""
        capacity_kwh = self._capacity_kwh(task.defn.operation) - self._held_kwh
        return field_run_time_h(capacity_kwh, trip.wheel_energy_kwh, task.op.field_power_kw) > MIN_RUN_H

    def _unreachable(self, task, trip: RoadTrip, capacity_kwh: float) -> None:
        """Raise the :class:`PhysicsError` of a field the store cannot work (the round trip takes all of it)."""
        raise PhysicsError(
            f"vehicle {self.id} cannot work field {task.defn.field_n} ({trip.distance_km:g} km away): a full "
            f"store gives {capacity_kwh:.3f} kWh at the wheels, the round trip alone takes "
            f"{2 * trip.wheel_energy_kwh:.3f} kWh"
        )

    def _book_field_work(self, task, rate_ha_per_h: float, worked_h: float) -> None:
        """Book ``worked_h`` of field work on ``task`` at ``rate_ha_per_h``: its wheel energy (drawn from the
        store), its area, one run."""
        account = self.account
        operation = task.defn.operation
        wheel_kwh = task.op.field_power_kw * worked_h
        self._draw(wheel_kwh, operation)
        by_operation = account.wheel_field_kwh
        by_operation[operation] = by_operation.get(operation, 0.0) + wheel_kwh
        account.field_area_ha += rate_ha_per_h * worked_h
        account.runs += 1

    def _book_road(self, wheel_kwh: float) -> None:
        """Book road transport of ``wheel_kwh`` at the wheels (drawn from the store)."""
        self._draw(wheel_kwh, None)
        self.account.wheel_road_kwh += wheel_kwh

    def close(self, end_h: float) -> None:
        """Book the field work of a run cut by the season end: the area and field energy up to ``end_h``.

        The energy of a road trip in progress at the season end is not booked (nor drawn from the store), so the
        energy balance stays exact; the area worked is what the task has lost, so the area balance does too.
        """
        if self._segs:
            if end_h > self._arrival:
                self._book_segments(end_h)
            self._segs = []
            return
        if self._run is None:
            return
        task, start, rate, run_h = self._run
        if end_h < start:  # still on the road to the field: it has not worked
            self._run = None
            return
        self._book_field_work(task, rate, max(0.0, min(end_h, start + run_h) - start))
        self._run = None

    def _draw(self, wheel_kwh: float, operation: str | None) -> None:
        """Deliver ``wheel_kwh`` at the wheels from the store and book what it took (the powertrain's own draw; a
        linear draw, :meth:`Powertrain.linear_draw`, replaces this with :meth:`_draw_battery` or
        :meth:`_draw_fuel` when the tractor is built)."""
        self.store, draw = self.powertrain.draw(self.store, wheel_kwh, operation)
        account = self.account
        account.battery_drawn_kwh += draw.battery_kwh
        account.fuel_drawn_l += draw.fuel_l

    def _draw_battery(self, wheel_kwh: float, operation: str | None) -> None:
        """A battery-electric draw: the powertrain's one division, inlined."""
        battery_kwh = wheel_kwh / self._wheel_kwh_per_unit
        self.store = _tuple_new(Store, (self.store.battery_kwh - battery_kwh, 0.0))
        self.account.battery_drawn_kwh += battery_kwh

    def _draw_fuel(self, wheel_kwh: float, operation: str | None) -> None:
        """A diesel draw: the powertrain's one division, inlined."""
        litres = wheel_kwh / self._wheel_kwh_per_unit
        self.store = _tuple_new(Store, (0.0, self.store.fuel_l - litres))
        self.account.fuel_drawn_l += litres

    def _window_run_h(self, trip: RoadTrip, field_power_kw: float, operation: str) -> float:
        """The longest field run that brings the vehicle back and replenished when its window closes.

        Replenishment time is linear in the energy used, so the bound solves
        now + 2 t_trip + t_run + service(trips + P_field t_run) = window end for t_run.
        """
        now = self.env.now
        full = self.powertrain.full_store()
        after_trips, _ = self.powertrain.draw(full, 2.0 * trip.wheel_energy_kwh, None)
        base = self.supply.service_time_h(after_trips)
        after_hour, _ = self.powertrain.draw(after_trips, field_power_kw, operation)
        per_hour = self.supply.service_time_h(after_hour) - base
        return (self.window_end_h - now - 2.0 * trip.time_h - base) / (1.0 + per_hour)
