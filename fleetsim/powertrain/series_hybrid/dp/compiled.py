"""Lazy access to the compiled (numba) kernels of :mod:`._kernels`."""

from __future__ import annotations

from types import ModuleType


def kernels() -> ModuleType:
    """The compiled kernels (imported on first use: numba's import and the cache load cost ≈ 0.5 s once)."""
    from fleetsim.powertrain.series_hybrid.dp import _kernels

    return _kernels
