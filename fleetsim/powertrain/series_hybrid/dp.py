"""Dynamic-programming energy management of the series-hybrid tractor (PE2024 §3.2.1, Eq. 15–16).

The controls are u1 ∈ {1, 2, 3, 4} (powertrain status) × u2 ∈ {road, work} (gear): 8 controls, indexed
``c = 2 (u1 − 1) + gear`` with gear 0 = road, 1 = work. The state is the battery state of charge on a uniform
grid in [0.15, 1], augmented by the previous control so that the drivability terms β1 Δu1² + β2 Δu2² and the
ICE start fuel are exact.

Speed: the SoC change of a control does not depend on the SoC (``ControlOutcomes`` are SoC-independent), so
on a uniform grid the linear interpolation of the value function at ``s + ΔSoC`` is a fixed two-point stencil
per (time step, control): an integer shift ``k`` and a weight ``f``. One backward step is then one gather of
both stencil points from a padded value array, a handful of (8, S) array operations and one (8, 8, S) add and
minimum — no Python loop over the grid. The only SoC-dependent pieces (regeneration blocked at SoC ≥ 0.85,
the all-electric penalty below SoC 0.5) split the grid into fixed regions.

That numpy formulation (``backend="numpy"``, the reference) still pays ≈ 10 numpy calls of interpreter
overhead per 1-s step. The default ``backend="numba"`` runs the whole backward recursion, the forward pass
and the region-by-region band recursion as three compiled loops (``_dp_kernels``) that do the same
floating-point operations in the same order, so both backends give identical costs and trajectories.

Feasibility: infinite penalties are carried as a large finite number ``_BIG`` (interpolation never forms
``0 · ∞``). The exact band of SoC from which the rest of the cycle is feasible is computed first
(:func:`_feasible_band`); next states outside it cost ``_BIG`` exactly, and grid points outside it take the
nearest admissible value, so infeasibility does not creep into the grid by interpolation. A DP value above
``_INFEASIBLE_ABOVE`` at the initial SoC means no admissible sequence.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

#: Control order: index c ↔ (u1, u2).
U1_VALUES: tuple[int, ...] = (1, 2, 3, 4)
U2_VALUES: tuple[str, ...] = ("road", "work")
N_CONTROLS: int = len(U1_VALUES) * len(U2_VALUES)
CONTROL_U1: np.ndarray = np.repeat(np.array(U1_VALUES), len(U2_VALUES))  # (8,) u1 of control c
CONTROL_GEAR: np.ndarray = np.tile(np.arange(len(U2_VALUES)), len(U1_VALUES))  # (8,) 0 road, 1 work

_BIG: float = 1e20
_INFEASIBLE_ABOVE: float = 1e10
_SNAP: float = 1e-9  # a shift within this many grid steps of an integer is that integer (rounding noise)
#: Implementations of the backward and forward passes (``solve_dp(backend=...)``).
BACKENDS: tuple[str, ...] = ("numba", "numpy")


@dataclass(frozen=True)
class DPSettings:
    """The SoC window and the penalties of PE2024 §3.2.1 (defaults as SPEC §12.2).

    Parameters
    ----------
    soc_min, soc_max
        Admissible SoC window [-]; outside it the cost is infinite.
    soc_electric_min
        Below this SoC, all-electric operation (u1 = 1) is penalised [-].
    penalty_electric_low_soc_eur_per_s
        That penalty [€/s] (PE2024: P = 0.01 per 1-s step).
    soc_regen_max
        Regenerative braking charges the battery only below this SoC [-]; above it the brakes dissipate it.
    penalty_dissipation_eur_per_s
        Penalty when the 2C charge limit makes the ICE power be dissipated (u1 ≠ 1) [€/s] (PE2024: P = 100
        per 1-s step, a flat amount whatever the dissipated power).
    """

    soc_min: float = 0.15
    soc_max: float = 1.0
    soc_electric_min: float = 0.5
    penalty_electric_low_soc_eur_per_s: float = 0.01
    soc_regen_max: float = 0.85
    penalty_dissipation_eur_per_s: float = 100.0


@dataclass(frozen=True)
class DPPrices:
    """Prices of the control cost function (PE2024 Eq. 15).

    Parameters
    ----------
    fuel_eur_per_g
        Fuel price per gram, c_fuel / (1000 ρ) [€/g].
    battery_eur_per_kwh
        Value of one kWh of chemical battery energy: the grid energy needed to put it back, priced with its
        emissions, (c_EE + α WC) / η_charge-grid [€/kWh].
    beta1_eur, beta2_eur
        Drivability coefficients of Δu1² and Δu2² [€].
    eta_charge_grid
        Grid-charging efficiency [-] (to report grid energy).
    fuel_density_kg_per_l
        Diesel density [kg/L] (to report fuel in litres).
    """

    fuel_eur_per_g: float
    battery_eur_per_kwh: float
    beta1_eur: float
    beta2_eur: float
    eta_charge_grid: float
    fuel_density_kg_per_l: float


def _param(params: Any, *names: str, default: float | None = None) -> float:
    """The first attribute (or mapping key) of ``params`` among ``names``."""
    for name in names:
        if isinstance(params, dict) and name in params:
            return float(params[name])
        if hasattr(params, name):
            return float(getattr(params, name))
    if default is not None:
        return float(default)
    raise AttributeError(f"parameters have none of {names}")


def dp_prices(params: Any) -> DPPrices:
    """The DP prices from a ``SeriesHybridParameters`` (or a mapping with the same names).

    Eq. 15: the battery term is ΔSoC · E_bat / η_charge-grid · (c_EE + α WC) with α in g CO₂/kWh and WC in
    €/t CO₂, so α WC is converted with 1e-6 t/g.
    """
    if isinstance(params, DPPrices):
        return params
    c_fuel = _param(params, "fuel_cost_eur_per_l")
    c_ee = _param(params, "electricity_cost_eur_per_kwh")
    alpha = _param(params, "grid_emission_factor_g_per_kwh")
    wc = _param(params, "white_certificate_cost_eur_per_t")
    eta = _param(params, "grid_charge_efficiency")
    rho = _param(params, "diesel_density_kg_per_l")
    return DPPrices(
        fuel_eur_per_g=c_fuel / (1000.0 * rho),
        battery_eur_per_kwh=(c_ee + alpha * 1e-6 * wc) / eta,
        beta1_eur=_param(params, "drivability_beta1_eur"),
        beta2_eur=_param(params, "drivability_beta2_eur"),
        eta_charge_grid=eta,
        fuel_density_kg_per_l=rho,
    )


def soc_grid(soc_step: float, settings: DPSettings = DPSettings()) -> np.ndarray:
    """The uniform SoC grid [-] from ``soc_min`` to ``soc_max`` with step ``soc_step``.

    Raises
    ------
    ValueError
        If the step is outside [0.001, 0.1] or does not divide the window (0.85 for the defaults).
    """
    span = settings.soc_max - settings.soc_min
    if not (0.001 - 1e-12 <= soc_step <= 0.1 + 1e-12):
        raise ValueError(f"soc_step {soc_step!r} outside [0.001, 0.1]")
    n = span / soc_step
    if abs(n - round(n)) > 1e-6:
        raise ValueError(f"soc_step {soc_step!r} does not divide the SoC window {span:g}")
    grid = settings.soc_min + soc_step * np.arange(round(n) + 1)
    grid[-1] = settings.soc_max
    return grid


@dataclass(frozen=True)
class DPResult:
    """The optimal control of one cycle (PE2024 Eq. 15–16) and its forward simulation.

    Arrays are per time step (length T) except ``soc`` (T + 1: start of every step and the end).
    Costs are for the whole cycle [€]; ``j_control_eur`` is the sum of the four parts of the forward
    simulation, ``cost_to_go_eur`` the DP value at the initial SoC (equal to it when the trajectory stays on
    the grid; otherwise they differ by the interpolation error).
    """

    feasible: bool
    j_control_eur: float
    cost_to_go_eur: float
    fuel_eur: float
    electricity_eur: float
    drivability_eur: float
    penalty_eur: float
    u1: np.ndarray
    u2: np.ndarray  # gear index: 0 road, 1 work
    soc: np.ndarray
    fuel_g: np.ndarray  # including the ICE start fuel
    battery_kwh: np.ndarray  # chemical battery energy out (> 0 discharge) [kWh]
    powers_kw: dict[str, np.ndarray]
    fuel_l: float
    grid_kwh: float  # grid energy to restore the start SoC, ΔSoC E_bat / η (< 0 if it ended higher)
    ice_starts: int
    forward_corrections: int  # steps where the nearest-grid policy was not admissible at the true SoC
    soc_step: float
    n_soc: int

    @property
    def u2_names(self) -> np.ndarray:
        """The gear of every step as "road" / "work"."""
        return np.asarray(U2_VALUES, dtype=object)[self.u2]


def _outcome_arrays(outcomes: Any) -> dict[str, np.ndarray]:
    """Flatten the (T, 4, 2) outcome arrays to (T, 8) in control order; non-finite entries are infeasible.

    ``*_hi`` are the quantities at SoC ≥ the regeneration limit (regenerated power to the brakes): from
    ``battery_chem_no_regen_kwh`` / ``feasible_no_regen`` when the outcomes carry them, else
    ``battery_chem_kwh + regen_kwh`` with the same feasibility.
    """
    feas = np.asarray(outcomes.feasible, dtype=bool)
    if feas.ndim != 3 or feas.shape[1:] != (len(U1_VALUES), len(U2_VALUES)):
        raise ValueError(f"ControlOutcomes arrays must be (T, 4, 2), got {feas.shape}")
    t = feas.shape[0]

    def flat(name: str, dtype: Any = float) -> np.ndarray:
        return np.asarray(getattr(outcomes, name), dtype=dtype).reshape(t, N_CONTROLS)

    chem = flat("battery_chem_kwh")
    if getattr(outcomes, "battery_chem_no_regen_kwh", None) is not None:
        chem_hi = flat("battery_chem_no_regen_kwh")
    else:
        chem_hi = chem + flat("regen_kwh")
    feas_hi = flat("feasible_no_regen", bool) if getattr(outcomes, "feasible_no_regen", None) is not None else None
    feas_lo = feas.reshape(t, N_CONTROLS).copy()
    feas_hi = feas_lo.copy() if feas_hi is None else feas_hi.copy()
    fuel = flat("fuel_g")
    diss = flat("dissipated_kw")
    common_ok = np.isfinite(fuel) & np.isfinite(diss)
    feas_lo &= common_ok & np.isfinite(chem)
    feas_hi &= common_ok & np.isfinite(chem_hi)
    either = feas_lo | feas_hi
    return {
        "feasible": feas_lo,
        "feasible_hi": feas_hi,
        "battery_chem_kwh": np.where(feas_lo, chem, 0.0),
        "battery_chem_hi_kwh": np.where(feas_hi, chem_hi, 0.0),
        "fuel_g": np.where(either, fuel, 0.0),
        "dissipated_kw": np.where(either, diss, 0.0),
        "ice_on": flat("ice_on", bool),
    }


def _transition_fuel_g(outcomes: Any, arr: dict[str, np.ndarray], start_fuel_g: float) -> np.ndarray:
    """Fuel of every step for every (previous, current) control pair [g], (T, 8, 8), start fuel included.

    Uses the model's exact Eq. 6 transient term (``ControlOutcomes.transition_fuel_g``) when available; else
    the per-control fuel plus the start fuel. Row t = 0 is the day's first step: the ICE was off and the
    transient term is the outcome's own (``fuel_g``), whatever the "previous" index.
    """
    n_t = arr["fuel_g"].shape[0]
    on = arr["ice_on"]
    method = getattr(outcomes, "transition_fuel_g", None)
    if callable(method):
        fuel = np.array(method(start_fuel_g), dtype=float).reshape(n_t, N_CONTROLS, N_CONTROLS)
        either = (arr["feasible"] | arr["feasible_hi"])[:, None, :]
        fuel = np.where(either & np.isfinite(fuel), fuel, 0.0)
    else:
        starts = np.zeros((n_t, N_CONTROLS, N_CONTROLS), dtype=bool)
        starts[1:] = (~on[:-1])[:, :, None] & on[1:, None, :]
        fuel = arr["fuel_g"][:, None, :] + start_fuel_g * starts
    fuel[0] = arr["fuel_g"][0][None, :] + start_fuel_g * on[0][None, :]
    return fuel


def dp_settings(params: Any) -> DPSettings:
    """The DP settings from a ``SeriesHybridParameters`` (the SPEC defaults for what it does not carry)."""
    d = DPSettings()
    return DPSettings(
        soc_min=_param(params, "soc_min", default=d.soc_min),
        soc_max=_param(params, "soc_max", default=d.soc_max),
        soc_electric_min=_param(params, "soc_electric_min", default=d.soc_electric_min),
        penalty_electric_low_soc_eur_per_s=_param(
            params, "penalty_electric_low_soc_eur", default=d.penalty_electric_low_soc_eur_per_s
        ),
        soc_regen_max=_param(params, "soc_regen_max", default=d.soc_regen_max),
        penalty_dissipation_eur_per_s=_param(
            params, "penalty_dissipation_eur", default=d.penalty_dissipation_eur_per_s
        ),
    )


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
        (``_dp_kernels``); ``"numpy"``: the whole-grid numpy formulation, kept as the reference. Both give
        the same numbers (the same floating-point operations in the same order).

    Returns
    -------
    DPResult
        ``feasible`` is False (and costs are ∞) when no admissible control sequence exists.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r} is not one of {BACKENDS}")
    prices = dp_prices(params)
    settings = dp_settings(params) if settings is None else settings
    if soc_initial is None:
        soc_initial = _param(params, "soc_initial", default=1.0)
    if dt_s is None:
        dt_s = float(getattr(outcomes, "dt_s", 1.0))
    grid = soc_grid(soc_step, settings)
    n_s = grid.size
    if not (settings.soc_min - 1e-12 <= soc_initial <= settings.soc_max + 1e-12):
        raise ValueError(f"soc_initial {soc_initial!r} outside [{settings.soc_min}, {settings.soc_max}]")
    if battery_kwh <= 0:
        raise ValueError(f"battery_kwh must be > 0, got {battery_kwh!r}")
    arr = _outcome_arrays(outcomes)
    feas, feas_hi = arr["feasible"], arr["feasible_hi"]
    n_t = feas.shape[0]
    fuel_pairs = _transition_fuel_g(outcomes, arr, start_fuel_g)  # (T, 8, 8)

    # --- SoC-independent stage costs, (T, 8), below / at-or-above the regeneration limit (fuel is in trans) ---
    chem_lo = arr["battery_chem_kwh"]
    chem_hi = arr["battery_chem_hi_kwh"]
    has_regen = ((chem_hi != chem_lo) | (feas_hi != feas)).any(axis=1)  # (T,)
    dissipation = (arr["dissipated_kw"] > 1e-9) & (CONTROL_U1 != 1)[None, :]
    base_cost = dissipation * settings.penalty_dissipation_eur_per_s * dt_s
    cost_lo = base_cost + chem_lo * prices.battery_eur_per_kwh + np.where(feas, 0.0, _BIG)
    cost_hi = base_cost + chem_hi * prices.battery_eur_per_kwh + np.where(feas_hi, 0.0, _BIG)

    # --- the interpolation stencil: next SoC = s + z·h, z = k + f, 0 ≤ f < 1 ---
    def stencil(chem: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        z = -chem / battery_kwh / soc_step
        r = np.round(z)
        z = np.where(np.abs(z - r) < _SNAP, r, z)
        k = np.floor(z)
        f = z - k
        k = np.clip(k, -(n_s + 1), n_s + 1).astype(np.int64)
        return k, f

    k_lo, f_lo = stencil(chem_lo)
    k_hi, f_hi = stencil(chem_hi)
    pad = int(max(np.abs(k_lo).max(initial=0), np.abs(k_hi).max(initial=0))) + 2

    hi_region = grid >= settings.soc_regen_max - 1e-12  # (S,)
    penalty_low = np.zeros((N_CONTROLS, n_s))
    penalty_low[np.ix_(CONTROL_U1 == 1, grid < settings.soc_electric_min - 1e-12)] = (
        settings.penalty_electric_low_soc_eur_per_s * dt_s
    )

    # --- transition costs between the previous control p and the control c, (8, 8) + ICE start ---
    du1 = CONTROL_U1[:, None] - CONTROL_U1[None, :]
    du2 = CONTROL_GEAR[:, None] - CONTROL_GEAR[None, :]
    drive = prices.beta1_eur * du1**2 + prices.beta2_eur * du2**2

    # --- terminal window and the exact feasible SoC band [low(t), high(t)] (boundary-line idea) ---
    low_end, high_end = settings.soc_min, settings.soc_max
    terminal_eur_per_soc = 0.0
    if charge_sustaining and terminal_penalty_eur_per_kwh is not None:  # soft: a V-shaped terminal cost
        terminal_eur_per_soc = terminal_penalty_eur_per_kwh * battery_kwh
    elif charge_sustaining:  # hard window around the start SoC
        tol = soc_step if terminal_soc_tol is None else terminal_soc_tol
        low_end = max(settings.soc_min, soc_initial - tol)
        high_end = min(settings.soc_max, soc_initial + tol)
    band = _feasible_band(-chem_lo / battery_kwh, -chem_hi / battery_kwh, feas, feas_hi, low_end, high_end, settings,
                          backend)  # fmt: skip
    empty = np.zeros(0)
    infeasible = DPResult(
        feasible=False, j_control_eur=np.inf, cost_to_go_eur=np.inf, fuel_eur=np.inf,
        electricity_eur=np.inf, drivability_eur=np.inf, penalty_eur=np.inf,
        u1=empty.astype(int), u2=empty.astype(int), soc=empty, fuel_g=empty, battery_kwh=empty,
        powers_kw={}, fuel_l=np.inf, grid_kwh=np.inf, ice_starts=0, forward_corrections=0,
        soc_step=soc_step, n_soc=n_s,
    )  # fmt: skip
    if band is None or not (band[0][0] - 1e-9 <= soc_initial <= band[1][0] + 1e-9):
        return infeasible
    band_low, band_high = band
    value = np.zeros((N_CONTROLS, n_s))
    value += terminal_eur_per_soc * np.abs(grid - soc_initial)[None, :]
    value[:, (grid < low_end - 1e-9) | (grid > high_end + 1e-9)] = _BIG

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
    trans = fuel_pairs * prices.fuel_eur_per_g
    trans[1:] += drive[None]
    trans += cost_lo[:, None, :]
    regen_extra = cost_hi - cost_lo  # (T, 8) added in the region SoC ≥ soc_regen_max

    # grid indices of the band: first index ≥ low, last index ≤ high
    i_low = np.clip(np.ceil((band_low - settings.soc_min) / soc_step - 1e-9).astype(np.int64), 0, n_s - 1)
    i_high = np.clip(np.floor((band_high - settings.soc_min) / soc_step + 1e-9).astype(np.int64), 0, n_s - 1)
    d_lo = -chem_lo / battery_kwh
    d_hi = -chem_hi / battery_kwh
    problem = _BackwardProblem(
        value=value, pad=pad, k_lo=k_lo, f_lo=f_lo, k_hi=k_hi, f_hi=f_hi, has_regen=has_regen,
        hi_region=hi_region, penalty_low=penalty_low, regen_extra=regen_extra, d_lo=d_lo, d_hi=d_hi, grid=grid,
        band_low=band_low, band_high=band_high, low_active=band_low > settings.soc_min + 1e-12,
        high_active=band_high < settings.soc_max - 1e-12, i_low=i_low, i_high=i_high, trans=trans,
        store_values=store_values, w_store=w_store, policy=policy,
    )  # fmt: skip
    w = _backward_numba(problem) if backend == "numba" else _backward_numpy(problem)  # W of step 0, (8, S)

    # t = 0: the previous control is "none" (no drivability cost), the ICE is off before the day starts
    q0 = w + trans[0, 0][:, None]
    policy0 = q0.argmin(axis=0)
    value0 = q0.min(axis=0)
    if problem.low_active[0]:  # the initial SoC may lie in the band but below its first grid point
        value0[: i_low[0]] = value0[i_low[0]]
    if problem.high_active[0]:
        value0[i_high[0] + 1 :] = value0[i_high[0]]
    cost_to_go = float(np.interp(soc_initial, grid, value0))

    if cost_to_go > _INFEASIBLE_ABOVE:
        return infeasible

    forward = _forward_numba if backend == "numba" else _forward
    try:
        controls, soc, corrections = forward(
            policy, policy0, w_store, trans, grid, soc_initial, d_lo, d_hi, feas, feas_hi, cost_lo,
            cost_hi, penalty_low, band_low, band_high, settings,
        )  # fmt: skip
    except ArithmeticError:
        return infeasible
    return _summarise(
        outcomes, arr, fuel_pairs, controls, soc, corrections, cost_to_go, prices, settings, dt_s,
        soc_step, n_s, terminal_eur_per_soc * abs(soc[-1] - soc_initial),
    )  # fmt: skip


@dataclass(frozen=True)
class _BackwardProblem:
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


def _backward_numpy(b: _BackwardProblem) -> np.ndarray:
    """The backward recursion (Eq. 16) with whole-grid numpy operations per step: the reference path.

    Fills ``b.w_store`` or ``b.policy`` and returns W of step 0, (8, S) [€]. One step: one gather of both
    stencil points from a padded value array, a few (8, S) operations, one (8, 8, S) add and a minimum over
    the control.
    """
    n_t, n_s = b.trans.shape[0], b.grid.size
    pad = b.pad
    width = n_s + 2 * pad
    base_idx = (np.arange(N_CONTROLS)[:, None] * width + pad + np.arange(n_s)[None, :]).astype(np.int64)
    padded = np.full(N_CONTROLS * width, _BIG)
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
            w[(nxt < band_low[t + 1] - 1e-9) | (nxt > band_high[t + 1] + 1e-9)] = _BIG
        if t == 0:
            break
        np.add(w, trans_col[t], out=q)
        if not store_values:
            policy[t] = q.argmin(axis=1)
        np.minimum.reduce(q, axis=1, out=interior)
    return w


def _kernels() -> Any:
    """The compiled kernels (imported on first use: numba's import and the cache load cost ≈ 0.5 s once)."""
    from fleetsim.powertrain.series_hybrid import _dp_kernels

    return _dp_kernels


def _backward_numba(b: _BackwardProblem) -> np.ndarray:
    """The backward recursion in one compiled call (``_dp_kernels.backward_kernel``); same numbers as numpy."""
    n_s = b.grid.size
    padded = np.full((N_CONTROLS, n_s + 2 * b.pad), _BIG)
    padded[:, b.pad : b.pad + n_s] = b.value
    w_first = np.empty((N_CONTROLS, n_s))
    c = np.ascontiguousarray
    _kernels().backward_kernel(
        padded, int(b.pad), c(b.k_lo, np.int64), c(b.f_lo, float), c(b.k_hi, np.int64), c(b.f_hi, float),
        c(b.has_regen, bool), c(b.hi_region, bool), c(b.penalty_low, float), c(b.regen_extra, float),
        c(b.d_lo, float), c(b.d_hi, float), c(b.grid, float), c(b.band_low, float), c(b.band_high, float),
        c(b.low_active, bool), c(b.high_active, bool), c(b.i_low, np.int64), c(b.i_high, np.int64),
        c(b.trans, float), float(_BIG), bool(b.store_values), b.w_store, b.policy, w_first,
    )  # fmt: skip
    return w_first


def _feasible_band(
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
    smallest ΔSoC, ΔSoC and feasibility taken in the regeneration region of the state. Without this band,
    linear interpolation against an infeasible grid point makes infeasibility creep one grid cell per step
    whenever every control discharges (the reason for the boundary-line method of the DP literature).

    ``backend`` "numba" runs the region-by-region recursion (needed when an edge crosses the regeneration
    limit) as a compiled loop; the closed form is numpy for both.

    Returns
    -------
    (low, high) or None
        ``None`` if the band is empty at some step.
    """
    n_t = feas_lo.shape[0]
    if not (feas_lo | feas_hi).any(axis=1).all():
        return None

    def lindley(x: np.ndarray, w_end: float) -> np.ndarray:
        # W_t = max(0, W_{t+1} + x_t), W_T = w_end, in closed form: R_t − min(min_{j≥t} R_j, −w_end),
        # R_t = Σ_{i≥t} x_i (R_T = 0)
        r = np.concatenate((np.cumsum(x[::-1])[::-1], [0.0]))
        r_min = np.minimum.accumulate(r[::-1])[::-1]
        return r - np.minimum(r_min, -w_end)

    regen_soc = settings.soc_regen_max - 1e-12
    with np.errstate(invalid="ignore"):
        d_max = np.where(feas_lo, d_lo, -np.inf).max(axis=1)
        d_min = np.where(feas_hi, d_hi, np.inf).min(axis=1)
    low = high = None
    if np.isfinite(d_max).all():
        low = settings.soc_min + lindley(-d_max, low_end - settings.soc_min)
    if np.isfinite(d_min).all():
        high = settings.soc_max - lindley(d_min, settings.soc_max - high_end)
    # an edge on the other side of the regeneration limit (e.g. a charge-sustaining window below 0.85): step
    # exactly, region by region
    stepwise = low is None or high is None or (low >= regen_soc).any() or (high < regen_soc).any()
    if stepwise and backend == "numba":  # the same recursion as below, compiled
        low = np.empty(n_t + 1)
        high = np.empty(n_t + 1)
        asc = np.ascontiguousarray
        _kernels().band_kernel(
            asc(d_lo, float), asc(d_hi, float), asc(feas_lo, bool), asc(feas_hi, bool), float(low_end),
            float(high_end), float(settings.soc_min), float(settings.soc_max), float(regen_soc), low, high,
        )  # fmt: skip
    elif stepwise:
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
    if (low > high + 1e-12).any():
        return None
    return low, high


def _forward(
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
            d, ok = d_arr[t].tolist(), ok_arr[t].tolist()
            admissible = [cc for cc in range(N_CONTROLS) if ok[cc] and lo_e <= s + d[cc] <= hi_e]
            if not admissible:
                raise ArithmeticError(f"no admissible control at step {t}, SoC {s:.4f}")
            c = min(admissible, key=lambda cc: stage[cc])
            nxt = s + d[c]
        s = min(max(nxt, soc_min), soc_max)
        soc[t + 1] = s
        controls[t] = c
        prev = c
    return controls, soc, corrections


def _forward_numba(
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
    """:func:`_forward` in one compiled call (``_dp_kernels.forward_kernel``); same arguments and results.

    Raises
    ------
    ArithmeticError
        If no control is admissible at some step (a guard, as in :func:`_forward`).
    """
    n_t = feas_lo.shape[0]
    controls = np.empty(n_t, dtype=np.int64)
    soc = np.empty(n_t + 1)
    c = np.ascontiguousarray
    corrections, failed = _kernels().forward_kernel(
        c(policy, np.int8), c(policy0, np.int64), c(w_store, float), c(trans, float), c(grid, float),
        float(soc_initial), c(d_lo, float), c(d_hi, float), c(feas_lo, bool), c(feas_hi, bool), c(cost_lo, float),
        c(cost_hi, float), c(penalty_low[:, 0], float), c(band_low, float), c(band_high, float),
        float(settings.soc_regen_max), float(settings.soc_electric_min), float(settings.soc_min),
        float(settings.soc_max), controls, soc,
    )  # fmt: skip
    if failed >= 0:
        raise ArithmeticError(f"no admissible control at step {failed}, SoC {soc[failed]:.4f}")
    return controls, soc, int(corrections)


def _summarise(
    outcomes: Any,
    arr: dict[str, np.ndarray],
    fuel_pairs: np.ndarray,
    controls: np.ndarray,
    soc: np.ndarray,
    corrections: int,
    cost_to_go: float,
    prices: DPPrices,
    settings: DPSettings,
    dt_s: float,
    soc_step: float,
    n_s: int,
    terminal_eur: float = 0.0,
) -> DPResult:
    """Cost parts, fuel, battery energy and powers of a forward trajectory (terminal cost in the penalty)."""
    n_t = controls.size
    rows = np.arange(n_t)
    soc_start = soc[:-1]
    hi = soc_start >= settings.soc_regen_max - 1e-12
    chem = np.where(hi, arr["battery_chem_hi_kwh"][rows, controls], arr["battery_chem_kwh"][rows, controls])
    on = arr["ice_on"][rows, controls]
    on_before = np.concatenate(([False], on[:-1]))
    starts = on & ~on_before
    previous = np.concatenate(([0], controls[:-1]))
    fuel_g = fuel_pairs[rows, previous, controls]
    u1 = CONTROL_U1[controls]
    gear = CONTROL_GEAR[controls]
    du1 = np.diff(u1, prepend=u1[0])
    du2 = np.diff(gear, prepend=gear[0])
    drivability = float(np.sum(prices.beta1_eur * du1**2 + prices.beta2_eur * du2**2))
    dissipation = (arr["dissipated_kw"][rows, controls] > 1e-9) & (u1 != 1)
    low = (u1 == 1) & (soc_start < settings.soc_electric_min - 1e-12)
    penalty = float(
        dissipation.sum() * settings.penalty_dissipation_eur_per_s * dt_s
        + low.sum() * settings.penalty_electric_low_soc_eur_per_s * dt_s
        + terminal_eur
    )
    fuel_eur = float(fuel_g.sum() * prices.fuel_eur_per_g)
    electricity_eur = float(chem.sum() * prices.battery_eur_per_kwh)
    powers: dict[str, np.ndarray] = {"battery_chem_kw": chem * 3600.0 / dt_s}
    for name in ("ice_kw", "generator_kw", "battery_kw", "em_electric_kw", "hydraulic_bus_kw"):
        a = getattr(outcomes, name, None)
        if a is None:
            continue
        a = np.asarray(a, dtype=float).reshape(n_t, N_CONTROLS)[rows, controls]
        if name == "battery_kw" and getattr(outcomes, "battery_no_regen_kw", None) is not None:
            b = np.asarray(outcomes.battery_no_regen_kw, dtype=float).reshape(n_t, N_CONTROLS)[rows, controls]
            a = np.where(hi, b, a)
        powers[name] = a
    return DPResult(
        feasible=True,
        j_control_eur=fuel_eur + electricity_eur + drivability + penalty,
        cost_to_go_eur=cost_to_go,
        fuel_eur=fuel_eur,
        electricity_eur=electricity_eur,
        drivability_eur=drivability,
        penalty_eur=penalty,
        u1=u1,
        u2=gear,
        soc=soc,
        fuel_g=fuel_g,
        battery_kwh=chem,
        powers_kw=powers,
        fuel_l=float(fuel_g.sum() / 1000.0 / prices.fuel_density_kg_per_l),
        grid_kwh=float(chem.sum() / prices.eta_charge_grid),
        ice_starts=int(starts.sum()),
        forward_corrections=corrections,
        soc_step=soc_step,
        n_soc=n_s,
    )
