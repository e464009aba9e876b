"""The tractor process (SPEC §9, §10).

Repeat until no work is left: (1) no open field-task → ``idle``; (2) the schedule forbids work → ``rest``;
(3) the task is not workable → ``weather`` (one timeout to the next workable hour, or until the task changes);
(4) drive to the field (``transport``); (5) work for the run limit of L2020 Eq. 14 (``field_work``); (6) drive
back (``transport``); (7) queue and recharge, swap or refuel (``charge_queue``, ``charge``).
The process only asks physics (precomputed per scenario) how long and how much; steps (4)–(6) are one timeout (the
task interrupts it when the fleet completes the task first) and (7) is one more (the supply's queue is scheduled on
arrival).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import simpy

from fleetsim.exceptions import PhysicsError
from fleetsim.physics.road import RoadTrip
from fleetsim.powertrain.base import Powertrain, Store
from fleetsim.powertrain.diesel import Diesel
from fleetsim.powertrain.electric import BatteryElectric
from fleetsim.sim.dispatch import SlotThenField
from fleetsim.sim.ledger import IDLE, REST, WEATHER, Ledger

_tuple_new = tuple.__new__  # Store(...) without the NamedTuple's keyword-default __new__

#: A field run shorter than this is not started (a manned window too short to reach the field and work).
MIN_RUN_H = 1e-9


@dataclass(frozen=True)
class Schedule:
    """``hours_per_day`` None: autonomous 24 h; else a manned window of that many hours per calendar day."""

    hours_per_day: float | None = None


class Tractor:
    """One vehicle: its store, its process and its share of the ledger."""

    def __init__(
        self,
        vehicle_id: int,
        env: simpy.Environment,
        *,
        powertrain: Powertrain,
        dispatcher,
        supply,
        ledger: Ledger,
        trips: dict[int, RoadTrip],
        schedule: Schedule,
    ) -> None:
        self.id = vehicle_id
        self.env = env
        self.powertrain = powertrain
        self.dispatcher = dispatcher
        self.supply = supply
        self.ledger = ledger
        self.trips = trips
        self.schedule = schedule
        self.store: Store = powertrain.full_store()
        self._full = self.store
        self.battery = None  # set by a battery-exchange supply
        self._run: tuple | None = None  # (task, start_h, rate, run_h) while working or driving home
        self.window_day = -1
        self.window_end_h = -math.inf
        # the linear powertrains' draw is inlined in _draw: its divisor [-] or kWh/L·[-], None for any other
        self._electric = isinstance(powertrain, BatteryElectric)
        if self._electric:
            self._linear_ce = powertrain.chain_efficiency
        elif isinstance(powertrain, Diesel):
            self._linear_ce = powertrain.kwh_per_l * powertrain.chain_efficiency
        else:
            self._linear_ce = None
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
        # The DES's hottest loop: attribute look-ups are bound to locals, the ledger's state records and the linear
        # powertrains' draws are inlined (the same arithmetic as Ledger.set_state and Powertrain.draw).
        env, ledger, disp, vid = self.env, self.ledger, self.dispatcher, self.id
        account = ledger.accounts[vid]
        set_state = ledger.set_state
        plan_run = ledger.plan_run
        timeout = env.timeout
        timeout_at = env.timeout_at
        trips = self.trips
        supply = self.supply
        book = getattr(supply, "book", None)
        finish = getattr(supply, "finish", None)
        manned = self.schedule.hours_per_day is not None
        draw = self._draw
        electric, ce = self._electric, self._linear_ce
        process = self.process
        Interrupt = simpy.Interrupt
        while True:
            task = disp.current if disp.__class__ is SlotThenField else disp.task_for(vid)
            if task is None:
                set_state(vid, IDLE, env._now)
                if disp.finished:
                    return
                yield disp.changed
                continue
            if task.completed_h is not None:
                # completed at this very instant: the dispatcher opens the next task (or closes the period) next
                yield disp.changed
                continue
            now = env._now
            if manned:
                rest_until = self._manned_gate()
                if rest_until is not None:
                    set_state(vid, REST, now)
                    yield timeout(rest_until - now)
                    continue
            # the workability check of Workability.next_workable_time_h on the task's plain-list copy
            h = int(now)
            if h >= task.n_hours:
                t_ok = math.inf
            else:
                nxt = task.next_hour[h]
                t_ok = now if nxt == h else (math.inf if nxt >= task.n_hours else float(nxt))
            if t_ok > now:
                set_state(vid, WEATHER, now)
                if t_ok == math.inf:
                    yield disp.changed
                else:
                    yield timeout(t_ok - now) | disp.changed
                continue

            op = task.op
            trip = trips[task.defn.field_n]
            run_h = task.run_limit_h if (task.run_limit_h is not None and self.store == self._full) else self._run_limit_h(task, trip)
            if manned:
                self._open_window()
                run_h = min(run_h, self._window_run_h(trip, op.field_power_kw, task.defn.operation))
                if run_h <= MIN_RUN_H:
                    set_state(vid, REST, now)
                    yield timeout(math.floor(now / 24.0) * 24.0 + 24.0 - now)
                    continue

            # (4) to the field, (5) field work and (6) back to the farm in one timeout: the vehicle registers with
            # the task now as a worker from its arrival to its run limit; the task interrupts it if it is done
            # earlier. (The trip's energy is drawn with the way back, once home.)
            trip_h = trip.time_h
            rate = op.work_rate_ha_per_h
            start = now + trip_h
            leave = start + run_h
            departed = plan_run(vid, now, start, leave)
            task.register(rate, start, leave, process)
            self._run = (task, start, rate, run_h)
            try:
                yield timeout_at(start + (run_h + trip_h))
                worked_h = run_h
            except Interrupt:  # the fleet completed the field-task
                now = env._now
                if now < start:
                    # still on the road: it arrives, finds the task done and drives back
                    ledger.drop_planned(vid, departed)
                    self._run = None
                    yield timeout_at(start + trip_h)
                    worked_h = None
                else:
                    worked_h = now - start
                    self._run = (task, start, rate, worked_h)
                    ledger.move_last(vid, now)
                    yield timeout(trip_h)
            if worked_h is not None:
                self._run = None
                operation = task.defn.operation
                wheel = op.field_power_kw * worked_h
                if electric:  # _draw, inlined for the battery-electric powertrain
                    battery = wheel / ce
                    self.store = _tuple_new(Store, (self.store.battery_kwh - battery, 0.0))
                    account.battery_drawn_kwh += battery
                else:
                    draw(wheel, operation)
                ops = account.wheel_field_kwh
                ops[operation] = ops.get(operation, 0.0) + wheel
                account.field_area_ha += rate * worked_h
                account.runs += 1
            road = 2.0 * trip.wheel_energy_kwh
            if electric:  # _draw, inlined for the battery-electric powertrain
                battery = road / ce
                self.store = _tuple_new(Store, (self.store.battery_kwh - battery, 0.0))
                account.battery_drawn_kwh += battery
            else:
                draw(road, None)
            account.wheel_road_kwh += road
            # (7) recharge, swap or refuel (in two halves around one event where the supply offers it)
            booked = book(self) if book is not None else None
            if booked is not None:
                done, token = booked
                yield done
                finish(self, token)
            else:  # (a supply without book, or a case it leaves to replenish)
                yield from supply.replenish(self)

    def _run_limit_h(self, task, trip: RoadTrip) -> float:
        """L2020 Eq. 14: (E_wheel,now − 2 E_road(n)) / P_field [h]; the same for every run that leaves with a full
        store, so it is kept per task."""
        full = self.store == self._full
        if full and task.run_limit_h is not None:
            return task.run_limit_h
        capacity = self.powertrain.wheel_capacity_kwh(self.store, task.defn.operation)
        run_h = (capacity - 2.0 * trip.wheel_energy_kwh) / task.op.field_power_kw
        if run_h <= MIN_RUN_H:
            raise PhysicsError(
                f"vehicle {self.id} cannot work field {task.defn.field_n} ({trip.distance_km:g} km away): a full "
                f"store gives {capacity:.3f} kWh at the wheels, the round trip alone takes "
                f"{2 * trip.wheel_energy_kwh:.3f} kWh"
            )
        if full:
            task.run_limit_h = run_h
        return run_h

    def close(self, end_h: float) -> None:
        """Book the field work of a run cut by the season end: the area and field energy up to ``end_h``.

        The energy of a road trip in progress at the season end is not booked (nor drawn from the store), so the
        energy balance stays exact; the area worked is what the task has lost, so the area balance does too.
        """
        if self._run is None:
            return
        task, start, rate, run_h = self._run
        if end_h < start:  # still on the road to the field: it has not worked
            self._run = None
            return
        worked_h = max(0.0, min(end_h, start + run_h) - start)
        op = task.op
        wheel = op.field_power_kw * worked_h
        self._draw(wheel, task.defn.operation)
        account = self.ledger.accounts[self.id]
        account.wheel_field_kwh[task.defn.operation] = account.wheel_field_kwh.get(task.defn.operation, 0.0) + wheel
        account.field_area_ha += rate * worked_h
        account.runs += 1
        self._run = None

    def _draw(self, wheel_kwh: float, operation: str | None) -> None:
        ce = self._linear_ce
        account = self.ledger.accounts[self.id]
        if ce is None:
            self.store, draw = self.powertrain.draw(self.store, wheel_kwh, operation)
            account.battery_drawn_kwh += draw.battery_kwh
            account.fuel_drawn_l += draw.fuel_l
        elif self._electric:  # BatteryElectric.draw, inlined
            battery = wheel_kwh / ce
            self.store = _tuple_new(Store, (self.store.battery_kwh - battery, 0.0))
            account.battery_drawn_kwh += battery
        else:  # Diesel.draw, inlined
            litres = wheel_kwh / ce
            self.store = Store(0.0, self.store.fuel_l - litres)
            account.fuel_drawn_l += litres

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
