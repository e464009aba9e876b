"""Component models of the series-hybrid tractor (PE2024 §3.1.2, Eq. 2–13; SPEC §12.1).

Pure, vectorised numpy functions. Powers are in kW, speeds in rad/s unless the name says rpm, torques in N m.
The polynomial coefficients below are the fits printed in PE2024; they are part of the equations, not
user defaults (those live in ``data/series_hybrid/parameters.yaml``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: Eq. 3 — μ_p = 0.60 − 0.17 p + 2.50 p² − 2.11 p³, p = P_ICE / P_e (coefficients from p⁰ up).
ICE_POWER_COEFFICIENTS: tuple[float, ...] = (0.60, -0.17, 2.50, -2.11)
#: Eq. 4 — μ_n = 0.711 + 0.996 r − 1.058 r² + 0.312 r³, r = n_i / n_d.
ICE_SPEED_COEFFICIENTS: tuple[float, ...] = (0.711, 0.996, -1.058, 0.312)
#: Eq. 7 — P_e / P_ICE-d = 1.7 − 10.7 r + 28.7 r² − 28.2 r³ + 9.5 r⁴ (the paper's "n_e" read as n_d).
ICE_MAX_POWER_COEFFICIENTS: tuple[float, ...] = (1.7, -10.7, 28.7, -28.2, 9.5)
#: Eq. 9 for w_r > 0.3 — T_max = 1.90 − 4.96 w + 5.59 w² − 2.25 w³.
EM_MAX_TORQUE_COEFFICIENTS: tuple[float, ...] = (1.90, -4.96, 5.59, -2.25)
#: Eq. 9 — below this speed ratio the torque limit is the full rated torque.
EM_CONSTANT_TORQUE_SPEED_RATIO: float = 0.3
#: Eq. 11 — discharging η = 1 − 0.0246 c + 0.002232 c²; charging η = 0.99814 − 0.0297 c + 0.0033 c².
BATTERY_DISCHARGE_COEFFICIENTS: tuple[float, ...] = (1.0, -0.0246, 0.002232)
BATTERY_CHARGE_COEFFICIENTS: tuple[float, ...] = (0.99814, -0.0297, 0.0033)

RPM_TO_RAD_S: float = 2.0 * np.pi / 60.0
SECONDS_PER_HOUR: float = 3600.0


def _poly(coefficients: tuple[float, ...], x: ArrayLike) -> FloatArray:
    """Evaluate Σ c_k x^k (coefficients from the constant term up) by Horner's rule."""
    x = np.asarray(x, dtype=float)
    result = np.full_like(x, coefficients[-1])
    for c in coefficients[-2::-1]:
        result *= x
        result += c
    return result


# --------------------------------------------------------------------------------------------- ICE
def ice_max_power_kw(speed_ratio: ArrayLike, rated_power_kw: float) -> FloatArray:
    """Maximum ICE power at a speed, PE2024 Eq. 7.

    Parameters
    ----------
    speed_ratio : array_like
        n_i / n_d, instantaneous over rated speed [-] (the fit is meant for about 0.3–1).
    rated_power_kw : float
        P_ICE-d, rated power [kW].

    Returns
    -------
    numpy.ndarray
        P_e [kW]; equals the rated power at speed ratio 1.
    """
    return rated_power_kw * _poly(ICE_MAX_POWER_COEFFICIENTS, speed_ratio)


def ice_power_coefficient(power_ratio: ArrayLike) -> FloatArray:
    """Power coefficient of performance μ_p, PE2024 Eq. 3 (power_ratio = P_ICE / P_e [-])."""
    return _poly(ICE_POWER_COEFFICIENTS, power_ratio)


def ice_speed_coefficient(speed_ratio: ArrayLike) -> FloatArray:
    """Speed coefficient of performance μ_n, PE2024 Eq. 4 (speed_ratio = n_i / n_d [-])."""
    return _poly(ICE_SPEED_COEFFICIENTS, speed_ratio)


def ice_efficiency(
    power_kw: ArrayLike, speed_ratio: ArrayLike, rated_power_kw: float, nominal_efficiency: float
) -> FloatArray:
    """ICE brake efficiency η_ICE = η_o μ_p μ_n, PE2024 Eq. 2–4 and 7.

    Parameters
    ----------
    power_kw : array_like
        P_ICE, brake power [kW] (≥ 0).
    speed_ratio : array_like
        n_i / n_d [-].
    rated_power_kw : float
        P_ICE-d [kW].
    nominal_efficiency : float
        η_o [-] (Table 7: 0.38).

    Returns
    -------
    numpy.ndarray
        η_ICE [-].
    """
    power_ratio = np.asarray(power_kw, dtype=float) / ice_max_power_kw(speed_ratio, rated_power_kw)
    return nominal_efficiency * ice_power_coefficient(power_ratio) * ice_speed_coefficient(speed_ratio)


