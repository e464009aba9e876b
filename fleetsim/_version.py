"""fleetsim's version, in a module of its own: every layer may import it without importing the package root
(``fleetsim/__init__.py`` re-exports the public API, which sits above every layer)."""

from __future__ import annotations

__version__ = "0.1.0"
