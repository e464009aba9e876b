"""Diesel powertrain (SPEC §7; L2020 §2.8): all the tank usable, constant engine efficiency."""

from __future__ import annotations

from dataclasses import dataclass

from fleetsim.config.schema import VehicleSpec
from fleetsim.physics.energy import diesel_chain_efficiency, diesel_energy_per_litre_kwh
from fleetsim.powertrain.base import Draw, LinearDraw, Store


@dataclass(frozen=True)
class Diesel:
    """A diesel tractor. tank_l [L]; kwh_per_l : fuel energy per litre [kWh/L]; chain_efficiency : η_engine η_t."""

    tank_l: float
    kwh_per_l: float
    chain_efficiency: float
    kind: str = "diesel"

    @classmethod
    def from_spec(cls, vehicle: VehicleSpec) -> Diesel:
        d = vehicle.diesel
        assert d is not None
        return cls(
            tank_l=d.tank_l,
            kwh_per_l=diesel_energy_per_litre_kwh(d.density_kg_per_l, d.net_calorific_value_mj_per_kg),
            chain_efficiency=diesel_chain_efficiency(d.engine_efficiency, vehicle.transmission_efficiency),
        )

    @property
    def tank_energy_kwh(self) -> float:
        """E_R of the tank: 130 L × 0.845 kg/L × 43.1 MJ/kg / 3.6 = 1315 kWh."""
        return self.tank_l * self.kwh_per_l

    def full_store(self) -> Store:
        return Store(fuel_l=self.tank_l)

    def wheel_capacity_kwh(self, store: Store, operation: str | None) -> float:
        return store.fuel_l * self.kwh_per_l * self.chain_efficiency

    def draw(self, store: Store, wheel_kwh: float, operation: str | None) -> tuple[Store, Draw]:
        litres = wheel_kwh / (self.kwh_per_l * self.chain_efficiency)
        return Store(fuel_l=store.fuel_l - litres), Draw(fuel_l=litres)

    def linear_draw(self) -> LinearDraw:
        """Litres = wheel energy / (kWh per litre × η_engine η_t): the division :meth:`draw` does."""
        return LinearDraw("fuel_l", self.kwh_per_l * self.chain_efficiency)
