"""The exact band of SoC from which the rest of the cycle can be driven (the boundary-line idea of the DP
literature).

Without this band, linear interpolation against an infeasible grid point makes infeasibility creep one grid
cell per step whenever every control discharges. Next states outside it cost ``BIG_EUR`` exactly, and grid
points outside it take the nearest admissible value.
"""

from __future__ import annotations

import numpy as np

from fleetsim.powertrain.series_hybrid.dp.compiled import kernels
from fleetsim.powertrain.series_hybrid.dp.settings import N_CONTROLS, DPSettings


def _lindley(x: np.ndarray, w_end: float) -> np.ndarray:
    """W_t = max(0, W_{t+1} + x_t), W_T = w_end, in closed form: R_t − min(min_{j≥t} R_j, −w_end), R_t = Σ_{i≥t} x_i
    (R_T = 0)."""
    r = np.concatenate((np.cumsum(x[::-1])[::-1], [0.0]))
    r_min = np.minimum.accumulate(r[::-1])[::-1]
    return r - np.minimum(r_min, -w_end)


def _band_stepwise(
    d_lo: np.ndarray,
    d_hi: np.ndarray,
    feas_lo: np.ndarray,
    feas_hi: np.ndarray,
    low_end: float,
    high_end: float,
    settings: DPSettings,
    regen_soc: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The band stepped exactly, region by region (the reference of ``_kernels.band_kernel``)."""
    n_t = feas_lo.shape[0]
    d_lo_l, d_hi_l = d_lo.tolist(), d_hi.tolist()
    f_lo_l, f_hi_l = feas_lo.tolist(), feas_hi.tolist()
    low = np.empty(n_t + 1)
    high = np.empty(n_t + 1)
    low[n_t], high[n_t] = low_end, high_end
    lo_v, hi_v = low_end, high_end
    for t in range(n_t - 1, -1, -1):
        best_lo, best_hi = np.inf, -np.inf
        for c in range(N_CONTROLS):
            # smallest s with s + d(s) ≥ lo_v and largest s with s + d(s) ≤ hi_v, d by the region of s
            if f_lo_l[t][c]:
                dl = d_lo_l[t][c]
                if lo_v - dl < regen_soc:
                    best_lo = min(best_lo, lo_v - dl)
                if hi_v - dl >= settings.soc_min:
                    best_hi = max(best_hi, min(regen_soc - 1e-12, hi_v - dl))
            if f_hi_l[t][c]:
                dh = d_hi_l[t][c]
                if hi_v - dh >= regen_soc:
                    best_hi = max(best_hi, hi_v - dh)
                if lo_v - dh <= settings.soc_max:
                    best_lo = min(best_lo, max(regen_soc, lo_v - dh))
        lo_v = max(settings.soc_min, best_lo)
        hi_v = min(settings.soc_max, best_hi)
        low[t], high[t] = lo_v, hi_v
    return low, high


def feasible_band(
    d_lo: np.ndarray,
    d_hi: np.ndarray,
    feas_lo: np.ndarray,
    feas_hi: np.ndarray,
    low_end: float,
    high_end: float,
    settings: DPSettings,
    backend: str = "numpy",
) -> tuple[np.ndarray, np.ndarray] | None:
    """The exact band [low(t), high(t)] of SoC from which the rest of the cycle can be driven (T + 1 values).

    low(t) = max(soc_min, low(t + 1) − max_c ΔSoC_c(t)) over the feasible controls, high(t) likewise with the
    smallest ΔSoC, ΔSoC and feasibility taken in the regeneration region of the state.

    ``backend`` "numba" runs the region-by-region recursion (needed when an edge crosses the regeneration
    limit) as a compiled loop; the closed form is numpy for both.

    Parameters
    ----------
    d_lo, d_hi
        (T, 8) ΔSoC of every step and control below / at or above the regeneration limit [-].
    feas_lo, feas_hi
        (T, 8) feasibility in the two regions.
    low_end, high_end
        The admissible window of the final SoC [-].

    Returns
    -------
    (low, high) or None
        ``None`` if the band is empty at some step.
    """
    n_t = feas_lo.shape[0]
    if not (feas_lo | feas_hi).any(axis=1).all():
        return None
    regen_soc = settings.soc_regen_max - 1e-12
    with np.errstate(invalid="ignore"):
        d_max = np.where(feas_lo, d_lo, -np.inf).max(axis=1)
        d_min = np.where(feas_hi, d_hi, np.inf).min(axis=1)
    low = high = None
    if np.isfinite(d_max).all():
        low = settings.soc_min + _lindley(-d_max, low_end - settings.soc_min)
    if np.isfinite(d_min).all():
        high = settings.soc_max - _lindley(d_min, settings.soc_max - high_end)
    # an edge on the other side of the regeneration limit (e.g. a charge-sustaining window below 0.85): step
    # exactly, region by region
    stepwise = low is None or high is None or (low >= regen_soc).any() or (high < regen_soc).any()
    if stepwise and backend == "numba":  # the same recursion as _band_stepwise, compiled
        low = np.empty(n_t + 1)
        high = np.empty(n_t + 1)
        asc = np.ascontiguousarray
        kernels().band_kernel(
            asc(d_lo, float), asc(d_hi, float), asc(feas_lo, bool), asc(feas_hi, bool), float(low_end),
            float(high_end), float(settings.soc_min), float(settings.soc_max), float(regen_soc), low, high,
        )  # fmt: skip
    elif stepwise:
        low, high = _band_stepwise(d_lo, d_hi, feas_lo, feas_hi, low_end, high_end, settings, regen_soc)
    if (low > high + 1e-12).any():
        return None
    return low, high
