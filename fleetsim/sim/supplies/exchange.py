"""BES: the battery-exchange station (SPEC §8, L2020 §2.7.1).

A returning vehicle takes a full battery from the station's store (queueing when none is full), the swap takes
``swap_time_min``, and its depleted battery queues for one of the N_C chargers, charges to θ_max and goes back to
the store — or straight to the vehicle it was promised to.

One station, one set of steps — :meth:`BatteryExchange._fit` (the swap itself), :meth:`BatteryExchange._charge`
(a depleted battery onto the charger queue) and :meth:`BatteryExchange._charged` (a charged battery to the vehicle
waiting for it or to the store) — under one of two queue disciplines, chosen by ``swap_stations``:

- ``unlimited`` (the study's station): deterministic, so a vehicle's swap and its depleted battery's charge are
  booked on arrival (:meth:`~BatteryExchange.book` / :meth:`~BatteryExchange.finish`, one event each);
- a number of stations: a vehicle holds a station while it waits for a full battery, so the queues are SimPy
  events (:meth:`BatteryExchange._replenish_events`).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from heapq import heapify, heappop, heappush
from typing import Any

import simpy

from fleetsim.config.schema import BatteryExchangeSpec
from fleetsim.exceptions import InvariantError
from fleetsim.physics.energy import charge_time_h, grid_energy_kwh
from fleetsim.powertrain.base import Store
from fleetsim.sim.ledger import CHARGE, CHARGE_QUEUE
from fleetsim.sim.supplies.base import (
    FifoPool,
    ScheduledBank,
    SupplyBase,
    SupplyContext,
)
from fleetsim.sim.supplies.registry import register_supply


@dataclass
class Battery:
    """One traction battery of a battery-exchange system."""

    id: int
    store: Store
    claimed: bool = False  # promised to a waiting vehicle while it charges (the scheduled station)


@register_supply("battery_exchange")
class BatteryExchange(SupplyBase):
    """BES: a store of full batteries, ``swap_time_min`` swaps and N_C chargers for depleted ones (SPEC §8)."""

    def __init__(self, spec: BatteryExchangeSpec, ctx: SupplyContext) -> None:
        super().__init__(spec, ctx)
        self._station(ctx, spec.station_batteries(ctx.n_vehicles, ctx.bes_pool), spec.swap_stations)

    def _station(self, ctx: SupplyContext, n_station: int, swap_stations: str | int) -> None:
        """The station of ``n_station`` full batteries, ``swap_stations`` and the spec's chargers (the spec has
        ``chargers``, ``charger_power_kw``, ``charger_efficiency`` and ``swap_time_min``)."""
        spec = self.spec
        n_vehicles = ctx.n_vehicles
        self.chargers = ScheduledBank(spec.chargers)
        self.n_station = n_station
        self.n_total = n_vehicles + self.n_station
        self.store_full = FifoPool(ctx.env, (Battery(n_vehicles + i, self.full) for i in range(self.n_station)))
        self.charging_batteries: dict[int, Battery] = {}  # depleted batteries on or queued for a charger
        self.swapping: dict[int, Battery] = {}  # full batteries being fitted to a vehicle
        self.scheduled = swap_stations == "unlimited"
        self.stations = None if self.scheduled else FifoPool(ctx.env, range(int(swap_stations)))
        # the scheduled station: batteries on or queued for a charger and not yet promised, by (charge end [h],
        # booking order, battery); the waits still ahead [h]
        self._future: list[tuple[float, int, Battery]] = []
        self._seq = 0
        self._pending: deque[float] = deque()
        self.swap_h = spec.swap_time_min / 60.0
        self.h_per_kwh = float(charge_time_h(1.0, spec.charger_power_kw, spec.charger_efficiency))
        self.grid_per_kwh = float(grid_energy_kwh(1.0, spec.charger_efficiency)) * ctx.grid_multiplier

    # ------------------------------------------------------------------ the protocol
    def attach(self, vehicle: Any) -> None:
        """A vehicle starts the season with a full battery of its own."""
        vehicle.battery = Battery(vehicle.id, self.full)

    def battery_count(self, n_vehicles: int) -> int:
        return n_vehicles + self.n_station

    def service_time_h(self, store: Store) -> float:
        return self.swap_h

    def replenish(self, vehicle: Any):
        if self.scheduled:
            return self._replenish_scheduled(vehicle)
        return self._replenish_events(vehicle)

    def close(self, end_h: float) -> None:
        """The season ends: a wait for a battery that would come later was never completed; it is not booked."""
        late = sum(1 for t in self._pending if end_h < t < math.inf)  # (the stuck ones booked no wait)
        if late:
            del self.ledger.queue_waits[-late:]

    def initial_energy(self, n_vehicles: int) -> Store:
        return Store(battery_kwh=self.full.battery_kwh * self.n_total)

    def off_vehicle_batteries(self) -> list[Battery]:
        """Every battery not in a vehicle: full in the store, charging, being fitted (a mobile exchange adds those
        on its service vehicles)."""
        return [*self.store_full.free, *self.charging_batteries.values(), *self.swapping.values()]

    def stored_energy(self, vehicles) -> Store:
        total = sum(v.store.battery_kwh for v in vehicles)
        total += sum(b.store.battery_kwh for b in self.off_vehicle_batteries())
        return Store(battery_kwh=total)

    def check(self, vehicles) -> None:
        vehicles = list(vehicles)
        self.chargers.check("charger")
        ids = [v.battery.id for v in vehicles] + [b.id for b in self.off_vehicle_batteries()]
        if len(ids) != self.n_total or len(set(ids)) != self.n_total:
            raise InvariantError(
                f"battery count not conserved: {len(ids)} batteries found ({len(set(ids))} distinct), "
                f"{self.n_total} in the system ({len(vehicles)} vehicles + {self.n_station} at the station; "
                f"{len(self.charging_batteries)} charging, {len(self.swapping)} being fitted)"
            )

    def foresee_starts(self, now_h: float, arrivals: list[tuple[float, float]]) -> list[float]:
        """When the swaps of vehicles arriving at ``arrivals`` — (arrival [h], battery kWh their depleted battery
        needs), in arrival order, after ``now_h`` — would start (unlimited stations): each takes the battery full
        earliest — those in the store now, those charging and not promised, then those the vehicles ahead of it
        bring in — and its depleted battery queues for the earliest free charger at its swap end."""
        ready = [now_h] * len(self.store_full.free) + sorted(t for t, _seq, _b in self._future)
        heapify(ready)
        free_at = list(self.chargers.free_at)
        starts = []
        for arrival_h, need_kwh in arrivals:
            start_h = max(arrival_h, heappop(ready)) if ready else math.inf
            starts.append(start_h)
            charger_h = min(free_at)
            unit = free_at.index(charger_h)
            charged_h = max(charger_h, start_h + self.swap_h)
            charged_h += self.charging.session_h(need_kwh, self.full.battery_kwh, self.h_per_kwh)
            free_at[unit] = charged_h
            heappush(ready, charged_h)
        return starts

    # ------------------------------------------------------------------ the steps both disciplines share
    def _fit(self, vehicle: Any, battery: Battery) -> Battery:
        """The swap is done: the vehicle leaves with ``battery``; its old one (returned) waits for a charger."""
        del self.swapping[battery.id]
        old = vehicle.battery
        old.store = vehicle.store
        vehicle.battery = battery
        vehicle.store = battery.store
        self.ledger.accounts[vehicle.id].swaps += 1
        self.charging_batteries[old.id] = old
        return old

    def _charge(self, battery: Battery, need_kwh: float, from_h: float) -> float:
        """Queue ``battery`` (short of full by ``need_kwh``) for a charger from ``from_h`` [h]; at the charge end
        :meth:`_charged` returns it. The charger queue is deterministic (:class:`ScheduledBank`): one timeout,
        whose callback does it — a battery has no decisions to make. Returns the charge end [h]."""
        hours = self.charging.session_h(need_kwh, self.full.battery_kwh, self.h_per_kwh)
        charged_h = self.chargers.assign(from_h, hours, None) + hours
        if self.scheduled:
            heappush(self._future, (charged_h, self._seq, battery))
            self._seq += 1
        self._at(charged_h, (battery, need_kwh)).callbacks.append(self._on_charged)  # (no closure per charge)
        return charged_h

    def _on_charged(self, charged: simpy.Event) -> None:
        self._charged(*charged._value)

    def _charged(self, battery: Battery, need_kwh: float) -> None:
        """A battery is charged: to the vehicle it was promised to (scheduled station), or to the store."""
        if self.scheduled and not battery.claimed:  # still among the unpromised batteries: the earliest of them
            heap = self._future
            if heap[0][2] is battery:
                heappop(heap)
            else:  # (a tie in charge end resolved the other way)
                heap[:] = [e for e in heap if e[2] is not battery]
                heapify(heap)
        battery.store = self.full
        self.ledger.battery_charged_kwh += need_kwh
        self.ledger.grid_kwh += need_kwh * self.grid_per_kwh
        del self.charging_batteries[battery.id]
        if battery.claimed:
            battery.claimed = False
            self.swapping[battery.id] = battery
        else:
            self.store_full.release(battery)

    # ------------------------------------------------------------------ unlimited swap stations: booked on arrival
    def _replenish_scheduled(self, vehicle: Any):
        """Unlimited swap stations: the station is deterministic. Vehicles take full batteries in arrival order;
        a depleted battery queues for a charger at its swap end, and swap ends follow arrival order too — so on
        arrival the vehicle's swap, and its depleted battery's charge, are known at once. Events: the swap end
        and the charge end (which hands the battery to the vehicle it was promised to, or to the full store)."""
        booked = self.book(vehicle)
        if booked is None:
            # no battery is full or charging, and those of the vehicles behind come later: it waits for good
            env, ledger = self.env, self.ledger
            now_h = env._now
            self._pending.append(math.inf)
            ledger.queue_length_max = max(ledger.queue_length_max, sum(1 for t in self._pending if t > now_h))
            ledger.set_state(vehicle.id, CHARGE_QUEUE, now_h)
            yield env.event()
        done, battery = booked
        yield done
        self.finish(vehicle, battery)

    def book(self, vehicle: Any) -> tuple[simpy.Event, Battery] | None:
        """:meth:`_replenish_scheduled` in two halves for the tractor's loop (no generator): book the swap (and
        the depleted battery's charge) on arrival and return the event of the swap's end and the battery to fit;
        None where events are needed instead (swap stations, or no battery full or charging), and the vehicle
        then goes through :meth:`replenish`."""
        if not self.scheduled:
            return None
        free = self.store_full.free
        if free:
            battery = free.popleft()
            start_h = self.env._now
            self.swapping[battery.id] = battery
        elif self._future:  # the next battery to come off a charger
            start_h, _seq, battery = heappop(self._future)
            battery.claimed = True
        else:
            return None
        ledger = self.ledger
        now_h = self.env._now
        swapped_h = start_h + self.swap_h
        done = self._at(swapped_h)
        self._charge(vehicle.battery, self.full.battery_kwh - vehicle.store.battery_kwh, swapped_h)
        ledger.queue_waits.append(start_h - now_h)
        pending = self._pending
        while pending and pending[0] <= now_h:
            pending.popleft()
        if start_h > now_h:
            pending.append(start_h)
            if len(pending) > ledger.queue_length_max:
                ledger.queue_length_max = len(pending)
            ledger.set_state(vehicle.id, CHARGE_QUEUE, now_h)
        ledger.set_state(vehicle.id, CHARGE, start_h)
        return done, battery

    def finish(self, vehicle: Any, battery: Battery) -> None:
        """The swap booked by :meth:`book` is done: the vehicle leaves with ``battery``, its old one charges."""
        self._fit(vehicle, battery)

    # ------------------------------------------------------------------ a number of swap stations: SimPy queues
    def _replenish_events(self, vehicle: Any):
        """A vehicle queues for a swap station, holds it while it queues for a full battery and during the swap."""
        env = self.env
        arrived_h = env.now
        station = self.stations.acquire()
        if station.__class__ is not int:
            station = yield from self._wait(vehicle, station)
        battery = self.store_full.acquire()
        if battery.__class__ is not Battery:
            battery = yield from self._wait(vehicle, battery)
        self.ledger.queue_waits.append(env._now - arrived_h)
        self.ledger.set_state(vehicle.id, CHARGE, env._now)
        self.swapping[battery.id] = battery
        yield env.timeout(self.swap_h)
        old = self._fit(vehicle, battery)
        self.stations.release(station)
        self._charge(old, self.full.battery_kwh - old.store.battery_kwh, env._now)
