"""The backward recursion of PE2024 Eq. 16 on the uniform SoC grid, numpy reference and compiled.

One backward step is one gather of both stencil points from a padded value array, a handful of (8, S) array
operations and one (8, 8, S) add and minimum — no Python loop over the grid. The numpy formulation
(``backend="numpy"``) still pays ≈ 10 numpy calls of interpreter overhead per 1-s step; the compiled kernel
(``_kernels.backward_kernel``) does the same floating-point operations in the same order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fleetsim.powertrain.series_hybrid.dp.compiled import kernels
from fleetsim.powertrain.series_hybrid.dp.settings import BIG_EUR, N_CONTROLS


@dataclass(frozen=True)
class BackwardProblem:
    """The arrays of the backward recursion (shapes: T steps, 8 controls, S grid points).

    ``value`` (8, S) is V_T [€]; ``k_*`` / ``f_*`` (T, 8) the stencil shift [cells] and weight [-] below / at
    or above the regeneration limit, ``pad`` [cells] the padding of the value array beyond the largest shift;
    ``has_regen`` (T,) whether the two regions differ; ``hi_region`` (S,) grid points at or above the limit;
    ``penalty_low`` (8, S) the all-electric low-SoC penalty [€]; ``regen_extra`` (T, 8) the stage cost above
    the limit minus below [€]; ``d_*`` (T, 8) ΔSoC [-]; ``band_*`` (T + 1,) the feasible band [-],
    ``*_active`` whether its edge is inside the window and ``i_*`` its grid indices; ``trans`` (T, 8, 8) the
    SoC-independent stage plus transition cost [€]. Outputs: ``w_store`` (T, 8, S) [€] when ``store_values``,
    else ``policy`` (T, 8, S) int8.
    """

    value: np.ndarray
    pad: int
    k_lo: np.ndarray
    f_lo: np.ndarray
    k_hi: np.ndarray
    f_hi: np.ndarray
    has_regen: np.ndarray
    hi_region: np.ndarray
    penalty_low: np.ndarray
    regen_extra: np.ndarray
    d_lo: np.ndarray
    d_hi: np.ndarray
    grid: np.ndarray
    band_low: np.ndarray
    band_high: np.ndarray
    low_active: np.ndarray
    high_active: np.ndarray
    i_low: np.ndarray
    i_high: np.ndarray
    trans: np.ndarray
    store_values: bool
    w_store: np.ndarray
    policy: np.ndarray


def backward_numpy(b: BackwardProblem) -> np.ndarray:
    """The backward recursion (Eq. 16) with whole-grid numpy operations per step: the reference path.

    Fills ``b.w_store`` or ``b.policy`` and returns W of step 0, (8, S) [€]. One step: one gather of both
    stencil points from a padded value array, a few (8, S) operations, one (8, 8, S) add and a minimum over
    the control.

    Why one function of ~60 lines: one loop over time whose locals are bound once before it (a hot path);
    splitting the body would add a Python call per 1-s step.
    """
    n_t, n_s = b.trans.shape[0], b.grid.size
    pad = b.pad
    width = n_s + 2 * pad
    base_idx = (np.arange(N_CONTROLS)[:, None] * width + pad + np.arange(n_s)[None, :]).astype(np.int64)
    padded = np.full(N_CONTROLS * width, BIG_EUR)
    interior = padded.reshape(N_CONTROLS, width)[:, pad : pad + n_s]  # view: V_{t+1}[p, s]
    interior[...] = b.value
    base2 = np.stack((base_idx, base_idx + 1))  # the two stencil points, (2, 8, S)
    store_values, w_store, policy = b.store_values, b.w_store, b.policy
    q = np.empty((N_CONTROLS, N_CONTROLS, n_s))
    w_buf = np.empty((N_CONTROLS, n_s))
    hi_col = b.hi_region[None, :]
    trans_col = b.trans[:, :, :, None]  # (T, 8, 8, 1): broadcasts against W (8, S) to (8 p, 8 c, S)
    low_active, high_active = b.low_active.tolist(), b.high_active.tolist()
    i_low_l, i_high_l = b.i_low.tolist(), b.i_high.tolist()
    regen_steps = b.has_regen.tolist()
    k_lo, f_lo, k_hi, f_hi = b.k_lo, b.f_lo, b.k_hi, b.f_hi
    d_lo, d_hi, regen_extra, penalty_low = b.d_lo, b.d_hi, b.regen_extra, b.penalty_low
    band_low, band_high = b.band_low, b.band_high
    k_col, f_col = k_lo[:, :, None], f_lo[:, :, None]
    grid_row = b.grid[None, :]

    for t in range(n_t - 1, -1, -1):
        lo_on, hi_on = low_active[t + 1], high_active[t + 1]
        if lo_on:  # below the band: the nearest admissible value (the band edge masks what is truly out)
            il = i_low_l[t + 1]
            interior[:, :il] = interior[:, il : il + 1]
        if hi_on:
            ih = i_high_l[t + 1]
            interior[:, ih + 1 :] = interior[:, ih : ih + 1]
        regen = regen_steps[t]
        if regen:
            k = np.where(hi_col, k_hi[t][:, None], k_lo[t][:, None])
            f = np.where(hi_col, f_hi[t][:, None], f_lo[t][:, None])
        else:
            k, f = k_col[t], f_col[t]
        v = padded.take(base2 + k)  # (2, 8, S): V at the lower and upper stencil points
        w = w_store[t] if store_values else w_buf
        np.subtract(v[1], v[0], out=w)
        w *= f
        w += v[0]  # linear interpolation v0 + f (v1 − v0)
        w += penalty_low
        if regen:
            w += np.where(hi_col, regen_extra[t][:, None], 0.0)
        if lo_on or hi_on:
            nxt = grid_row + (np.where(hi_col, d_hi[t][:, None], d_lo[t][:, None]) if regen else d_lo[t][:, None])
            w[(nxt < band_low[t + 1] - 1e-9) | (nxt > band_high[t + 1] + 1e-9)] = BIG_EUR
        if t == 0:
            break
        np.add(w, trans_col[t], out=q)
        if not store_values:
            policy[t] = q.argmin(axis=1)
        np.minimum.reduce(q, axis=1, out=interior)
    return w


def backward_numba(b: BackwardProblem) -> np.ndarray:
    """The backward recursion in one compiled call (``_kernels.backward_kernel``); same numbers as numpy."""
    n_s = b.grid.size
    padded = np.full((N_CONTROLS, n_s + 2 * b.pad), BIG_EUR)
    padded[:, b.pad : b.pad + n_s] = b.value
    w_first = np.empty((N_CONTROLS, n_s))
    c = np.ascontiguousarray
    kernels().backward_kernel(
        padded, int(b.pad), c(b.k_lo, np.int64), c(b.f_lo, float), c(b.k_hi, np.int64), c(b.f_hi, float),
        c(b.has_regen, bool), c(b.hi_region, bool), c(b.penalty_low, float), c(b.regen_extra, float),
        c(b.d_lo, float), c(b.d_hi, float), c(b.grid, float), c(b.band_low, float), c(b.band_high, float),
        c(b.low_active, bool), c(b.high_active, bool), c(b.i_low, np.int64), c(b.i_high, np.int64),
        c(b.trans, float), float(BIG_EUR), bool(b.store_values), b.w_store, b.policy, w_first,
    )  # fmt: skip
    return w_first
