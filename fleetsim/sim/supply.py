"""Energy supply at the farm (SPEC §8): conductive chargers, the battery-exchange station, the diesel pump.

Each supply is a policy object with ``replenish(vehicle)`` (a SimPy generator the tractor ``yield from``s: it
queues, then charges, swaps or refuels and leaves the vehicle full), ``service_time_h(store)`` (how long a
replenishment of a vehicle with that store would take without queueing, for the manned schedule) and
``check(...)`` (its own invariants at the end of a run).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import simpy

from fleetsim.config.schema import BatteryExchangeSpec, ConductiveChargingSpec, PumpSpec
from fleetsim.exceptions import InvariantError
from fleetsim.physics.energy import charge_time_h, grid_energy_kwh, refuel_time_h
from fleetsim.powertrain.base import Powertrain, Store
from fleetsim.sim.ledger import CHARGE, CHARGE_QUEUE, Ledger


class FifoPool:
    """A first-come-first-served pool of identical units (chargers, pumps, full batteries).

    ``acquire()`` returns a unit at once when one is free (no SimPy event is spent), or an event that a later
    ``release`` triggers with the unit — the same FIFO discipline as ``simpy.Resource``/``simpy.Store`` with less
    overhead on the DES's hottest path.
    """

    __slots__ = ("env", "free", "waiting")

    def __init__(self, env: simpy.Environment, units) -> None:
        self.env = env
        self.free = deque(units)
        self.waiting: deque[simpy.Event] = deque()

    def acquire(self):
        if self.free and not self.waiting:
            return self.free.popleft()
        ev = self.env.event()
        self.waiting.append(ev)
        return ev

    def release(self, unit) -> None:
        if self.waiting:
            self.waiting.popleft().succeed(unit)
        else:
            self.free.append(unit)


class ChargerBank(FifoPool):
    """N_C chargers, FIFO, with a slot table proving that no charger serves two users at once."""

    __slots__ = ("busy", "sessions")

    def __init__(self, env: simpy.Environment, n: int) -> None:
        super().__init__(env, range(n))
        self.busy = [False] * n
        self.sessions = 0

    def take(self, slot: int) -> int:
        if self.busy[slot]:
            raise InvariantError(f"charger {slot} was granted while serving another user")
        self.busy[slot] = True
        self.sessions += 1
        return slot

    def give_back(self, slot: int) -> None:
        if not self.busy[slot]:
            raise InvariantError(f"charger {slot} released while idle")
        self.busy[slot] = False
        self.release(slot)

    def check(self, what: str = "charger") -> None:
        """Every unit is either busy or free, never both or neither."""
        n_busy = sum(self.busy)
        if n_busy + len(self.free) != len(self.busy):
            raise InvariantError(f"{what} count broken: {n_busy} busy + {len(self.free)} free ≠ {len(self.busy)}")


class _Queueing:
    """Shared queue bookkeeping: the vehicle is in ``charge_queue`` only while it really waits."""

    env: simpy.Environment
    ledger: Ledger

    def _wait(self, vehicle, got):
        """``got`` is a unit (free at once) or an event to wait for; returns the unit."""
        if not isinstance(got, simpy.Event):
            return got
        t0 = self.env.now
        self.ledger.set_state(vehicle.id, CHARGE_QUEUE, t0)
        self.ledger.enter_queue()
        unit = yield got
        self.ledger.leave_queue()
        return unit

    def _serve(self, vehicle, bank: ChargerBank, hours: float):
        """Queue for a unit of ``bank`` (the wait is booked), hold it ``hours`` in state ``charge``, give it back."""
        env, ledger = self.env, self.ledger
        got = bank.acquire()
        arrived = env.now
        if isinstance(got, simpy.Event):  # (the wait of _wait, inlined: this is the DES's hottest path)
            ledger.set_state(vehicle.id, CHARGE_QUEUE, arrived)
            ledger.enter_queue()
            got = yield got
            ledger.leave_queue()
        slot = bank.take(got)
        ledger.record_wait(env.now - arrived)
        ledger.set_state(vehicle.id, CHARGE, env.now)
        yield env.timeout(hours)
        bank.give_back(slot)


class ConductiveCharging(_Queueing):
    """CC: the vehicle queues for one of N_C chargers and charges linearly to θ_max (L2020 Eq. 15)."""

    def __init__(self, env: simpy.Environment, spec: ConductiveChargingSpec, ledger: Ledger, powertrain: Powertrain) -> None:
        self.env = env
        self.spec = spec
        self.ledger = ledger
        self.full = powertrain.full_store()
        self.chargers = ChargerBank(env, spec.chargers)
        # Eq. 15 and the grid energy are linear in the energy charged: evaluate them once per kWh.
        self.h_per_kwh = float(charge_time_h(1.0, spec.charger_power_kw, spec.charger_efficiency))
        self.grid_per_kwh = float(grid_energy_kwh(1.0, spec.charger_efficiency))

    def service_time_h(self, store: Store) -> float:
        return (self.full.battery_kwh - store.battery_kwh) * self.h_per_kwh

    def replenish(self, vehicle):
        need = self.full.battery_kwh - vehicle.store.battery_kwh
        yield from self._serve(vehicle, self.chargers, need * self.h_per_kwh)
        vehicle.store = self.full
        self.ledger.battery_charged_kwh += need
        self.ledger.grid_kwh += need * self.grid_per_kwh
        self.ledger.accounts[vehicle.id].charges += 1

    def initial_energy(self, n_vehicles: int) -> Store:
        return Store(battery_kwh=self.full.battery_kwh * n_vehicles)

    def stored_energy(self, vehicles) -> Store:
        return Store(battery_kwh=sum(v.store.battery_kwh for v in vehicles))

    def check(self, vehicles) -> None:
        self.chargers.check("charger")


@dataclass
class Battery:
    """One traction battery of a battery-exchange system."""

    id: int
    store: Store


class BatteryExchange(_Queueing):
    """BES: a store of full batteries, ``swap_time_min`` swaps and N_C chargers for depleted ones (SPEC §8)."""

    def __init__(self, env: simpy.Environment, spec: BatteryExchangeSpec, ledger: Ledger, powertrain: Powertrain, n_vehicles: int) -> None:
        self.env = env
        self.spec = spec
        self.ledger = ledger
        self.full = powertrain.full_store()
        self.chargers = ChargerBank(env, spec.chargers)
        self.n_station = spec.station_batteries(n_vehicles)
        self.n_total = n_vehicles + self.n_station
        self.store_full = FifoPool(env, (Battery(n_vehicles + i, self.full) for i in range(self.n_station)))
        self.charging: dict[int, Battery] = {}
        self.swapping: dict[int, Battery] = {}  # full batteries being fitted to a vehicle
        self.stations = None if spec.swap_stations == "unlimited" else FifoPool(env, range(int(spec.swap_stations)))
        self.swap_h = spec.swap_time_min / 60.0
        self.h_per_kwh = float(charge_time_h(1.0, spec.charger_power_kw, spec.charger_efficiency))
        self.grid_per_kwh = float(grid_energy_kwh(1.0, spec.charger_efficiency))

    def vehicle_battery(self, vehicle_id: int) -> Battery:
        return Battery(vehicle_id, self.full)

    def service_time_h(self, store: Store) -> float:
        return self.swap_h

    def replenish(self, vehicle):
        env = self.env
        station = None
        arrived = env.now
        if self.stations is not None:
            station = yield from self._wait(vehicle, self.stations.acquire())
        battery = yield from self._wait(vehicle, self.store_full.acquire())
        self.ledger.record_wait(env.now - arrived)
        self.ledger.set_state(vehicle.id, CHARGE, env.now)
        self.swapping[battery.id] = battery
        yield env.timeout(self.swap_h)
        del self.swapping[battery.id]
        old = vehicle.battery
        old.store = vehicle.store
        vehicle.battery = battery
        vehicle.store = battery.store
        self.ledger.accounts[vehicle.id].swaps += 1
        if station is not None:
            self.stations.release(station)
        self.charging[old.id] = old
        self._recharge(old)

    def _recharge(self, battery: Battery) -> None:
        """Queue a depleted battery for a charger; charge it to θ_max; return it to the full store.

        Driven by event callbacks rather than a process: a battery has no decisions to make.
        """
        got = self.chargers.acquire()
        if isinstance(got, simpy.Event):
            got.callbacks.append(lambda ev: self._charge_on(battery, ev.value))
        else:
            self._charge_on(battery, got)

    def _charge_on(self, battery: Battery, slot: int) -> None:
        self.chargers.take(slot)
        need = self.full.battery_kwh - battery.store.battery_kwh
        done = self.env.timeout(need * self.h_per_kwh)
        done.callbacks.append(lambda _ev: self._charged(battery, slot, need))

    def _charged(self, battery: Battery, slot: int, need: float) -> None:
        battery.store = self.full
        self.ledger.battery_charged_kwh += need
        self.ledger.grid_kwh += need * self.grid_per_kwh
        self.chargers.give_back(slot)
        del self.charging[battery.id]
        self.store_full.release(battery)

    def initial_energy(self, n_vehicles: int) -> Store:
        return Store(battery_kwh=self.full.battery_kwh * self.n_total)

    def stored_energy(self, vehicles) -> Store:
        total = sum(v.store.battery_kwh for v in vehicles)
        total += sum(b.store.battery_kwh for b in self.store_full.free)
        total += sum(b.store.battery_kwh for b in self.charging.values())
        total += sum(b.store.battery_kwh for b in self.swapping.values())
        return Store(battery_kwh=total)

    def check(self, vehicles) -> None:
        self.chargers.check("charger")
        ids = [v.battery.id for v in vehicles] + [b.id for b in self.store_full.free] + list(self.charging) + list(self.swapping)
        if len(ids) != self.n_total or len(set(ids)) != self.n_total:
            raise InvariantError(
                f"battery count not conserved: {len(ids)} batteries found ({len(set(ids))} distinct), "
                f"{self.n_total} in the system ({len(vehicles)} vehicles + {self.n_station} at the station; "
                f"{len(self.charging)} charging, {len(self.swapping)} being fitted)"
            )


class DieselPump(_Queueing):
    """The diesel pump(s): refuel to full at ``flow_l_per_min`` (SPEC §8)."""

    def __init__(self, env: simpy.Environment, spec: PumpSpec, ledger: Ledger, powertrain: Powertrain) -> None:
        self.env = env
        self.spec = spec
        self.ledger = ledger
        self.full = powertrain.full_store()
        self.pumps = ChargerBank(env, spec.pumps)
        self.h_per_l = float(refuel_time_h(1.0, spec.flow_l_per_min))

    def service_time_h(self, store: Store) -> float:
        return (self.full.fuel_l - store.fuel_l) * self.h_per_l

    def replenish(self, vehicle):
        litres = self.full.fuel_l - vehicle.store.fuel_l
        yield from self._serve(vehicle, self.pumps, litres * self.h_per_l)
        vehicle.store = self.full
        self.ledger.fuel_refuelled_l += litres
        self.ledger.accounts[vehicle.id].refuels += 1

    def initial_energy(self, n_vehicles: int) -> Store:
        return Store(fuel_l=self.full.fuel_l * n_vehicles)

    def stored_energy(self, vehicles) -> Store:
        return Store(fuel_l=sum(v.store.fuel_l for v in vehicles))

    def check(self, vehicles) -> None:
        self.pumps.check("pump")


def make_supply(env, spec, ledger: Ledger, powertrain: Powertrain, n_vehicles: int):
    """The supply policy object for an energy-supply spec."""
    if isinstance(spec, ConductiveChargingSpec):
        return ConductiveCharging(env, spec, ledger, powertrain)
    if isinstance(spec, BatteryExchangeSpec):
        return BatteryExchange(env, spec, ledger, powertrain, n_vehicles)
    if isinstance(spec, PumpSpec):
        return DieselPump(env, spec, ledger, powertrain)
    if getattr(spec, "kind", None) == "pump_and_charger":
        from fleetsim.sim.supply_hybrid import PumpAndCharger

        return PumpAndCharger(env, spec, ledger, powertrain)
    raise TypeError(f"unknown energy supply {spec!r}")
