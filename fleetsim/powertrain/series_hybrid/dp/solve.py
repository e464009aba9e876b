"""One DP solution of a cycle: validate, build the stage costs and the feasible band, recurse backward (Eq. 16),
simulate forward, summarise (PE2024 §3.2.1, Eq. 15–16)."""

from __future__ import annotations

from typing import Any

import numpy as np

from fleetsim.powertrain.series_hybrid.dp.backward import BackwardProblem, backward_numba, backward_numpy
from fleetsim.powertrain.series_hybrid.dp.band import feasible_band
from fleetsim.powertrain.series_hybrid.dp.forward import forward_numba, forward_numpy
from fleetsim.powertrain.series_hybrid.dp.settings import (
    BACKENDS,
    BIG_EUR,
    INFEASIBLE_ABOVE_EUR,
    N_CONTROLS,
    DPPrices,
    DPSettings,
    dp_prices,
    dp_settings,
    param_value,
    soc_grid,
)
from fleetsim.powertrain.series_hybrid.dp.stage import StageCosts, outcome_arrays, stage_costs, transition_fuel_g
from fleetsim.powertrain.series_hybrid.dp.summary import DPResult, infeasible_result, summarise


def _terminal_window(
    settings: DPSettings,
    soc_initial: float,
    soc_step: float,
    battery_kwh: float,
    charge_sustaining: bool,
    terminal_soc_tol: float | None,
    terminal_penalty_eur_per_kwh: float | None,
) -> tuple[float, float, float]:
    """The admissible final SoC window [-] and the soft terminal price [€ per unit SoC] (0: none)."""
    low_end, high_end = settings.soc_min, settings.soc_max
    terminal_eur_per_soc = 0.0
    if charge_sustaining and terminal_penalty_eur_per_kwh is not None:  # soft: a V-shaped terminal cost
        terminal_eur_per_soc = terminal_penalty_eur_per_kwh * battery_kwh
    elif charge_sustaining:  # hard window around the start SoC
        tol = soc_step if terminal_soc_tol is None else terminal_soc_tol
        low_end = max(settings.soc_min, soc_initial - tol)
        high_end = min(settings.soc_max, soc_initial + tol)
    return low_end, high_end, terminal_eur_per_soc


def _backward_problem(
    stage: StageCosts,
    fuel_pairs_g: np.ndarray,
    prices: DPPrices,
    settings: DPSettings,
    grid: np.ndarray,
    soc_step: float,
    soc_initial: float,
    window: tuple[float, float, float],
    band: tuple[np.ndarray, np.ndarray],
    max_store_mb: float,
) -> BackwardProblem:
    """The arrays of the backward recursion: V_T with the terminal window, the transition costs, the band."""
    n_t, n_s = fuel_pairs_g.shape[0], grid.size
    low_end, high_end, terminal_eur_per_soc = window
    band_low, band_high = band
    value = np.zeros((N_CONTROLS, n_s))
    value += terminal_eur_per_soc * np.abs(grid - soc_initial)[None, :]
    value[:, (grid < low_end - 1e-9) | (grid > high_end + 1e-9)] = BIG_EUR
    # Store the (T, 8, S) stage-plus-future costs W when they fit (the forward pass then interpolates them at
    # the true SoC, and the backward pass needs no argmin); otherwise the (T, 8, S) int8 policy.
    store_values = n_t * n_s * N_CONTROLS * 8 <= max_store_mb * 1e6
    if store_values:
        w_store = np.empty((n_t, N_CONTROLS, n_s))
        policy = np.zeros((0, N_CONTROLS, n_s), dtype=np.int8)
    else:
        w_store = np.zeros((0, N_CONTROLS, n_s))
        policy = np.empty((n_t, N_CONTROLS, n_s), dtype=np.int8)
    # transition + SoC-independent stage cost, (T, 8 previous, 8 next): fuel (Eq. 6 transient, ICE start),
    # Δu² drivability, and cost_lo; row t = 0 has no previous control
    trans = fuel_pairs_g * prices.fuel_eur_per_g
    trans[1:] += stage.drive_eur[None]
    trans += stage.cost_lo_eur[:, None, :]
    # grid indices of the band: first index ≥ low, last index ≤ high
    i_low = np.clip(np.ceil((band_low - settings.soc_min) / soc_step - 1e-9).astype(np.int64), 0, n_s - 1)
    i_high = np.clip(np.floor((band_high - settings.soc_min) / soc_step + 1e-9).astype(np.int64), 0, n_s - 1)
    return BackwardProblem(
        value=value, pad=stage.pad_cells, k_lo=stage.k_lo, f_lo=stage.f_lo, k_hi=stage.k_hi, f_hi=stage.f_hi,
        has_regen=stage.has_regen, hi_region=stage.hi_region, penalty_low=stage.penalty_low_eur,
        regen_extra=stage.cost_hi_eur - stage.cost_lo_eur, d_lo=stage.d_soc_lo, d_hi=stage.d_soc_hi, grid=grid,
        band_low=band_low, band_high=band_high, low_active=band_low > settings.soc_min + 1e-12,
        high_active=band_high < settings.soc_max - 1e-12, i_low=i_low, i_high=i_high, trans=trans,
        store_values=store_values, w_store=w_store, policy=policy,
    )  # fmt: skip


