"""The diesel pump(s) at the farm (SPEC §8, L2020 §2.8)."""

from __future__ import annotations

from typing import Any

import simpy

from fleetsim.config.schema import PumpSpec
from fleetsim.physics.energy import refuel_time_h
from fleetsim.powertrain.base import Store
from fleetsim.sim.supplies.base import ScheduledBank, SupplyBase, SupplyContext
from fleetsim.sim.supplies.registry import register_supply


@register_supply("pump")
class DieselPump(SupplyBase):
    """The diesel pump(s): refuel to full at ``flow_l_per_min`` (SPEC §8)."""

    def __init__(self, spec: PumpSpec, ctx: SupplyContext) -> None:
        super().__init__(spec, ctx)
        self.pumps = ScheduledBank(spec.pumps)
        self.h_per_l = float(refuel_time_h(1.0, spec.flow_l_per_min))

    def _session_h(self, litres: float) -> float:
        return self.charging.session_h(litres, self.full.fuel_l, self.h_per_l)

    def service_time_h(self, store: Store) -> float:
        return self._session_h(self.full.fuel_l - store.fuel_l)

    def close(self, end_h: float) -> None:
        self.pumps.close(end_h, self.ledger)

    def replenish(self, vehicle: Any):
        # the queue is deterministic (ScheduledBank): one event per refuel, at its end
        done, litres = self.book(vehicle)
        yield done
        self.finish(vehicle, litres)

    def book(self, vehicle: Any) -> tuple[simpy.Event, float]:
        """:meth:`replenish` in two halves for the tractor's loop, as :meth:`ConductiveCharging.book`; the token
        is the diesel it puts back [L]."""
        litres = self.full.fuel_l - vehicle.store.fuel_l
        return self._book(vehicle, self.pumps, self._session_h(litres)), litres

    def finish(self, vehicle: Any, litres: float) -> None:
        vehicle.store = self.full
        self.ledger.fuel_refuelled_l += litres
        self.ledger.accounts[vehicle.id].refuels += 1

    def initial_energy(self, n_vehicles: int) -> Store:
        return Store(fuel_l=self.full.fuel_l * n_vehicles)

    def stored_energy(self, vehicles) -> Store:
        return Store(fuel_l=sum(v.store.fuel_l for v in vehicles))

    def check(self, vehicles) -> None:
        self.pumps.check("pump")
