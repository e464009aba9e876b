"""Mobile battery exchange: a service vehicle brings charged batteries to the field (issue 12, policy 4).

The farm's station is a battery-exchange station (:class:`~fleetsim.sim.supplies.exchange.BatteryExchange`: a
store of full batteries, N_C chargers); its batteries go out to the tractors on ``service_vehicles`` service
vehicles, up to ``batteries_carried`` at a time:

- A tractor leaving for a run **announces** when it will stop with an empty battery (:meth:`announce`; the run
  keeps only the energy of the trip home). It then waits at the field (``charge_queue``) until a service vehicle
  swaps its battery (``charge``, ``swap_time_min``), and goes on with its task without a road trip. A run cut
  short (the fleet completed the task) cancels its announcement (:meth:`cancel`) and the tractor drives home.
- A service vehicle takes the earliest announcement not yet served, loads the full batteries it can (at least
  one; it waits at the station for one when none is full), leaves so as to arrive when that tractor stops, and on
  the way serves the other tractors of that field that stop before it could be back again (a round trip). It
  drives home with the depleted batteries, which queue for the station's chargers, and unloads what it did not
  use.
- A tractor at the farm with a part-used battery (home after a cut run) swaps at the station itself, as under
  BES.

The service vehicles are vehicles of their own in the ledger (rows after the tractors; numbered −1, −2, … in the
output tables): ``transport`` on the road, ``charge`` while swapping, ``charge_queue`` while waiting at the
station for a charged battery, ``idle`` otherwise. Their energy (``service_kwh_per_km`` from the grid through the
station's charger efficiency, or ``service_l_per_km`` of diesel) is drawn and put back per trip, so the run's
energy balance holds; their own charging takes no time (an assumption, docs/policies.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import simpy

from fleetsim.config.schema import MobileExchangeSpec
from fleetsim.physics.energy import grid_energy_kwh
from fleetsim.sim.ledger import CHARGE, CHARGE_QUEUE, IDLE, TRANSPORT
from fleetsim.sim.supplies.base import SupplyContext
from fleetsim.sim.supplies.exchange import Battery, BatteryExchange
from fleetsim.sim.supplies.registry import register_supply


@dataclass(eq=False)
class FieldRequest:
    """A tractor's announcement: it stops at ``field_n`` (``distance_km`` from the farm) at ``due_h`` [h]."""

    vehicle: Any
    field_n: int
    distance_km: float
    due_h: float
    seq: int
    stopped: simpy.Event  # the tractor has stopped at the field and waits
    served: simpy.Event  # its battery has been swapped
    assigned: bool = False  # loaded for by a service vehicle
    cancelled: bool = False
    stopped_h: float = 0.0
    gone: simpy.Event | None = field(default=None)  # triggered when cancelled (a service vehicle may wait on it)


