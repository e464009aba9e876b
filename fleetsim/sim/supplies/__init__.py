"""Energy supply at the farm (SPEC §8): one :class:`~fleetsim.sim.supplies.base.Supply` per spec ``kind``.

| kind | class | module |
|---|---|---|
| ``conductive`` | :class:`ConductiveCharging` | ``conductive.py`` |
| ``battery_exchange`` | :class:`BatteryExchange` | ``exchange.py`` |
| ``pump`` | :class:`DieselPump` | ``pump.py`` |
| ``pump_and_charger`` | :class:`PumpAndCharger` | ``pump_and_charger.py`` |
| ``mobile_exchange`` | :class:`MobileExchange` | ``mobile.py`` |

Each registers itself with ``@register_supply("kind")`` (:mod:`fleetsim.sim.supplies.registry`); importing this
package registers the built-ins.
"""

from __future__ import annotations

from fleetsim.sim.supplies.base import (
    ChargerBank,
    FifoPool,
    ScheduledBank,
    Supply,
    SupplyBase,
    SupplyContext,
)
from fleetsim.sim.supplies.conductive import ConductiveCharging
from fleetsim.sim.supplies.exchange import Battery, BatteryExchange
from fleetsim.sim.supplies.mobile import MobileExchange
from fleetsim.sim.supplies.pump import DieselPump
from fleetsim.sim.supplies.pump_and_charger import PumpAndCharger
from fleetsim.sim.supplies.registry import (
    SUPPLIES,
    make_supply,
    register_supply,
    supply_supports_carry_over,
    supply_vehicles,
)

__all__ = [
    "SUPPLIES",
    "Battery",
    "BatteryExchange",
    "ChargerBank",
    "ConductiveCharging",
    "DieselPump",
    "FifoPool",
    "MobileExchange",
    "PumpAndCharger",
    "ScheduledBank",
    "Supply",
    "SupplyBase",
    "SupplyContext",
    "make_supply",
    "register_supply",
    "supply_supports_carry_over",
    "supply_vehicles",
]
