"""Add a supply: conductive chargers with a fixed overhead per session (plugging in, authorising, unplugging).

The supply is a class that satisfies :class:`fleetsim.sim.supplies.base.Supply` and one registry line
(``@register_supply``). This one reuses the conductive charger bank (:class:`ConductiveCharging`: the
first-come-first-served queue booked on arrival, the energy and grid bookkeeping, its invariants) and changes one
thing: every session takes ``overhead_min`` longer than the charging policy's time. The manned schedule sees it
too, through ``service_time_h``.

Its parameters live in its own spec, a subclass of the conductive spec with its own ``kind``. A system in code
takes it with ``system.model_copy(update={"energy_supply": spec})`` and runs with
:func:`fleetsim.sim.scenario.run_scenario_year`; to name it in a YAML file (and so in batch runs), add the spec
class to the ``EnergySupplySpec`` union in ``fleetsim/config/schema.py`` (the one place that declares what a file
may say). Run by ``tests/sim/test_examples.py``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from fleetsim.config.schema import ConductiveChargingSpec
from fleetsim.sim.supplies import ConductiveCharging, SupplyContext, register_supply


class OverheadChargingSpec(ConductiveChargingSpec):
    """Conductive chargers whose every session takes ``overhead_min`` more [min]."""

    kind: Literal["conductive_overhead"]  # type: ignore[assignment]
    overhead_min: Annotated[float, Field(ge=0, strict=True)] = 5.0


@register_supply("conductive_overhead")
class OverheadCharging(ConductiveCharging):
    """CC with a fixed time per session on top of the charging policy's (L2020 Eq. 15 under ``proportional``)."""

    def __init__(self, spec: OverheadChargingSpec, ctx: SupplyContext) -> None:
        super().__init__(spec, ctx)
        self.overhead_h = spec.overhead_min / 60.0

    def _session_h(self, need_kwh: float) -> float:
        return super()._session_h(need_kwh) + self.overhead_h
