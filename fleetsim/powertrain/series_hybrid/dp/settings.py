"""The DP's control set, SoC grid, penalties and prices (PE2024 §3.2.1, Eq. 15; SPEC §12.2).

Controls: u1 ∈ {1, 2, 3, 4} (powertrain status) × u2 ∈ {road, work} (gear), indexed ``c = 2 (u1 − 1) + gear``
with gear 0 = road, 1 = work.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fleetsim.refdata.series_hybrid import soc_grid_steps

#: Control order: index c ↔ (u1, u2).
U1_VALUES: tuple[int, ...] = (1, 2, 3, 4)
U2_VALUES: tuple[str, ...] = ("road", "work")
N_CONTROLS: int = len(U1_VALUES) * len(U2_VALUES)
CONTROL_U1: np.ndarray = np.repeat(np.array(U1_VALUES), len(U2_VALUES))  # (8,) u1 of control c
CONTROL_GEAR: np.ndarray = np.tile(np.arange(len(U2_VALUES)), len(U1_VALUES))  # (8,) 0 road, 1 work

#: Infinite penalties are carried as this large finite cost [€] (interpolation never forms 0 · ∞).
BIG_EUR: float = 1e20
#: A DP value above this at the initial SoC [€] means no admissible control sequence.
INFEASIBLE_ABOVE_EUR: float = 1e10
#: A stencil shift within this many grid steps of an integer is that integer (rounding noise) [cells].
SNAP_CELLS: float = 1e-9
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


def param_value(params: Any, *names: str, default: float | None = None) -> float:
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
    c_fuel = param_value(params, "fuel_cost_eur_per_l")
    c_ee = param_value(params, "electricity_cost_eur_per_kwh")
    alpha = param_value(params, "grid_emission_factor_g_per_kwh")
    wc = param_value(params, "white_certificate_cost_eur_per_t")
    eta = param_value(params, "grid_charge_efficiency")
    rho = param_value(params, "diesel_density_kg_per_l")
    return DPPrices(
        fuel_eur_per_g=c_fuel / (1000.0 * rho),
        battery_eur_per_kwh=(c_ee + alpha * 1e-6 * wc) / eta,
        beta1_eur=param_value(params, "drivability_beta1_eur"),
        beta2_eur=param_value(params, "drivability_beta2_eur"),
        eta_charge_grid=eta,
        fuel_density_kg_per_l=rho,
    )


def dp_settings(params: Any) -> DPSettings:
    """The DP settings from a ``SeriesHybridParameters`` (the SPEC defaults for what it does not carry)."""
    d = DPSettings()
    return DPSettings(
        soc_min=param_value(params, "soc_min", default=d.soc_min),
        soc_max=param_value(params, "soc_max", default=d.soc_max),
        soc_electric_min=param_value(params, "soc_electric_min", default=d.soc_electric_min),
        penalty_electric_low_soc_eur_per_s=param_value(
            params, "penalty_electric_low_soc_eur", default=d.penalty_electric_low_soc_eur_per_s
        ),
        soc_regen_max=param_value(params, "soc_regen_max", default=d.soc_regen_max),
        penalty_dissipation_eur_per_s=param_value(
            params, "penalty_dissipation_eur", default=d.penalty_dissipation_eur_per_s
        ),
    )


def soc_grid(soc_step: float, settings: DPSettings = DPSettings()) -> np.ndarray:
    """The uniform SoC grid [-] from ``soc_min`` to ``soc_max`` with step ``soc_step``.

    Raises
    ------
    ValueError
        If the step is outside [0.001, 0.1] or does not divide the window (0.85 for the defaults);
        :func:`fleetsim.refdata.series_hybrid.soc_grid_steps`.
    """
    n_steps = soc_grid_steps(soc_step, settings.soc_min, settings.soc_max)
    grid = settings.soc_min + soc_step * np.arange(n_steps + 1)
    grid[-1] = settings.soc_max
    return grid
