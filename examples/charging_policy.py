"""Add a charging policy: charge only when the state of charge has fallen below a threshold, then to full.

Today's policies send a vehicle to its supply after every field run (``proportional``, ``full_window``). This one
keeps the battery when a run ended early — its field-task was done by the fleet — with more than ``threshold`` of
the usable window left, and goes on to the next task with what it has. The tractor asks it at one decision point
(back at the farm after a run: :meth:`when_to_leave`); the supply asks it how long a session takes
(:meth:`session_h`). A store too low for the next run is replenished first whatever the policy said.

The policy is one class and one registry line (``@register_charging_policy``); its parameter lives in its own
spec, a subclass of :class:`~fleetsim.config.schema.ChargingSpec` with its own ``kind``, given to a system in code
(``SystemSpec(..., charging=ThresholdChargingSpec(threshold=0.5))``) and run with
:func:`fleetsim.sim.scenario.run_scenario_year`. To name it in a YAML file — and so in batch runs, which read
specs from files and rebuild them from dumps — add the spec to ``fleetsim/config/schema.py`` (the ``kind`` of
``ChargingSpec``, or a union with this spec): the schema is the one place that declares what a file may say.
Run by ``tests/sim/test_examples.py``.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field

from fleetsim.config.schema import ChargingSpec
from fleetsim.sim.charging import register_charging_policy


class ThresholdChargingSpec(ChargingSpec):
    """Charge to full when the usable battery falls below ``threshold`` of its window [-]."""

    kind: Literal["threshold_soc"] = "threshold_soc"  # type: ignore[assignment]
    threshold: Annotated[float, Field(gt=0, lt=1, strict=True)] = 0.5


@register_charging_policy("threshold_soc")
class ThresholdCharging:
    """Replenish only below a share of the full store; sessions in proportion to what they put back (Eq. 15)."""

    def __init__(self, spec: ThresholdChargingSpec) -> None:
        self.threshold = spec.threshold

    def when_to_leave(self, vehicle: Any, now_h: float) -> bool:
        full_kwh = vehicle.powertrain.full_store().battery_kwh
        return vehicle.store.battery_kwh < self.threshold * full_kwh

    def session_h(self, amount_back: float, amount_full: float, h_per_unit: float) -> float:
        return amount_back * h_per_unit
