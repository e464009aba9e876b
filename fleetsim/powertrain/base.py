"""The powertrain protocol: what the DES asks a vehicle's powertrain (SPEC §7, §12.5).

The DES thinks in energy *at the wheels*. A powertrain converts it into what its on-board store holds (battery
energy, diesel litres, or both for a hybrid), tells how much wheel energy the store can still deliver, and how
much store must be put back to be full again. Stores are small immutable records so that the ledger can check
the energy balance of every run.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable


# Named tuples rather than frozen dataclasses: they are made three times per field run on the DES's hot path.
class Store(NamedTuple):
    """The contents of a vehicle's on-board energy store above its reserve.

    battery_kwh : usable battery energy above θ_min [kWh] (0 for diesel)
    fuel_l : diesel in the tank [L] (0 for battery-electric)
    """

    battery_kwh: float = 0.0
    fuel_l: float = 0.0


class Draw(NamedTuple):
    """What delivering some wheel energy took from the store."""

    battery_kwh: float = 0.0
    fuel_l: float = 0.0


class LinearDraw(NamedTuple):
    """A draw that takes ``wheel_kwh / divisor`` from one field of the store, whatever the operation.

    The DES inlines such a draw on its hot path instead of calling :meth:`Powertrain.draw`; the powertrain
    promises that ``draw`` gives the same numbers (the same single division).

    store_field : "battery_kwh" or "fuel_l" — the :class:`Store` field drawn from
    divisor : wheel energy per unit of that field [kWh/kWh] or [kWh/L]
    """

    store_field: str
    divisor: float


@runtime_checkable
class Powertrain(Protocol):
    """A vehicle powertrain as the fleet DES sees it."""

    #: The spec's ``powertrain`` kind this object was made for ("battery_electric", "diesel", "series_hybrid", …);
    #: the key of :data:`fleetsim.powertrain.registry.POWERTRAINS`. A label for records, never a branch.
    kind: str

    def full_store(self) -> Store:
        """The store right after a full recharge/refuel/swap."""
        ...

    def wheel_capacity_kwh(self, store: Store, operation: str | None) -> float:
        """Wheel energy [kWh] the store can still deliver (before its reserve) for ``operation``
        (None: road transport)."""
        ...

    def draw(self, store: Store, wheel_kwh: float, operation: str | None) -> tuple[Store, Draw]:
        """Deliver ``wheel_kwh`` at the wheels for ``operation``; return the new store and what it took."""
        ...

    def linear_draw(self) -> LinearDraw | None:
        """The draw as one division of a single store field, if it is that simple (the DES inlines it), else None.

        A powertrain whose draw depends on the operation or on the store (the series hybrid) returns None and
        the DES calls :meth:`draw`.
        """
        ...
