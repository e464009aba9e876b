"""Battery-electric powertrain (SPEC §7; L2020 Eq. 1, 2)."""

from __future__ import annotations

from dataclasses import dataclass

from fleetsim.config.schema import VehicleSpec
from fleetsim.physics.energy import battery_chain_efficiency
from fleetsim.powertrain.base import Draw, LinearDraw, Store


@dataclass(frozen=True)
class BatteryElectric:
    """A battery-electric tractor: wheel energy = battery energy × η_battery η_motor η_transmission.

    rated_kwh : E_R [kWh]; soc_min, soc_max : θ window [-]; chain_efficiency : η_b η_m η_t [-].
    """

    rated_kwh: float
    soc_min: float
    soc_max: float
    chain_efficiency: float
    kind: str = "battery_electric"

    @classmethod
    def from_spec(cls, vehicle: VehicleSpec, battery_run: str = "wheel_chain") -> BatteryElectric:
        """``battery_run`` (model option, SPEC §16): ``wheel_chain`` — wheel energy = battery energy × η_b η_m η_t
        (SPEC §7); ``eq2_window`` — the paper's Eq. 2 and 14: the field and road work draw on
        E_B = E_R η_b (θ_max − θ_min) directly, so the chain is η_b alone (38.8 kWh at the wheels for 50 kWh)."""
        b = vehicle.battery
        assert b is not None
        if battery_run == "eq2_window":
            chain = b.battery_efficiency
        else:
            chain = battery_chain_efficiency(b.battery_efficiency, b.motor_efficiency, vehicle.transmission_efficiency)
        return cls(rated_kwh=b.rated_kwh, soc_min=b.soc_min, soc_max=b.soc_max, chain_efficiency=chain)

    @property
    def usable_kwh(self) -> float:
        """Battery energy between θ_min and θ_max: E_R (θ_max − θ_min) [kWh]."""
        return self.rated_kwh * (self.soc_max - self.soc_min)

    def full_store(self) -> Store:
        return Store(battery_kwh=self.usable_kwh)

    def wheel_capacity_kwh(self, store: Store, operation: str | None) -> float:
        """E_wheel,now = battery energy above θ_min × η_b η_m η_t (L2020 Eq. 2; 50 kWh full → 31.33 kWh)."""
        return store.battery_kwh * self.chain_efficiency

    def draw(self, store: Store, wheel_kwh: float, operation: str | None) -> tuple[Store, Draw]:
        battery = wheel_kwh / self.chain_efficiency
        return Store(battery_kwh=store.battery_kwh - battery), Draw(battery_kwh=battery)

    def linear_draw(self) -> LinearDraw:
        """Battery energy = wheel energy / (η_b η_m η_t): the division :meth:`draw` does."""
        return LinearDraw("battery_kwh", self.chain_efficiency)
