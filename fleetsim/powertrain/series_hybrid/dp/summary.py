"""The result of one DP solution: the optimal controls, their forward trajectory and its cost parts."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fleetsim.powertrain.series_hybrid.dp.settings import (
    CONTROL_GEAR,
    CONTROL_U1,
    N_CONTROLS,
    U2_VALUES,
    DPPrices,
    DPSettings,
)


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


def _trajectory_powers_kw(
    outcomes: Any, controls: np.ndarray, hi: np.ndarray, battery_chem_kw: np.ndarray
) -> dict[str, np.ndarray]:
    """The powers of the chosen control at every step [kW]: the battery's chemical power and those the outcomes
    carry (the no-regeneration battery power where the SoC is at or above the regeneration limit, ``hi``)."""
    n_t = controls.size
    rows = np.arange(n_t)
    powers: dict[str, np.ndarray] = {"battery_chem_kw": battery_chem_kw}
    for name in ("ice_kw", "generator_kw", "battery_kw", "em_electric_kw", "hydraulic_bus_kw"):
        a = getattr(outcomes, name, None)
        if a is None:
            continue
        a = np.asarray(a, dtype=float).reshape(n_t, N_CONTROLS)[rows, controls]
        if name == "battery_kw" and getattr(outcomes, "battery_no_regen_kw", None) is not None:
            b = np.asarray(outcomes.battery_no_regen_kw, dtype=float).reshape(n_t, N_CONTROLS)[rows, controls]
            a = np.where(hi, b, a)
        powers[name] = a
    return powers


def infeasible_result(soc_step: float, n_soc: int) -> DPResult:
    """The result of a cycle without an admissible control sequence: infinite costs, empty arrays."""
    empty = np.zeros(0)
    return DPResult(
        feasible=False, j_control_eur=np.inf, cost_to_go_eur=np.inf, fuel_eur=np.inf,
        electricity_eur=np.inf, drivability_eur=np.inf, penalty_eur=np.inf,
        u1=empty.astype(int), u2=empty.astype(int), soc=empty, fuel_g=empty, battery_kwh=empty,
        powers_kw={}, fuel_l=np.inf, grid_kwh=np.inf, ice_starts=0, forward_corrections=0,
        soc_step=soc_step, n_soc=n_soc,
    )  # fmt: skip


def summarise(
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
    powers = _trajectory_powers_kw(outcomes, controls, hi, chem * 3600.0 / dt_s)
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
