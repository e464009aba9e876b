"""The supply registry: the energy-supply spec's ``kind`` → the class that simulates it.

A new supply is one module with a class that satisfies :class:`fleetsim.sim.supplies.base.Supply` (most simply a
:class:`~fleetsim.sim.supplies.base.SupplyBase` subclass) and one line, ``@register_supply("kind")`` on it
(``examples/supply.py``). The DES only calls :func:`make_supply` and the protocol's methods; it never asks which
class it holds. The kinds a YAML file may name are those of the schema's ``EnergySupplySpec`` union.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fleetsim.registry import Registry
from fleetsim.sim.supplies.base import Supply, SupplyContext

#: Supply classes by the spec's ``kind``; each is built by its ``from_spec(spec, ctx)``.
SUPPLIES: Registry[Any] = Registry("SystemSpec", "energy_supply.kind")


def register_supply(kind: str) -> Callable[[type], type]:
    """Class decorator: register a supply class (with ``from_spec(spec, ctx)``) under the spec ``kind``; a kind
    already registered raises ValueError (a plug-in never silently replaces a built-in)."""
    return SUPPLIES.register(kind)


def make_supply(spec: Any, ctx: SupplyContext) -> Supply:
    """The supply object of an energy-supply spec, built by the class registered for its ``kind``.

    Raises
    ------
    ConfigError
        If no class is registered for the kind (the message lists the known kinds).
    """
    return SUPPLIES.lookup(getattr(spec, "kind", None)).from_spec(spec, ctx)  # type: ignore[arg-type]


def supply_vehicles(spec: Any) -> int:
    """Vehicles a supply adds to the run's ledger after the fleet's (a mobile exchange's service vehicles): its
    class's ``extra_vehicles(spec)``, else 0."""
    extra = getattr(SUPPLIES.lookup(getattr(spec, "kind", None)), "extra_vehicles", None)
    return int(extra(spec)) if extra is not None else 0


def supply_supports_carry_over(spec: Any) -> bool:
    """Whether the supply of ``spec`` works with the authors' carry-over field runs (``field_runs:
    fixed_carry_over``): its class attribute ``supports_carry_over`` (default True)."""
    return bool(getattr(SUPPLIES.lookup(getattr(spec, "kind", None)), "supports_carry_over", True))
