"""Add a powertrain: a battery-electric tractor that also powers an electric implement drive while it works.

Some implements (a powered harrow, a sprayer pump, a hydraulic pack) take electric power from the tractor's battery
while the field is worked, on top of the traction. Here that is a fixed ``IMPLEMENT_LOAD_KW`` at the DC bus during
field work and nothing on the road, so for an operation of field power P_field (SPEC §5) and a field run of
t = E_wheel / P_field hours the battery gives

    E_battery = E_wheel / (η_b η_m η_t) + P_implement t / η_b          (road: the first term alone)

The powertrain is a class that satisfies :class:`fleetsim.powertrain.base.Powertrain` (``kind``,
``full_store``, ``wheel_capacity_kwh``, ``draw``, ``linear_draw``) and one registry line,
``register_powertrain(KIND, ElectricWithImplementLoad.from_context)``. It reuses the built-in
:class:`~fleetsim.powertrain.electric.BatteryElectric` for the battery window and the wheel chain; its draw depends
on the operation, so ``linear_draw`` is None and the DES calls ``draw``.

A vehicle in code takes it with ``vehicle.model_copy(update={"powertrain": KIND})`` on a battery-electric vehicle
spec (its ``battery`` section is used); to name it in a YAML file, add ``KIND`` to the ``powertrain`` Literal of
``VehicleSpec`` in ``fleetsim/config/schema.py`` (the one place that declares what a file may say). Run by
``tests/powertrain/test_example_powertrain.py``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from fleetsim.config.schema import VehicleSpec
from fleetsim.exceptions import ConfigError
from fleetsim.inputs.fieldwork import field_operations
from fleetsim.powertrain import Draw, PowertrainContext, Store, register_powertrain
from fleetsim.powertrain.electric import BatteryElectric

#: The spec's ``powertrain`` kind of this example.
KIND = "electric_implement_drive"
#: Electric power of the implement drive at the DC bus while working a field [kW].
IMPLEMENT_LOAD_KW = 5.0


@dataclass(frozen=True)
class ElectricWithImplementLoad:
    """A battery-electric tractor with an electric implement drive of ``implement_load_kw`` in the field.

    electric : the battery and wheel chain (battery window θ_min…θ_max, η_b η_m η_t)
    battery_efficiency : η_b, battery → DC bus [-]
    implement_load_kw : implement drive power at the bus while working [kW]
    field_power_kw : P_field of every operation of the farm [kW]
    """

    electric: BatteryElectric
    battery_efficiency: float
    implement_load_kw: float
    field_power_kw: Mapping[str, float]
    kind: str = KIND

    @classmethod
    def from_context(cls, vehicle: VehicleSpec, context: PowertrainContext) -> ElectricWithImplementLoad:
        """The powertrain of a battery-electric vehicle spec on the context's farm (for its field powers)."""
        if context.farm is None or vehicle.battery is None:
            raise ConfigError("VehicleSpec", "powertrain", KIND, "a farm and a 'battery' section (a battery-electric spec)")
        operations = field_operations(context.farm, vehicle, context.draft_factors)
        return cls(
            electric=BatteryElectric.from_spec(vehicle, context.battery_run),
            battery_efficiency=vehicle.battery.battery_efficiency,
            implement_load_kw=IMPLEMENT_LOAD_KW,
            field_power_kw={name: op.field_power_kw for name, op in operations.items()},
        )

    def _implement_kwh_per_wheel_kwh(self, operation: str | None) -> float:
        """Battery energy of the implement drive per wheel kWh, P_implement / (P_field η_b) [kWh/kWh] (0 on the road)."""
        if operation is None:
            return 0.0
        return self.implement_load_kw / (self.field_power_kw[operation] * self.battery_efficiency)

    def full_store(self) -> Store:
        return self.electric.full_store()

    def wheel_capacity_kwh(self, store: Store, operation: str | None) -> float:
        """E_battery η_b η_m η_t / (1 + η_b η_m η_t × implement kWh per wheel kWh) [kWh]."""
        chain = self.electric.chain_efficiency
        return store.battery_kwh * chain / (1.0 + chain * self._implement_kwh_per_wheel_kwh(operation))

    def draw(self, store: Store, wheel_kwh: float, operation: str | None) -> tuple[Store, Draw]:
        battery = wheel_kwh / self.electric.chain_efficiency + wheel_kwh * self._implement_kwh_per_wheel_kwh(operation)
        return Store(battery_kwh=store.battery_kwh - battery), Draw(battery_kwh=battery)

    def linear_draw(self) -> None:
        return None  # the implement's share depends on the operation


register_powertrain(KIND, ElectricWithImplementLoad.from_context)
