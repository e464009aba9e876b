"""fleetsim: discrete-event simulation of autonomous electric and hybrid tractor fleets."""

from __future__ import annotations

__version__ = "0.1.0"
