"""The SoC-independent pieces of the DP problem: outcome arrays, transition fuel, stage costs, stencils.

The SoC change of a control does not depend on the SoC (``ControlOutcomes`` are SoC-independent), so on a
uniform grid the linear interpolation of the value function at ``s + ΔSoC`` is a fixed two-point stencil per
(time step, control): an integer shift ``k`` and a weight ``f``. The only SoC-dependent pieces (regeneration
blocked at SoC ≥ ``soc_regen_max``, the all-electric penalty below ``soc_electric_min``) split the grid into
fixed regions: ``*_lo`` is below the regeneration limit, ``*_hi`` at or above it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fleetsim.powertrain.series_hybrid.dp.settings import (
    BIG_EUR,
    CONTROL_GEAR,
    CONTROL_U1,
    N_CONTROLS,
    SNAP_CELLS,
    U1_VALUES,
    U2_VALUES,
    DPPrices,
    DPSettings,
)


def outcome_arrays(outcomes: Any) -> dict[str, np.ndarray]:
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


def transition_fuel_g(outcomes: Any, arr: dict[str, np.ndarray], start_fuel_g: float) -> np.ndarray:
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


@dataclass(frozen=True)
class StageCosts:
    """The SoC-independent stage costs and the interpolation stencils (shapes: T steps, 8 controls, S points).

    Attributes
    ----------
    cost_lo_eur, cost_hi_eur : (T, 8)
        Battery energy priced, dissipation penalty and ``BIG_EUR`` where infeasible, below / at or above the
        regeneration limit [€] (fuel is in the transition costs).
    d_soc_lo, d_soc_hi : (T, 8)
        ΔSoC of the step [-].
    has_regen : (T,)
        Whether the two regions differ at the step.
    k_lo, f_lo, k_hi, f_hi : (T, 8)
        Stencil shift [cells] and weight [-] of next SoC = s + (k + f) h.
    pad_cells : int
        Padding of the value array beyond the largest shift [cells].
    hi_region : (S,)
        Grid points at or above the regeneration limit.
    penalty_low_eur : (8, S)
        All-electric penalty below ``soc_electric_min`` [€].
    drive_eur : (8, 8)
        Drivability cost β1 Δu1² + β2 Δu2² between the previous and the next control [€].
    """

    cost_lo_eur: np.ndarray
    cost_hi_eur: np.ndarray
    d_soc_lo: np.ndarray
    d_soc_hi: np.ndarray
    has_regen: np.ndarray
    k_lo: np.ndarray
    f_lo: np.ndarray
    k_hi: np.ndarray
    f_hi: np.ndarray
    pad_cells: int
    hi_region: np.ndarray
    penalty_low_eur: np.ndarray
    drive_eur: np.ndarray


def _stencil(chem_kwh: np.ndarray, battery_kwh: float, soc_step: float, n_s: int) -> tuple[np.ndarray, np.ndarray]:
    """Shift k [cells] and weight f [-] of next SoC = s + z h, z = k + f, 0 ≤ f < 1, for a chemical energy."""
    z = -chem_kwh / battery_kwh / soc_step
    r = np.round(z)
    z = np.where(np.abs(z - r) < SNAP_CELLS, r, z)
    k = np.floor(z)
    f = z - k
    k = np.clip(k, -(n_s + 1), n_s + 1).astype(np.int64)
    return k, f


def stage_costs(
    arr: dict[str, np.ndarray],
    battery_kwh: float,
    grid: np.ndarray,
    soc_step: float,
    dt_s: float,
    prices: DPPrices,
    settings: DPSettings,
) -> StageCosts:
    """The stage costs of every (step, control) and the stencils of the interpolation (PE2024 Eq. 15)."""
    n_s = grid.size
    feas, feas_hi = arr["feasible"], arr["feasible_hi"]
    chem_lo = arr["battery_chem_kwh"]
    chem_hi = arr["battery_chem_hi_kwh"]
    has_regen = ((chem_hi != chem_lo) | (feas_hi != feas)).any(axis=1)  # (T,)
    dissipation = (arr["dissipated_kw"] > 1e-9) & (CONTROL_U1 != 1)[None, :]
    base_cost = dissipation * settings.penalty_dissipation_eur_per_s * dt_s
    cost_lo = base_cost + chem_lo * prices.battery_eur_per_kwh + np.where(feas, 0.0, BIG_EUR)
    cost_hi = base_cost + chem_hi * prices.battery_eur_per_kwh + np.where(feas_hi, 0.0, BIG_EUR)
    k_lo, f_lo = _stencil(chem_lo, battery_kwh, soc_step, n_s)
    k_hi, f_hi = _stencil(chem_hi, battery_kwh, soc_step, n_s)
    pad = int(max(np.abs(k_lo).max(initial=0), np.abs(k_hi).max(initial=0))) + 2
    penalty_low = np.zeros((N_CONTROLS, n_s))
    penalty_low[np.ix_(CONTROL_U1 == 1, grid < settings.soc_electric_min - 1e-12)] = (
        settings.penalty_electric_low_soc_eur_per_s * dt_s
    )
    du1 = CONTROL_U1[:, None] - CONTROL_U1[None, :]
    du2 = CONTROL_GEAR[:, None] - CONTROL_GEAR[None, :]
    return StageCosts(
        cost_lo_eur=cost_lo, cost_hi_eur=cost_hi, d_soc_lo=-chem_lo / battery_kwh, d_soc_hi=-chem_hi / battery_kwh,
        has_regen=has_regen, k_lo=k_lo, f_lo=f_lo, k_hi=k_hi, f_hi=f_hi, pad_cells=pad,
        hi_region=grid >= settings.soc_regen_max - 1e-12, penalty_low_eur=penalty_low,
        drive_eur=prices.beta1_eur * du1**2 + prices.beta2_eur * du2**2,
    )  # fmt: skip
