"""One registry type for every extension point: a spec's ``kind`` → the class or factory that implements it.

The supplies, dispatch and charging policies (``fleetsim.sim``) and the powertrains (``fleetsim.powertrain``) each
keep one :class:`Registry`. It is a ``dict`` (tests may ``monkeypatch.setitem`` it) that refuses to replace a
kind — a plug-in never silently takes a built-in's place — and whose lookup fails with the project's
:class:`~fleetsim.exceptions.ConfigError`, naming the field and the kinds that are there.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from fleetsim.exceptions import ConfigError

T = TypeVar("T")


class Registry(dict[str, T]):
    """Implementations by kind, for the spec field ``field`` of ``where`` (e.g. ``SystemSpec``, ``dispatch``).

    ``reserved`` kinds are names the field accepts that are not registrations (e.g. ``charging.kind: profile``).
    """

    def __init__(self, where: str, field: str, *, reserved: tuple[str, ...] = ()) -> None:
        super().__init__()
        self.where, self.field, self.reserved = where, field, reserved

    def add(self, kind: str, item: T) -> T:
        """Register ``item`` under ``kind``; a kind already there (or reserved) raises ValueError."""
        if kind in self or kind in self.reserved:
            raise ValueError(f"{self.field} kind {kind!r} is already registered")
        self[kind] = item
        return item

    def register(self, kind: str) -> Callable[[T], T]:
        """Class decorator: ``@registry.register("kind")`` adds the class under ``kind``."""
        return lambda item: self.add(kind, item)

    def lookup(self, kind: str) -> T:
        """The implementation of ``kind``; an unknown kind raises ConfigError listing the known ones."""
        try:
            return self[kind]
        except KeyError:
            reserved = "".join(f" or {r!r}" for r in self.reserved)
            raise ConfigError(self.where, self.field, kind, f"one of {sorted(self)}{reserved}") from None
