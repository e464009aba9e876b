"""Charging policies: when a vehicle goes to replenish, and how long a replenishment takes (SPEC §8, §16).

A policy is a small object with two decisions, asked by the tractor and by the energy supply:

- :meth:`ChargingPolicy.when_to_leave` — the tractor, back at the farm after a field run, asks whether to queue
  for its supply now (both of today's rules: always);
- :meth:`ChargingPolicy.session_h` — the supply asks how long a session that puts back ``amount_back`` (kWh into
  a battery, or litres into a tank) takes.

The system's ``charging`` spec names the policy by its ``kind`` (:class:`fleetsim.config.schema.ChargingSpec`);
``kind: profile`` (the default) takes the model option ``recharge`` — one source of truth for the study's rule:
:func:`charging_kind`. A new policy is a class with these two methods and one line ``@register_charging_policy
("kind")`` (``examples/charging_policy.py``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

from fleetsim.config.model import ModelOptions
from fleetsim.config.schema import ChargingSpec, SystemSpec
from fleetsim.registry import Registry


@runtime_checkable
class ChargingPolicy(Protocol):
    """When a vehicle replenishes and how long a session takes."""

    #: the spec's ``kind`` the policy is registered under
    kind: str

    def when_to_leave(self, vehicle: Any, now_h: float) -> bool:
        """Whether ``vehicle`` (a :class:`fleetsim.sim.tractor.Tractor`, back at the farm after a field run at
        ``now_h`` [h]) queues for its supply now; False sends it to its next field run with the store it has."""
        ...

    def session_h(self, amount_back: float, amount_full: float, h_per_unit: float) -> float:
        """The duration of a session [h] that puts back ``amount_back`` [kWh or L] into a store that holds
        ``amount_full`` [kWh or L] when full (the usable battery window, or the tank), at ``h_per_unit`` [h/kWh or
        h/L] (L2020 Eq. 15 per kWh: 1 / (P_C η_charger); a pump: 1 / flow)."""
        ...

    # optional: ``charge_while_waiting(vehicle, now_h) -> bool`` — asked when a vehicle at the farm with a store
    # that is not full is about to wait for workable soil or rest; True replenishes it first (a policy without the
    # method never does: the study's)


#: Policy classes by kind; each is built from the system's charging spec (``cls(spec)``).
CHARGING_POLICIES: Registry[Callable[[ChargingSpec], ChargingPolicy]] = Registry(
    "SystemSpec", "charging.kind", reserved=("profile",))


def register_charging_policy(kind: str) -> Callable[[type], type]:
    """Class decorator: register a charging policy under ``kind`` (the value of a system's ``charging.kind``); a
    kind already registered, or ``profile``, raises ValueError (a plug-in never silently replaces a policy)."""

    def register(cls: type) -> type:
        cls.kind = kind
        return CHARGING_POLICIES.add(kind, cls)

    return register


@register_charging_policy("proportional")
class ProportionalCharging:
    """After every field run; the session time in proportion to what is put back (L2020 §2.7.1, Eq. 15)."""

    kind = "proportional"

    def __init__(self, spec: ChargingSpec | None = None) -> None:
        self.spec = spec

    def when_to_leave(self, vehicle: Any, now_h: float) -> bool:
        return True

    def session_h(self, amount_back: float, amount_full: float, h_per_unit: float) -> float:
        return amount_back * h_per_unit


@register_charging_policy("full_window")
class FullWindowCharging:
    """After every field run; every session takes the full window's time whatever it puts back: E_R (θ_max − θ_min)
    / (P_C η_charger) for a battery, the full tank's time for a pump (the authors' model, system_3990 ``Charger
    time``, ``BattChangCharg``)."""

    kind = "full_window"

    def __init__(self, spec: ChargingSpec | None = None) -> None:
        self.spec = spec

    def when_to_leave(self, vehicle: Any, now_h: float) -> bool:
        return True

    def session_h(self, amount_back: float, amount_full: float, h_per_unit: float) -> float:
        return amount_full * h_per_unit


def store_fraction(store: Any, full: Any) -> float:
    """The share of the full store left [-]: the smallest over the store's fields that a full store holds (the
    battery, the tank, or both for a series hybrid)."""
    return min(s / f for s, f in zip(store, full, strict=True) if f > 0)


@register_charging_policy("opportunistic")
class OpportunisticCharging:
    """Charge when waiting anyway (issue 12, policy 1): after a run only below ``threshold_soc`` of the full store;
    at the start of a weather wait or a manned night's rest, up to full. Sessions in proportion to what they put
    back (L2020 Eq. 15)."""

    kind = "opportunistic"

    def __init__(self, spec: Any) -> None:
        self.spec = spec
        self.threshold = spec.threshold_soc

    def when_to_leave(self, vehicle: Any, now_h: float) -> bool:
        return store_fraction(vehicle.store, vehicle.powertrain.full_store()) < self.threshold

    def charge_while_waiting(self, vehicle: Any, now_h: float) -> bool:
        """Whether ``vehicle``, at the farm and about to wait for workable soil or through its rest, replenishes
        first (the tractor asks only when its store is not full)."""
        return True

    def session_h(self, amount_back: float, amount_full: float, h_per_unit: float) -> float:
        return amount_back * h_per_unit


#: The policy of a supply built without one (tests, examples): the physical rule.
PROPORTIONAL = ProportionalCharging()


def charging_kind(system: SystemSpec, model: ModelOptions) -> str:
    """The registered policy kind a system uses under ``model``.

    ``charging.kind: profile`` takes the model option ``recharge`` (``proportional`` or ``full_window``) for
    battery-electric and diesel fleets; a series hybrid charges in proportion to the energy under either profile
    (the authors' model has no hybrid; the option applies to the study's vehicles only). Any other kind names the
    policy itself.
    """
    kind = system.charging.kind
    if kind != "profile":
        return kind
    return "proportional" if system.vehicles.powertrain == "series_hybrid" else model.recharge


def make_charging_policy(system: SystemSpec, model: ModelOptions) -> ChargingPolicy:
    """The charging policy object of ``system`` under ``model`` (:func:`charging_kind`)."""
    kind = charging_kind(system, model)
    return CHARGING_POLICIES.lookup(kind)(system.charging)
