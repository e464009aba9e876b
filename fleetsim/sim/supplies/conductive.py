"""CC: conductive chargers at the farm (SPEC §8, L2020 §2.7.1)."""

from __future__ import annotations

from typing import Any

import simpy

from fleetsim.config.schema import ConductiveChargingSpec
from fleetsim.physics.energy import charge_time_h, grid_energy_kwh
from fleetsim.powertrain.base import Store
from fleetsim.sim.supplies.base import ScheduledBank, SupplyBase, SupplyContext
from fleetsim.sim.supplies.registry import register_supply


@register_supply("conductive")
class ConductiveCharging(SupplyBase):
    """CC: the vehicle queues for one of N_C chargers and charges linearly to θ_max (L2020 Eq. 15)."""

    def __init__(self, spec: ConductiveChargingSpec, ctx: SupplyContext) -> None:
        super().__init__(spec, ctx)
        self.chargers = ScheduledBank(spec.chargers)
        # Eq. 15 and the grid energy are linear in the energy charged: evaluate them once per kWh.
        self.h_per_kwh = float(charge_time_h(1.0, spec.charger_power_kw, spec.charger_efficiency))
        self.grid_per_kwh = float(grid_energy_kwh(1.0, spec.charger_efficiency)) * ctx.grid_multiplier

    def _session_h(self, need_kwh: float) -> float:
        return self.charging.session_h(need_kwh, self.full.battery_kwh, self.h_per_kwh)

    def service_time_h(self, store: Store) -> float:
        return self._session_h(self.full.battery_kwh - store.battery_kwh)

    def replenish(self, vehicle: Any):
        # the queue is deterministic (ScheduledBank): one event per charge, at its end
        done, need_kwh = self.book(vehicle)
        yield done
        self.finish(vehicle, need_kwh)

    def book(self, vehicle: Any) -> tuple[simpy.Event, float]:
        """:meth:`replenish` in two halves for the tractor's loop (no generator): book the charge on arrival and
        return the event of its end and the battery energy it puts back [kWh]."""
        need_kwh = self.full.battery_kwh - vehicle.store.battery_kwh
        return self._book(vehicle, self.chargers, self._session_h(need_kwh)), need_kwh

    def finish(self, vehicle: Any, need_kwh: float) -> None:
        vehicle.store = self.full
        ledger = self.ledger
        ledger.battery_charged_kwh += need_kwh
        ledger.grid_kwh += need_kwh * self.grid_per_kwh
        ledger.accounts[vehicle.id].charges += 1

    def foresee_starts(self, now_h: float, arrivals: list[tuple[float, float]]) -> list[float]:
        """When the sessions of vehicles arriving at ``arrivals`` — (arrival [h], battery kWh to put back), in
        arrival order, all after ``now_h`` — would start, after the sessions booked now (FIFO on the earliest free
        charger, as :meth:`ScheduledBank.assign` books them)."""
        free_at = list(self.chargers.free_at)
        starts = []
        for arrival_h, need_kwh in arrivals:
            start_h = min(free_at)
            unit = free_at.index(start_h)
            start_h = max(start_h, arrival_h)
            free_at[unit] = start_h + self._session_h(need_kwh)
            starts.append(start_h)
        return starts

    def close(self, end_h: float) -> None:
        self.chargers.close(end_h, self.ledger)

    def initial_energy(self, n_vehicles: int) -> Store:
        return Store(battery_kwh=self.full.battery_kwh * n_vehicles)

    def stored_energy(self, vehicles) -> Store:
        return Store(battery_kwh=sum(v.store.battery_kwh for v in vehicles))

    def check(self, vehicles) -> None:
        self.chargers.check("charger")