@register_supply("mobile_exchange")
class MobileExchange(BatteryExchange):
    """The farm's battery station and its service vehicles (issue 12, policy 4)."""

    #: the tractor stays in the field between batteries (Tractor reads this: FieldServiceRuns)
    serves_in_field = True
    #: a carry-over run of the authors' model cannot be stopped at its battery's end (batch.checks refuses it)
    supports_carry_over = False

    def __init__(self, spec: MobileExchangeSpec, ctx: SupplyContext) -> None:
        super(BatteryExchange, self).__init__(spec, ctx)
        self._station(ctx, spec.spare_batteries, swap_stations=ctx.n_vehicles + spec.spare_batteries)
        self.n_tractors = ctx.n_vehicles
        self.carried = spec.batteries_carried
        self.speed_kmh = spec.service_speed_kmh
        electric = spec.service_powertrain == "electric"
        self.service_kwh_per_km = spec.service_kwh_per_km if electric else 0.0
        self.service_l_per_km = 0.0 if electric else spec.service_l_per_km
        self.service_grid_per_kwh = float(grid_energy_kwh(1.0, spec.charger_efficiency))  # (no traction multiplier)
        self.requests: list[FieldRequest] = []
        self._announced = 0
        self._new = ctx.env.event()  # triggered when a request is announced
        self.on_service: dict[int, Battery] = {}  # batteries on a service vehicle, full or depleted
        self.processes = [ctx.env.process(self._service(k)) for k in range(spec.service_vehicles)]

    @classmethod
    def extra_vehicles(cls, spec: MobileExchangeSpec) -> int:
        """Ledger rows the supply adds after the tractors: its service vehicles."""
        return spec.service_vehicles

    # ------------------------------------------------------------------ what the tractor asks
    def announce(self, vehicle: Any, field_n: int, distance_km: float, due_h: float) -> FieldRequest:
        """``vehicle`` will stop at ``field_n`` at ``due_h`` with an empty battery (it keeps the trip home)."""
        env = self.env
        req = FieldRequest(vehicle, field_n, distance_km, due_h, self._announced, env.event(), env.event())
        self._announced += 1
        self.requests.append(req)
        if not self._new.triggered:
            self._new.succeed()
        return req

    def cancel(self, req: FieldRequest) -> None:
        """The run announced by ``req`` ended early: the tractor drives home instead of waiting."""
        req.cancelled = True
        if req in self.requests:
            self.requests.remove(req)
        if req.gone is not None and not req.gone.triggered:
            req.gone.succeed()

    def replenish(self, vehicle: Any):
        """At the field: wait for the service vehicle's swap; at the farm: swap at the station (as under BES)."""
        req = getattr(vehicle, "field_request", None)
        if req is None:
            yield from self._replenish_events(vehicle)
            return
        vehicle.field_request = None
        env, ledger = self.env, self.ledger
        req.stopped_h = env._now
        ledger.set_state(vehicle.id, CHARGE_QUEUE, env._now)
        ledger.enter_queue()
        req.stopped.succeed()
        yield req.served

    # ------------------------------------------------------------------ the service vehicles
    def _drive(self, row: int, distance_km: float):
        """One trip of a service vehicle between the farm and a field: ``transport``, its energy drawn and put
        back (its own charging or refuelling takes no time)."""
        env, ledger = self.env, self.ledger
        ledger.set_state(row, TRANSPORT, env._now)
        yield env.timeout(distance_km / self.speed_kmh)
        account = ledger.accounts[row]
        kwh = distance_km * self.service_kwh_per_km
        litres = distance_km * self.service_l_per_km
        account.battery_drawn_kwh += kwh
        ledger.battery_charged_kwh += kwh
        ledger.grid_kwh += kwh * self.service_grid_per_kwh
        account.fuel_drawn_l += litres
        ledger.fuel_refuelled_l += litres

    def _next_sortie(self) -> list[FieldRequest]:
        """The earliest unserved announcement and those of its field that stop before a round trip would bring
        the service vehicle back (at most ``batteries_carried``), in due order."""
        open_ = [r for r in self.requests if not r.assigned]
        if not open_:
            return []
        first = min(open_, key=lambda r: (r.due_h, r.seq))
        round_trip_h = 2.0 * first.distance_km / self.speed_kmh
        group = sorted((r for r in open_ if r.field_n == first.field_n), key=lambda r: (r.due_h, r.seq))
        picked = [first]
        for r in group:
            if r is not first and len(picked) < self.carried and \
                    r.due_h <= first.due_h + round_trip_h + len(picked) * self.swap_h:
                picked.append(r)
        return picked

    def _service(self, k: int):
        """Service vehicle ``k``'s process: sortie after sortie to the fields of announced tractors."""
        env, ledger = self.env, self.ledger
        row = self.n_tractors + k
        ledger.set_state(row, IDLE, env._now)
        while True:
            group = self._next_sortie()
            if not group:
                ledger.set_state(row, IDLE, env._now)
                if self._new.triggered:
                    self._new = env.event()
                yield self._new
                continue
            first = group[0]
            depart_h = first.due_h - first.distance_km / self.speed_kmh
            if depart_h > env._now:  # too early: wait, unless a new announcement comes first
                ledger.set_state(row, IDLE, env._now)
                if self._new.triggered:
                    self._new = env.event()
                yield env.timeout(depart_h - env._now) | self._new
                continue
            for r in group:
                r.assigned = True
            loaded = yield from self._load(row, len(group))
            group = [r for r in group if not r.cancelled]
            for r in group[len(loaded):]:  # fewer batteries than tractors: the others wait for the next sortie
                r.assigned = False
            group = group[:len(loaded)]
            if not group:  # every tractor of the sortie went home meanwhile
                self._unload(loaded, [])
                continue
            yield from self._drive(row, first.distance_km)
            depleted: list[Battery] = []
            for r in group:
                if not r.cancelled and not r.stopped.triggered:
                    ledger.set_state(row, IDLE, env._now)
                    r.gone = env.event()
                    yield r.stopped | r.gone
                if r.cancelled:
                    continue
                yield from self._swap(row, r, loaded, depleted)
            yield from self._drive(row, first.distance_km)
            self._unload(loaded, depleted)

    def _load(self, row: int, wanted: int):
        """Take up to ``wanted`` full batteries from the station, waiting (``charge_queue``) for the first when none
        is full; returns them."""
        env = self.env
        pool = self.store_full
        got = pool.acquire()
        if got.__class__ is not Battery:
            self.ledger.set_state(row, CHARGE_QUEUE, env._now)
            got = yield got
        loaded = [got]
        while len(loaded) < wanted and pool.free and not pool.waiting:
            loaded.append(pool.free.popleft())
        for b in loaded:
            self.on_service[b.id] = b
        return loaded

    def _swap(self, row: int, req: FieldRequest, loaded: list[Battery], depleted: list[Battery]):
        """Swap a full battery of ``loaded`` into the tractor of ``req``; its depleted one joins ``depleted``."""
        env, ledger = self.env, self.ledger
        vehicle = req.vehicle
        now = env._now
        ledger.leave_queue()
        ledger.queue_waits.append(now - req.stopped_h)
        ledger.set_state(row, CHARGE, now)
        ledger.set_state(vehicle.id, CHARGE, now)
        battery = loaded.pop()
        yield env.timeout(self.swap_h)
        old = vehicle.battery
        old.store = vehicle.store
        vehicle.battery = battery
        vehicle.store = battery.store
        ledger.accounts[vehicle.id].swaps += 1
        depleted.append(old)
        del self.on_service[battery.id]
        self.on_service[old.id] = old
        self.requests.remove(req)
        req.served.succeed()

    def _unload(self, loaded: list[Battery], depleted: list[Battery]) -> None:
        """At the station: unused full batteries back to the store, depleted ones onto the charger queue."""
        now = self.env._now
        for b in loaded:
            del self.on_service[b.id]
            self.store_full.release(b)
        for b in depleted:
            del self.on_service[b.id]
            self.charging_batteries[b.id] = b
            self._charge(b, self.full.battery_kwh - b.store.battery_kwh, now)

    # ------------------------------------------------------------------ the run's checks
    def off_vehicle_batteries(self) -> list[Battery]:
        """The station's batteries and those on the service vehicles (full or depleted)."""
        return [*super().off_vehicle_batteries(), *self.on_service.values()]
