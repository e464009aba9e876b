"""The forward simulation of the optimal policy from the true (off-grid) SoC, numpy reference and compiled.

With the stored costs ``w_store`` the control minimises, at the true SoC, the linear interpolation of the
stage-plus-future cost plus the transition cost from the previous control (the DP decision itself, exact on the
grid); otherwise it is the stored int8 policy of the nearest grid point. ``_kernels.forward_kernel`` does the
same floating-point operations in the same order.
"""

from __future__ import annotations

import numpy as np

from fleetsim.powertrain.series_hybrid.dp.compiled import kernels
from fleetsim.powertrain.series_hybrid.dp.settings import N_CONTROLS, DPSettings


def _best_admissible(
    stage_eur: np.ndarray, d_soc: np.ndarray, ok: np.ndarray, s: float, lo_edge: float, hi_edge: float, t: int
) -> tuple[int, float]:
    """The admissible control of least ``stage_eur`` at the true SoC ``s`` and its next SoC (first on ties).

    Raises
    ------
    ArithmeticError
        If no control is admissible.
    """
    d, ok_l = d_soc.tolist(), ok.tolist()
    admissible = [cc for cc in range(N_CONTROLS) if ok_l[cc] and lo_edge <= s + d[cc] <= hi_edge]
    if not admissible:
        raise ArithmeticError(f"no admissible control at step {t}, SoC {s:.4f}")
    c = min(admissible, key=lambda cc: stage_eur[cc])
    return c, s + d[c]


def forward_numpy(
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
    penalty_low: np.ndarray,
    band_low: np.ndarray,
    band_high: np.ndarray,
    settings: DPSettings,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Simulate the optimal policy from the true (off-grid) SoC.

    With the stored costs ``w_store`` the control minimises, at the true SoC, the linear interpolation of the
    stage-plus-future cost plus the transition cost from the previous control (the DP decision itself, exact
    on the grid); otherwise it is the stored policy of the nearest grid point.

    If that control is not admissible at the true SoC (infeasible, or leaving the feasible band), the best
    admissible one is taken instead (by the same interpolated cost; by the immediate cost in policy mode) and
    counted as a correction. This happens within one grid cell of the band edges, where the backward pass
    uses the nearest admissible grid value.

    Raises
    ------
    ArithmeticError
        If no control is admissible (cannot happen inside the band, kept as a guard).

    Why one function of ~85 lines: 16 arguments and the docstring take half; the loop body mirrors
    ``_kernels.forward_kernel`` statement by statement so that the two can be read side by side.
    """
    n_t = feas_lo.shape[0]
    h = grid[1] - grid[0]
    s0 = grid[0]
    n_s = grid.size
    regen_soc = settings.soc_regen_max - 1e-12
    lows = (band_low - 1e-9).tolist()
    highs = (band_high + 1e-9).tolist()
    controls = np.empty(n_t, dtype=np.int64)
    soc = np.empty(n_t + 1)
    soc[0] = s = float(soc_initial)
    prev = 0
    corrections = 0
    use_values = w_store.shape[0] == n_t
    grid_l = grid.tolist()
    inv_h = 1.0 / h
    soc_min, soc_max = settings.soc_min, settings.soc_max
    for t in range(n_t):
        if use_values:
            x = (s - s0) * inv_h
            i = min(int(x), n_s - 2)
            fr = x - i
            if grid_l[i] < lows[t]:  # nearest admissible grid value, as in the backward pass
                fr = 1.0
            elif grid_l[i + 1] > highs[t]:
                fr = 0.0
            # two products and a sum, not a BLAS dot (which may fuse them): the compiled path does the same
            tot = w_store[t, :, i] * (1.0 - fr) + w_store[t, :, i + 1] * fr
            tot += trans[t, prev]
            c = int(tot.argmin())
        else:
            i = min(max(int(round((s - s0) * inv_h)), 0), n_s - 1)
            c = int(policy0[i]) if t == 0 else int(policy[t, prev, i])
        hi = s >= regen_soc
        d_arr, ok_arr = (d_hi, feas_hi) if hi else (d_lo, feas_lo)
        lo_e, hi_e = lows[t + 1], highs[t + 1]
        nxt = s + d_arr.item(t, c)
        if not (ok_arr.item(t, c) and lo_e <= nxt <= hi_e):
            corrections += 1
            if use_values:  # the DP's own ranking, restricted to what is admissible at the true SoC
                stage = tot
            else:  # the immediate cost
                stage = (cost_hi[t] if hi else cost_lo[t]) - cost_lo[t] + trans[t, prev]
                if s < settings.soc_electric_min:
                    stage = stage + penalty_low[:, 0]
            c, nxt = _best_admissible(stage, d_arr[t], ok_arr[t], s, lo_e, hi_e, t)
        s = min(max(nxt, soc_min), soc_max)
        soc[t + 1] = s
        controls[t] = c
        prev = c
    return controls, soc, corrections


def forward_numba(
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
    penalty_low: np.ndarray,
    band_low: np.ndarray,
    band_high: np.ndarray,
    settings: DPSettings,
) -> tuple[np.ndarray, np.ndarray, int]:
    """:func:`forward_numpy` in one compiled call (``_kernels.forward_kernel``); same arguments and results.

    Raises
    ------
    ArithmeticError
        If no control is admissible at some step (a guard, as in :func:`forward_numpy`).
    """
    n_t = feas_lo.shape[0]
    controls = np.empty(n_t, dtype=np.int64)
    soc = np.empty(n_t + 1)
    c = np.ascontiguousarray
    corrections, failed = kernels().forward_kernel(
        c(policy, np.int8), c(policy0, np.int64), c(w_store, float), c(trans, float), c(grid, float),
        float(soc_initial), c(d_lo, float), c(d_hi, float), c(feas_lo, bool), c(feas_hi, bool), c(cost_lo, float),
        c(cost_hi, float), c(penalty_low[:, 0], float), c(band_low, float), c(band_high, float),
        float(settings.soc_regen_max), float(settings.soc_electric_min), float(settings.soc_min),
        float(settings.soc_max), controls, soc,
    )  # fmt: skip
    if failed >= 0:
        raise ArithmeticError(f"no admissible control at step {failed}, SoC {soc[failed]:.4f}")
    return controls, soc, int(corrections)
