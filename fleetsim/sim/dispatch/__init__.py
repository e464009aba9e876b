"""Dispatch policies: which field-task a vehicle works next (SPEC §3; issue 12).

| kind | class | module |
|---|---|---|
| ``slot_then_field`` | :class:`SlotThenField` (the study's; the default) | ``slot_then_field.py`` |
| ``split_fields`` | :class:`SplitFields` | ``split_fields.py`` |

Each registers itself with ``@register_dispatch("kind")`` (:mod:`fleetsim.sim.dispatch.base`); importing this
package registers the built-ins.
"""

from __future__ import annotations

from fleetsim.sim.dispatch.base import (
    DISPATCH_POLICIES,
    Dispatch,
    DispatchFactory,
    Period,
    make_dispatch,
    open_period,
    register_dispatch,
    supports_carry_over,
)
from fleetsim.sim.dispatch.slot_then_field import SlotThenField
from fleetsim.sim.dispatch.split_fields import SplitFields

__all__ = [
    "DISPATCH_POLICIES",
    "Dispatch",
    "DispatchFactory",
    "Period",
    "SlotThenField",
    "SplitFields",
    "make_dispatch",
    "open_period",
    "register_dispatch",
    "supports_carry_over",
]
