"""Dynamic-programming energy management of the series-hybrid tractor (PE2024 §3.2.1, Eq. 15–16).

The controls are u1 ∈ {1, 2, 3, 4} (powertrain status) × u2 ∈ {road, work} (gear): 8 controls, indexed
``c = 2 (u1 − 1) + gear`` with gear 0 = road, 1 = work. The state is the battery state of charge on a uniform
grid in [0.15, 1], augmented by the previous control so that the drivability terms β1 Δu1² + β2 Δu2² and the
ICE start fuel are exact.

Speed: the SoC change of a control does not depend on the SoC (``ControlOutcomes`` are SoC-independent), so
on a uniform grid the linear interpolation of the value function at ``s + ΔSoC`` is a fixed two-point stencil
per (time step, control): an integer shift ``k`` and a weight ``f`` (:mod:`.stage`). One backward step is then
one gather of both stencil points from a padded value array, a handful of (8, S) array operations and one
(8, 8, S) add and minimum — no Python loop over the grid (:mod:`.backward`). The only SoC-dependent pieces
(regeneration blocked at SoC ≥ 0.85, the all-electric penalty below SoC 0.5) split the grid into fixed regions.

That numpy formulation (``backend="numpy"``, the reference) still pays ≈ 10 numpy calls of interpreter
overhead per 1-s step. The default ``backend="numba"`` runs the whole backward recursion, the forward pass
(:mod:`.forward`) and the region-by-region band recursion (:mod:`.band`) as three compiled loops
(:mod:`._kernels`) that do the same floating-point operations in the same order, so both backends give
identical costs and trajectories.

Feasibility: infinite penalties are carried as a large finite number ``BIG_EUR`` (interpolation never forms
``0 · ∞``). The exact band of SoC from which the rest of the cycle is feasible is computed first
(:func:`.band.feasible_band`); next states outside it cost ``BIG_EUR`` exactly, and grid points outside it
take the nearest admissible value, so infeasibility does not creep into the grid by interpolation. A DP value
above ``INFEASIBLE_ABOVE_EUR`` at the initial SoC means no admissible sequence.

Modules: :mod:`.settings` (control set, SoC grid, penalties, prices), :mod:`.stage` (SoC-independent stage
costs and stencils), :mod:`.band`, :mod:`.backward`, :mod:`.forward`, :mod:`.summary` (:class:`DPResult`),
:mod:`.solve` (:func:`solve_dp`, the sequence of them).
"""

from __future__ import annotations

from fleetsim.powertrain.series_hybrid.dp.settings import (
    BACKENDS,
    CONTROL_GEAR,
    CONTROL_U1,
    N_CONTROLS,
    U1_VALUES,
    U2_VALUES,
    DPPrices,
    DPSettings,
    dp_prices,
    dp_settings,
    soc_grid,
)
from fleetsim.powertrain.series_hybrid.dp.solve import solve_dp
from fleetsim.powertrain.series_hybrid.dp.summary import DPResult

__all__ = [
    "BACKENDS",
    "CONTROL_GEAR",
    "CONTROL_U1",
    "N_CONTROLS",
    "U1_VALUES",
    "U2_VALUES",
    "DPPrices",
    "DPResult",
    "DPSettings",
    "dp_prices",
    "dp_settings",
    "soc_grid",
    "solve_dp",
]