def ice_best_power_ratio() -> float:
    """P_ICE / P_e that maximises μ_p (Eq. 3): the larger root of dμ_p/dp = 0 [-] (≈ 0.754)."""
    c = ICE_POWER_COEFFICIENTS
    # dμ_p/dp = c1 + 2 c2 p + 3 c3 p² = 0 → the maximum is the root where the second derivative is < 0.
    roots = np.roots([3.0 * c[3], 2.0 * c[2], c[1]])
    roots = roots[np.isreal(roots)].real
    return float(roots[(2.0 * c[2] + 6.0 * c[3] * roots) < 0.0][0])


def ice_fuel_flow_static_g_per_s(
    power_kw: ArrayLike, efficiency: ArrayLike, heating_value_mj_per_kg: float
) -> FloatArray:
    """Static fuel mass flow, PE2024 Eq. 5 (f_s = P / (η ρ HV), here as mass: × ρ).

    Parameters
    ----------
    power_kw : array_like
        P_ICE [kW].
    efficiency : array_like
        η_ICE [-] (> 0 where power > 0).
    heating_value_mj_per_kg : float
        HV [MJ/kg] (Table 5: 44).

    Returns
    -------
    numpy.ndarray
        Fuel flow [g/s]; 0 where the power is 0. Divide by the density [kg/L = g/mL] for mL/s.
    """
    power_kw = np.asarray(power_kw, dtype=float)
    efficiency = np.asarray(efficiency, dtype=float)
    safe_eff = np.where(power_kw > 0.0, efficiency, 1.0)
    # kW / (MJ/kg) = 1e3 J/s / 1e6 J/kg = 1e-3 kg/s = 1 g/s
    return np.where(power_kw > 0.0, power_kw / (safe_eff * heating_value_mj_per_kg), 0.0)


def ice_transient_fuel_factor(
    previous_power_kw: ArrayLike, power_kw: ArrayLike, rated_power_kw: float, coefficient: float = 0.2
) -> FloatArray:
    """Transient fuel multiplier of PE2024 Eq. 6: f = f_s (1 + 0.2 |P_ICE-p − P_ICE| / P_ICE-d).

    Parameters
    ----------
    previous_power_kw, power_kw : array_like
        ICE power in the previous and the current step [kW].
    rated_power_kw : float
        P_ICE-d [kW].
    coefficient : float
        0.2 in Eq. 6 [-].

    Returns
    -------
    numpy.ndarray
        f / f_s [-] (≥ 1).
    """
    delta = np.abs(np.asarray(previous_power_kw, dtype=float) - np.asarray(power_kw, dtype=float))
    return 1.0 + coefficient * delta / rated_power_kw


# ---------------------------------------------------------------------------------- EM / generator
def em_efficiency(speed_ratio: ArrayLike, torque_ratio: ArrayLike) -> FloatArray:
    """EM (and inverter) efficiency map, PE2024 Eq. 8, on |T_r| (generator mode uses |T_r| too).

    Parameters
    ----------
    speed_ratio : array_like
        w_r = ω / ω_max [-].
    torque_ratio : array_like
        T_r = T / T_rated [-]; its absolute value is used.

    Returns
    -------
    numpy.ndarray
        η_EM [-] (0.74–0.97 over the feasible region).
    """
    w = np.asarray(speed_ratio, dtype=float)
    t = np.abs(np.asarray(torque_ratio, dtype=float))
    return (
        0.80 + 0.18 * w + 0.31 * t - 0.12 * w**2 + 0.84 * w * t - 0.90 * t**2
        - 0.66 * w**2 * t - 0.18 * w * t**2 + 0.54 * t**3
    )


def em_max_torque_ratio(speed_ratio: ArrayLike) -> FloatArray:
    """Maximum torque ratio T_max(w_r), PE2024 Eq. 9: 1 for w_r ≤ 0.3, the cubic above [-]."""
    w = np.asarray(speed_ratio, dtype=float)
    return np.where(w <= EM_CONSTANT_TORQUE_SPEED_RATIO, 1.0, _poly(EM_MAX_TORQUE_COEFFICIENTS, w))


