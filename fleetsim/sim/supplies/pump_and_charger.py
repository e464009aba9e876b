"""Energy supply for series-hybrid fleets (SPEC §12.5): diesel pumps, and optional chargers for the battery.

A returning hybrid queues (FIFO) for one of the pumps and refuels to a full tank at ``flow_l_per_min``; then, if
one of the farm's chargers is free, it plugs in and charges its battery to ``soc_max`` at P_C η_charger (L2020
Eq. 15, linear in the energy). It never waits for a charger: with none free (or none at all) it leaves with the
battery as it is and works charge-sustaining.
"""

from __future__ import annotations

from typing import Any

from fleetsim.config.schema import PumpAndChargerSpec
from fleetsim.exceptions import InvariantError
from fleetsim.physics.energy import charge_time_h, grid_energy_kwh, refuel_time_h
from fleetsim.powertrain.base import Store
from fleetsim.sim.supplies.base import ChargerBank, SupplyBase, SupplyContext
from fleetsim.sim.supplies.registry import register_supply

#: A battery this close to full [kWh] is not plugged in (a charge session of no energy is not a charge).
MIN_CHARGE_KWH = 1e-9


@register_supply("pump_and_charger")
class PumpAndCharger(SupplyBase):
    """Pumps for refuelling and, optionally, chargers a hybrid uses when one is free (SPEC §12.5)."""

    def __init__(self, spec: PumpAndChargerSpec, ctx: SupplyContext) -> None:
        super().__init__(spec, ctx)
        self.pumps = ChargerBank(ctx.env, spec.pumps)
        self.chargers = ChargerBank(ctx.env, spec.chargers)
        self.h_per_l = float(refuel_time_h(1.0, spec.flow_l_per_min))
        # Eq. 15 and the grid energy are linear in the energy charged: evaluate them once per kWh.
        self.h_per_kwh = float(charge_time_h(1.0, spec.charger_power_kw, spec.charger_efficiency))
        self.grid_per_kwh = float(grid_energy_kwh(1.0, spec.charger_efficiency)) * ctx.grid_multiplier

    def _refuel_h(self, litres: float) -> float:
        return self.charging.session_h(litres, self.full.fuel_l, self.h_per_l)

    def _charge_h(self, need_kwh: float) -> float:
        return self.charging.session_h(need_kwh, self.full.battery_kwh, self.h_per_kwh)

    def service_time_h(self, store: Store) -> float:
        """Refuel time plus, when the farm has chargers, the time to charge to full (an upper bound: a
        vehicle that finds no charger free leaves after refuelling) [h]."""
        refuel_h = self._refuel_h(self.full.fuel_l - store.fuel_l)
        charge_h = self._charge_h(self.full.battery_kwh - store.battery_kwh) if self.spec.chargers else 0.0
        return refuel_h + charge_h

    def replenish(self, vehicle: Any):
        env, ledger = self.env, self.ledger
        account = ledger.accounts[vehicle.id]
        litres = self.full.fuel_l - vehicle.store.fuel_l
        # the pump wait is the booked wait: a hybrid never waits for a charger
        yield from self._serve(vehicle, self.pumps, self._refuel_h(litres))
        vehicle.store = Store(battery_kwh=vehicle.store.battery_kwh, fuel_l=self.full.fuel_l)
        ledger.fuel_refuelled_l += litres
        account.refuels += 1

        need_kwh = self.full.battery_kwh - vehicle.store.battery_kwh
        if need_kwh > MIN_CHARGE_KWH and self.chargers.free and not self.chargers.waiting:
            slot = self.chargers.take(self.chargers.acquire())
            yield env.timeout(self._charge_h(need_kwh))
            vehicle.store = self.full
            ledger.battery_charged_kwh += need_kwh
            ledger.grid_kwh += need_kwh * self.grid_per_kwh
            account.charges += 1
            self.chargers.give_back(slot)

    def initial_energy(self, n_vehicles: int) -> Store:
        return Store(battery_kwh=self.full.battery_kwh * n_vehicles, fuel_l=self.full.fuel_l * n_vehicles)

    def stored_energy(self, vehicles) -> Store:
        return Store(battery_kwh=sum(v.store.battery_kwh for v in vehicles), fuel_l=sum(v.store.fuel_l for v in vehicles))

    def check(self, vehicles) -> None:
        self.pumps.check("pump")
        self.chargers.check("charger")
        if self.chargers.waiting:
            raise InvariantError(f"{len(self.chargers.waiting)} hybrids queued for a charger; they must never wait for one")
