"""Compiled (numba) inner loops of the series-hybrid DP (:func:`fleetsim.powertrain.series_hybrid.dp.solve_dp`).

The numpy formulation (``backward.py``, ``forward.py``, ``band.py``) spends its time in ≈ 10 numpy calls per 1-s step on (8, S) arrays, each
costing more interpreter overhead than arithmetic (S = 86 at grid 0.01). These kernels run the whole
backward recursion over time (:func:`backward_kernel`), the whole forward simulation
(:func:`forward_kernel`) and the region-by-region feasible-band recursion (:func:`band_kernel`) in compiled
code instead.

They are written to give **bit-identical** numbers to the numpy reference path (``backend="numpy"``): the same
floating-point operations in the same order (no ``fastmath``, so no reassociation or fused multiply-add), the
first index on ties of an argmin, the same nearest-admissible filling of the grid outside the feasible band.
Infinite costs are the large finite number ``big`` (``settings.BIG_EUR``) as in the reference.

Compiled once per machine and cached on disk (``cache=True``, in ``__pycache__`` beside this file); every
array argument is C-contiguous with a fixed dtype so that one specialisation serves every call.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Band tolerances of the reference implementation [-] (a next SoC this far outside the band still counts).
_BAND_TOL: float = 1e-9
_REGEN_TOL: float = 1e-12


@njit(cache=True, nogil=True)
def _stage_plus_future(
    padded: np.ndarray,
    pad: int,
    c: int,
    s_from: int,
    s_to: int,
    k: int,
    f: float,
    d: float,
    extra: float,
    add_extra: bool,
    masked: bool,
    lo_edge: float,
    hi_edge: float,
    grid: np.ndarray,
    penalty_low: np.ndarray,
    big: float,
    w: np.ndarray,
) -> None:
    """W[c, s] for s in [s_from, s_to) of one region: V interpolated at s + ΔSoC plus the stage cost [€].

    The operations and their order are those of the numpy reference: (v1 − v0) f + v0 + penalty (+ extra,
    0.0 included below the regeneration limit on a step with regeneration), ``big`` outside the band.
    """
    for s in range(s_from, s_to):
        j = pad + s + k
        v0 = padded[c, j]
        x = (padded[c, j + 1] - v0) * f
        x = x + v0  # linear interpolation v0 + f (v1 − v0)
        x = x + penalty_low[c, s]
        if add_extra:
            x = x + extra
        if masked:
            nxt = grid[s] + d
            if nxt < lo_edge or nxt > hi_edge:
                x = big
        w[c, s] = x


# 139 lines: one compiled loop over time; a call per step to smaller kernels would cost speed and the long
# argument list mirrors BackwardProblem field by field.
@njit(cache=True, nogil=True)
def backward_kernel(
    padded: np.ndarray,
    pad: int,
    k_lo: np.ndarray,
    f_lo: np.ndarray,
    k_hi: np.ndarray,
    f_hi: np.ndarray,
    has_regen: np.ndarray,
    hi_region: np.ndarray,
    penalty_low: np.ndarray,
    regen_extra: np.ndarray,
    d_lo: np.ndarray,
    d_hi: np.ndarray,
    grid: np.ndarray,
    band_low: np.ndarray,
    band_high: np.ndarray,
    low_active: np.ndarray,
    high_active: np.ndarray,
    i_low: np.ndarray,
    i_high: np.ndarray,
    trans: np.ndarray,
    big: float,
    store_values: bool,
    w_store: np.ndarray,
    policy: np.ndarray,
    w_first: np.ndarray,
) -> None:
    """Backward recursion of PE2024 Eq. 16 over all steps t = T−1 … 0, in place.

    Per step: fill the value function outside the feasible band with the nearest admissible grid value,
    W[c, s] = V_{t+1} interpolated at s + ΔSoC_c (fixed two-point stencil ``k``, ``f``) + the SoC-dependent
    stage cost (all-electric penalty below SoC 0.5, the no-regeneration cost difference at SoC ≥ 0.85),
    ``big`` for next states outside the band; then V_t[p, s] = min_c W[c, s] + trans[t, p, c].

    Parameters
    ----------
    padded
        (8, S + 2 pad) value array [€]: on entry V_T in columns ``pad … pad + S − 1`` and ``big`` around it;
        overwritten with V_1 (the padding is never written).
    pad
        Padding width [grid cells], larger than every stencil shift.
    k_lo, f_lo, k_hi, f_hi
        (T, 8) stencil shift [cells] and weight [-] below / at or above the regeneration limit.
    has_regen
        (T,) whether the two regions differ at step t.
    hi_region
        (S,) grid point at or above the regeneration limit.
    penalty_low
        (8, S) all-electric low-SoC penalty [€].
    regen_extra
        (T, 8) stage cost at or above the regeneration limit minus the one below [€].
    d_lo, d_hi
        (T, 8) SoC change of every control [-] below / at or above the regeneration limit.
    grid
        (S,) SoC grid [-].
    band_low, band_high, low_active, high_active, i_low, i_high
        (T + 1,) feasible band [-], whether each edge is inside the window, and its grid indices.
    trans
        (T, 8 previous, 8 control) SoC-independent stage plus transition cost [€].
    big
        The finite stand-in for an infinite cost [€].
    store_values
        Store W of every step in ``w_store`` (T, 8, S) [€]; otherwise the argmin policy in ``policy``
        (T, 8 previous, S) int8 (first index on ties, as ``numpy.argmin``).
    w_first
        (8, S) output: W of step 0 [€] (the caller adds the first step's transition cost).
    """
    n_t = trans.shape[0]
    n_c = trans.shape[1]
    n_s = grid.shape[0]
    w = np.empty((n_c, n_s))
    best = np.empty(n_s)
    arg = np.empty(n_s, dtype=np.int8)
    # first grid point of the no-regeneration region; the grid increases, so the region is a suffix of it
    hi_start = n_s
    for s in range(n_s - 1, -1, -1):
        if hi_region[s]:
            hi_start = s
    for t in range(n_t - 1, -1, -1):
        lo_on = low_active[t + 1]
        hi_on = high_active[t + 1]
        if lo_on:  # below the band: the nearest admissible value
            il = i_low[t + 1]
            for p in range(n_c):
                edge = padded[p, pad + il]
                for s in range(il):
                    padded[p, pad + s] = edge
        if hi_on:
            ih = i_high[t + 1]
            for p in range(n_c):
                edge = padded[p, pad + ih]
                for s in range(ih + 1, n_s):
                    padded[p, pad + s] = edge
        regen = has_regen[t]
        masked = lo_on or hi_on
        lo_edge = band_low[t + 1] - _BAND_TOL
        hi_edge = band_high[t + 1] + _BAND_TOL
        if store_values:
            w = w_store[t]
        split = hi_start if regen else n_s  # grid points ≥ split use the no-regeneration arrays
        for c in range(n_c):
            _stage_plus_future(padded, pad, c, 0, split, k_lo[t, c], f_lo[t, c], d_lo[t, c], 0.0, regen,
                               masked, lo_edge, hi_edge, grid, penalty_low, big, w)  # fmt: skip
            if regen:
                _stage_plus_future(padded, pad, c, split, n_s, k_hi[t, c], f_hi[t, c], d_hi[t, c],
                                   regen_extra[t, c], True, masked, lo_edge, hi_edge, grid, penalty_low, big,
                                   w)  # fmt: skip
        if t == 0:
            for c in range(n_c):
                for s in range(n_s):
                    w_first[c, s] = w[c, s]
            break
        for p in range(n_c):
            tr = trans[t, p, 0]
            for s in range(n_s):
                best[s] = w[0, s] + tr
            if store_values:
                for c in range(1, n_c):
                    tr = trans[t, p, c]
                    for s in range(n_s):  # an unconditional store (a select) lets LLVM vectorise
                        x = w[c, s] + tr
                        b = best[s]
                        best[s] = x if x < b else b
            else:
                for s in range(n_s):
                    arg[s] = 0
                for c in range(1, n_c):
                    tr = trans[t, p, c]
                    ci = np.int8(c)
                    for s in range(n_s):
                        x = w[c, s] + tr
                        b = best[s]
                        lower = x < b  # strict: the first control wins a tie, as numpy.argmin
                        best[s] = x if lower else b
                        arg[s] = ci if lower else arg[s]
                for s in range(n_s):
                    policy[t, p, s] = arg[s]
            for s in range(n_s):
                padded[p, pad + s] = best[s]


# 102 lines: the forward loop mirrors forward.forward_numpy statement by statement (bit-identity is checked
# by reading the two side by side); splitting it would cost a compiled call per step.
@njit(cache=True, nogil=True)
def forward_kernel(
    policy: np.ndarray,
    policy0: np.ndarray,
    w_store: np.ndarray,
    trans: np.ndarray,
    grid: np.ndarray,
    soc_initial: float,
    d_lo: np.ndarray,
    d_hi: np.ndarray,
    feas_lo: np.ndarray,
    feas_hi: np.ndarray,
    cost_lo: np.ndarray,
    cost_hi: np.ndarray,
    penalty_low_soc: np.ndarray,
    band_low: np.ndarray,
    band_high: np.ndarray,
    soc_regen_max: float,
    soc_electric_min: float,
    soc_min: float,
    soc_max: float,
    controls: np.ndarray,
    soc: np.ndarray,
) -> tuple[int, int]:
    """Forward simulation of the optimal policy from the true (off-grid) SoC, in place.

    The same rules as ``forward.forward_numpy`` (see there): with stored costs (``w_store`` of length T) the control
    minimises the interpolated W at the true SoC plus the transition cost from the previous control,
    otherwise the int8 policy of the nearest grid point; a control not admissible at the true SoC is replaced
    by the admissible one of least cost (W-based, or the immediate cost in policy mode) and counted.

    Parameters
    ----------
    penalty_low_soc
        (8,) all-electric low-SoC penalty of every control [€] (applied below ``soc_electric_min``).
    controls, soc
        Outputs: (T,) int64 control indices and (T + 1,) SoC [-].

    Returns
    -------
    (corrections, failed_step)
        Number of corrected steps, and the step with no admissible control (−1 when none).
    """
    n_t = feas_lo.shape[0]
    n_c = trans.shape[1]
    n_s = grid.shape[0]
    h = grid[1] - grid[0]
    s0 = grid[0]
    regen_soc = soc_regen_max - _REGEN_TOL
    use_values = w_store.shape[0] == n_t
    inv_h = 1.0 / h
    tot = np.empty(n_c)
    stage = np.empty(n_c)
    s = soc_initial
    soc[0] = s
    prev = 0
    corrections = 0
    for t in range(n_t):
        if use_values:
            x = (s - s0) * inv_h
            i = min(int(x), n_s - 2)
            fr = x - i
            if grid[i] < band_low[t] - _BAND_TOL:  # nearest admissible grid value, as in the backward pass
                fr = 1.0
            elif grid[i + 1] > band_high[t] + _BAND_TOL:
                fr = 0.0
            g0 = 1.0 - fr
            c = 0
            for cc in range(n_c):
                tot[cc] = w_store[t, cc, i] * g0 + w_store[t, cc, i + 1] * fr + trans[t, prev, cc]
                if tot[cc] < tot[c]:
                    c = cc
        else:
            i = min(max(int(np.rint((s - s0) * inv_h)), 0), n_s - 1)
            c = int(policy0[i]) if t == 0 else int(policy[t, prev, i])
        hi = s >= regen_soc
        lo_e = band_low[t + 1] - _BAND_TOL
        hi_e = band_high[t + 1] + _BAND_TOL
        nxt = s + (d_hi[t, c] if hi else d_lo[t, c])
        ok = feas_hi[t, c] if hi else feas_lo[t, c]
        if not (ok and lo_e <= nxt <= hi_e):
            corrections += 1
            for cc in range(n_c):
                if use_values:  # the DP's own ranking, restricted to what is admissible at the true SoC
                    stage[cc] = tot[cc]
                else:  # the immediate cost
                    stage[cc] = ((cost_hi[t, cc] if hi else cost_lo[t, cc]) - cost_lo[t, cc]) + trans[t, prev, cc]
                    if s < soc_electric_min:
                        stage[cc] = stage[cc] + penalty_low_soc[cc]
            c = -1
            for cc in range(n_c):
                d = d_hi[t, cc] if hi else d_lo[t, cc]
                okc = feas_hi[t, cc] if hi else feas_lo[t, cc]
                if okc and lo_e <= s + d <= hi_e and (c < 0 or stage[cc] < stage[c]):
                    c = cc
            if c < 0:
                return corrections, t
            nxt = s + (d_hi[t, c] if hi else d_lo[t, c])
        s = min(max(nxt, soc_min), soc_max)
        soc[t + 1] = s
        controls[t] = c
        prev = c
    return corrections, -1


@njit(cache=True, nogil=True)
def band_kernel(
    d_lo: np.ndarray,
    d_hi: np.ndarray,
    feas_lo: np.ndarray,
    feas_hi: np.ndarray,
    low_end: float,
    high_end: float,
    soc_min: float,
    soc_max: float,
    regen_soc: float,
    low: np.ndarray,
    high: np.ndarray,
) -> None:
    """The feasible SoC band [low(t), high(t)] stepped exactly, region by region (``band._band_stepwise``).

    Per step and feasible control: the smallest SoC s with s + ΔSoC(s) ≥ low(t + 1) and the largest with
    s + ΔSoC(s) ≤ high(t + 1), ΔSoC taken in the region of s (``d_lo`` below ``regen_soc``, ``d_hi`` at or
    above it) [-]; then clipped to [soc_min, soc_max]. Writes the (T + 1,) arrays ``low`` and ``high``.
    """
    n_t = feas_lo.shape[0]
    n_c = feas_lo.shape[1]
    low[n_t] = low_end
    high[n_t] = high_end
    lo_v = low_end
    hi_v = high_end
    for t in range(n_t - 1, -1, -1):
        best_lo = np.inf
        best_hi = -np.inf
        for c in range(n_c):
            if feas_lo[t, c]:
                dl = d_lo[t, c]
                if lo_v - dl < regen_soc:
                    best_lo = min(best_lo, lo_v - dl)
                if hi_v - dl >= soc_min:
                    best_hi = max(best_hi, min(regen_soc - _REGEN_TOL, hi_v - dl))
            if feas_hi[t, c]:
                dh = d_hi[t, c]
                if hi_v - dh >= regen_soc:
                    best_hi = max(best_hi, hi_v - dh)
                if lo_v - dh <= soc_max:
                    best_lo = min(best_lo, max(regen_soc, lo_v - dh))
        lo_v = max(soc_min, best_lo)
        hi_v = min(soc_max, best_hi)
        low[t] = lo_v
        high[t] = hi_v