def em_electric_power_kw(
    shaft_power_kw: ArrayLike, speed_rad_s: ArrayLike, max_speed_rad_s: float, max_torque_nm: float
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Electric power of an EM or generator for a shaft power, PE2024 Eq. 8–9.

    Motoring (shaft power > 0): P_elec = P_shaft / η; generating (< 0): P_elec = P_shaft · η (< 0).

    Parameters
    ----------
    shaft_power_kw : array_like
        Mechanical power at the machine shaft [kW], > 0 motoring, < 0 generating.
    speed_rad_s : array_like
        Shaft speed [rad/s] (≥ 0).
    max_speed_rad_s : float
        Maximum (scaled) speed ω_max [rad/s], the speed normaliser of Eq. 8.
    max_torque_nm : float
        Rated (scaled) torque [N m], the torque normaliser of Eq. 8–9.

    Returns
    -------
    electric_kw : numpy.ndarray
        Electric power at the DC side [kW] (inverter included in the map).
    feasible : numpy.ndarray of bool
        Speed ≤ ω_max and |T| ≤ T_max(w_r) T_rated; zero speed with non-zero power is infeasible.
    """
    shaft = np.asarray(shaft_power_kw, dtype=float)
    speed = np.asarray(speed_rad_s, dtype=float)
    w_r = speed / max_speed_rad_s
    moving = speed > 0.0
    torque_nm = np.where(moving, 1000.0 * shaft / np.where(moving, speed, 1.0), 0.0)
    t_r = torque_nm / max_torque_nm
    eta = em_efficiency(w_r, t_r)
    electric = np.where(shaft >= 0.0, shaft / eta, shaft * eta)
    feasible = (w_r <= 1.0) & (np.abs(t_r) <= em_max_torque_ratio(w_r)) & (moving | (shaft == 0.0))
    return electric, feasible


def em_max_shaft_power_kw(speed_rad_s: ArrayLike, max_speed_rad_s: float, max_torque_nm: float) -> FloatArray:
    """Largest |shaft power| the machine delivers or absorbs at a speed, T_max(w_r) T_rated ω [kW] (Eq. 9)."""
    speed = np.asarray(speed_rad_s, dtype=float)
    return em_max_torque_ratio(speed / max_speed_rad_s) * max_torque_nm * speed / 1000.0


# ----------------------------------------------------------------------------------------- battery
def battery_efficiency(c_rate: ArrayLike, charging: ArrayLike) -> FloatArray:
    """Battery efficiency from the power C-rate, PE2024 Eq. 11.

    Parameters
    ----------
    c_rate : array_like
        c = |P_battery| / E_bat [1/h] (power-based C-rate).
    charging : array_like of bool
        True for charging, False for discharging.

    Returns
    -------
    numpy.ndarray
        η_bat [-].
    """
    c = np.abs(np.asarray(c_rate, dtype=float))
    return np.where(
        np.asarray(charging, dtype=bool),
        _poly(BATTERY_CHARGE_COEFFICIENTS, c),
        _poly(BATTERY_DISCHARGE_COEFFICIENTS, c),
    )


def battery_chemical_power_kw(terminal_power_kw: ArrayLike, capacity_kwh: float) -> FloatArray:
    """Power leaving the chemical store for a terminal power, PE2024 Eq. 10–11 (P_chem).

    Parameters
    ----------
    terminal_power_kw : array_like
        Power at the battery terminals (DC bus) [kW], > 0 discharge, < 0 charge.
    capacity_kwh : float
        E_bat [kWh].

    Returns
    -------
    numpy.ndarray
        P_chem [kW]: discharge P / η_dis(c), charge P · η_ch(c) (so less is stored than is delivered).
    """
    p = np.asarray(terminal_power_kw, dtype=float)
    charging = p < 0.0
    eta = battery_efficiency(np.abs(p) / capacity_kwh, charging)
    return np.where(charging, p * eta, p / eta)


def soc_change(chemical_energy_kwh: ArrayLike, capacity_kwh: float) -> FloatArray:
    """SoC change over a step of constant power, PE2024 Eq. 10 integrated: ΔSoC = −E_chem / E_bat [-].

    With the power constant over the 1-s step the Runge–Kutta integration of the paper is exact in this form.
    """
    return -np.asarray(chemical_energy_kwh, dtype=float) / capacity_kwh


# ----------------------------------------------------------------------------------- transmissions
def gear_input_speed_rad_s(output_speed_rad_s: ArrayLike, ratio: ArrayLike) -> FloatArray:
    """Speed on the motor side of a reducing gear of ratio R, PE2024 Eq. 12 (ω_motor = R ω_load) [rad/s].

    PE2024 writes ω_out = ω_in R with R = 72 or 167 for the gearbox; fleetsim reads R as the reduction
    ratio from the EM to the wheels, so the EM turns R times faster than the wheels (docs/series_hybrid_model.md).
    """
    return np.asarray(output_speed_rad_s, dtype=float) * ratio


def gear_output_torque_nm(input_torque_nm: ArrayLike, ratio: float, efficiency: float) -> FloatArray:
    """Load-side torque of a reducing gear driven from the motor side, PE2024 Eq. 13 (τ_load = τ_motor R η) [N m]."""
    return np.asarray(input_torque_nm, dtype=float) * ratio * efficiency


def drive_side_power_kw(load_power_kw: ArrayLike, efficiency: float) -> FloatArray:
    """Power on the driving side of a lossy coupling for a power at the load side [kW] (Eq. 13 in power form).

    A positive load power needs P / η from the driving side; a negative one (the load drives back, e.g.
    braking) returns P · η.
    """
    p = np.asarray(load_power_kw, dtype=float)
    return np.where(p >= 0.0, p / efficiency, p * efficiency)


def wheel_speed_rad_s(vehicle_speed_m_s: ArrayLike, wheel_radius_m: float) -> FloatArray:
    """Rear-wheel angular speed ω = v / r [rad/s] (no slip)."""
    return np.asarray(vehicle_speed_m_s, dtype=float) / wheel_radius_m


def hydraulic_bus_power_kw(hydraulic_kw: ArrayLike, dcdc_efficiency: float) -> FloatArray:
    """DC-bus power of the electric hydraulic pumps fed through the DC-DC converter, P_h / η_DCDC [kW] (SPEC §12.1)."""
    return np.maximum(np.asarray(hydraulic_kw, dtype=float), 0.0) / dcdc_efficiency