def _first_step(w_first: np.ndarray, problem: BackwardProblem, soc_initial: float) -> tuple[np.ndarray, float]:
    """The policy of step 0 and the DP value at the initial SoC [€].

    At t = 0 the previous control is "none" (no drivability cost) and the ICE is off before the day starts.
    """
    q0 = w_first + problem.trans[0, 0][:, None]
    policy0 = q0.argmin(axis=0)
    value0 = q0.min(axis=0)
    i_low, i_high = problem.i_low, problem.i_high
    if problem.low_active[0]:  # the initial SoC may lie in the band but below its first grid point
        value0[: i_low[0]] = value0[i_low[0]]
    if problem.high_active[0]:
        value0[i_high[0] + 1 :] = value0[i_high[0]]
    return policy0, float(np.interp(soc_initial, problem.grid, value0))


def solve_dp(
    outcomes: Any,
    battery_kwh: float,
    params: Any,
    *,
    soc_step: float = 0.01,
    soc_initial: float | None = None,
    start_fuel_g: float = 0.0,
    charge_sustaining: bool = False,
    terminal_soc_tol: float | None = None,
    dt_s: float | None = None,
    settings: DPSettings | None = None,
    max_store_mb: float = 200.0,
    terminal_penalty_eur_per_kwh: float | None = None,
    backend: str = "numba",
) -> DPResult:
    """Optimal (u1, u2) sequence of one cycle by backward DP, then its forward simulation.

    Cost of a step (PE2024 Eq. 15): fuel_g · c_fuel/ρ + ΔE_bat,chem / η_charge-grid · (c_EE + α WC)
    + β1 Δu1² + β2 Δu2² + penalties, the fuel including Eq. 6's transient term against the previous control
    and the ICE start fuel on an off → on change; recursion Eq. 16. No terminal cost (free final SoC) unless
    ``charge_sustaining``.

    Parameters
    ----------
    outcomes
        ``ControlOutcomes`` with (T, 4, 2) arrays ``fuel_g`` [g], ``battery_chem_kwh`` [kWh, > 0 discharge],
        ``feasible``, ``dissipated_kw`` [kW], ``ice_on``, ``regen_kwh`` [kWh charged by regeneration]
        (optionally ``battery_chem_no_regen_kwh``, ``feasible_no_regen``, ``transition_fuel_g()``, powers).
    battery_kwh
        Battery capacity E_bat [kWh].
    params
        ``SeriesHybridParameters`` (or ``DPPrices``).
    soc_step
        SoC grid step [-], 0.001 … 0.1, dividing the SoC window (0.85).
    soc_initial
        SoC at the start [-]; default ``params.soc_initial`` (PE2024 Table 7: SOC_o = 1), else 1.
    start_fuel_g
        Fuel of one ICE start [g] (``model.ice_start_fuel_g``).
    charge_sustaining
        End SoC = start SoC (SPEC §12.5): the hard terminal constraint |SoC_end − SoC_initial| ≤
        ``terminal_soc_tol`` (default one grid step), or, with ``terminal_penalty_eur_per_kwh``, a terminal
        cost of that price × E_bat × |SoC_end − SoC_initial| (counted in ``penalty_eur``).
    terminal_soc_tol
        Tolerance of the hard charge-sustaining constraint [-].
    dt_s
        Time step [s]; the per-second penalties are multiplied by it. Default ``outcomes.dt_s``, else 1.
    settings
        SoC window and penalties; default from ``params`` (``dp_settings``).
    max_store_mb
        Memory for the stored cost table [MB]; beyond it the forward pass uses the int8 policy of the nearest
        grid point instead of interpolating the costs at the true SoC.
    terminal_penalty_eur_per_kwh
        Price of the end-SoC deviation of the soft charge-sustaining form [€/kWh]. Steep prices make large
        interpolation errors near the end on coarse grids; the hard form is the default.
    backend
        ``"numba"`` (default): the backward recursion and the forward pass as compiled loops
        (``dp/_kernels.py``); ``"numpy"``: the whole-grid numpy formulation, kept as the reference. Both give
        the same numbers (the same floating-point operations in the same order).

    Returns
    -------
    DPResult
        ``feasible`` is False (and costs are ∞) when no admissible control sequence exists.

    Notes
    -----
    Its body is ~45 lines of calls, one per step of the solution; the rest is the docstring of 13 parameters.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r} is not one of {BACKENDS}")
    prices = dp_prices(params)
    settings = dp_settings(params) if settings is None else settings
    if soc_initial is None:
        soc_initial = param_value(params, "soc_initial", default=1.0)
    if dt_s is None:
        dt_s = float(getattr(outcomes, "dt_s", 1.0))
    grid = soc_grid(soc_step, settings)
    n_s = grid.size
    if not (settings.soc_min - 1e-12 <= soc_initial <= settings.soc_max + 1e-12):
        raise ValueError(f"soc_initial {soc_initial!r} outside [{settings.soc_min}, {settings.soc_max}]")
    if battery_kwh <= 0:
        raise ValueError(f"battery_kwh must be > 0, got {battery_kwh!r}")
    arr = outcome_arrays(outcomes)
    fuel_pairs = transition_fuel_g(outcomes, arr, start_fuel_g)  # (T, 8, 8)
    stage = stage_costs(arr, battery_kwh, grid, soc_step, dt_s, prices, settings)
    window = _terminal_window(settings, soc_initial, soc_step, battery_kwh, charge_sustaining, terminal_soc_tol,
                              terminal_penalty_eur_per_kwh)  # fmt: skip
    feas, feas_hi = arr["feasible"], arr["feasible_hi"]
    band = feasible_band(stage.d_soc_lo, stage.d_soc_hi, feas, feas_hi, window[0], window[1], settings, backend)
    if band is None or not (band[0][0] - 1e-9 <= soc_initial <= band[1][0] + 1e-9):
        return infeasible_result(soc_step, n_s)
    problem = _backward_problem(stage, fuel_pairs, prices, settings, grid, soc_step, soc_initial, window, band,
                                max_store_mb)  # fmt: skip
    w = backward_numba(problem) if backend == "numba" else backward_numpy(problem)  # W of step 0, (8, S)
    policy0, cost_to_go = _first_step(w, problem, soc_initial)
    if cost_to_go > INFEASIBLE_ABOVE_EUR:
        return infeasible_result(soc_step, n_s)
    forward = forward_numba if backend == "numba" else forward_numpy
    try:
        controls, soc, corrections = forward(
            problem.policy, policy0, problem.w_store, problem.trans, grid, soc_initial, stage.d_soc_lo,
            stage.d_soc_hi, feas, feas_hi, stage.cost_lo_eur, stage.cost_hi_eur, stage.penalty_low_eur,
            problem.band_low, problem.band_high, settings,
        )  # fmt: skip
    except ArithmeticError:
        return infeasible_result(soc_step, n_s)
    return summarise(
        outcomes, arr, fuel_pairs, controls, soc, corrections, cost_to_go, prices, settings, dt_s,
        soc_step, n_s, window[2] * abs(soc[-1] - soc_initial),
    )  # fmt: skip
