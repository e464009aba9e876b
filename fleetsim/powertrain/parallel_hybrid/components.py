"""Component models of the parallel hybrid of Beligoj et al. (2022) §IV (Eq. 1–6; SPEC §18).

Pure, vectorised numpy functions. Torques in N m, speeds in rad/s, powers in kW (W where the name says so),
currents in A, energies in kWh, time in s. **Sign convention** (SPEC §18: one convention everywhere): battery
power and current are positive when the battery is **discharged**; B2022 prints Eq. 1 with "I > 0, P > 0 when
charging" but the root of the discharge form, so fleetsim writes Eq. 1 for discharge-positive values and tests it
in both directions.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fleetsim.powertrain.series_hybrid.components import (
    ice_efficiency,
    ice_fuel_flow_static_g_per_s,
    ice_max_power_kw,
)

FloatArray = NDArray[np.float64]

#: §IV-B: the combined efficiency of the electric machine and its converter [-].
EM_CONVERTER_EFFICIENCY = 0.85

#: §IV-C: the battery's C-rate limits, continuous and for peaks of at most :data:`PEAK_S` seconds [1/h].
C_RATE_CHARGE_CONTINUOUS = 1.0
C_RATE_DISCHARGE_CONTINUOUS = 3.0
C_RATE_CHARGE_PEAK = 3.0
C_RATE_DISCHARGE_PEAK = 6.0
PEAK_S = 10.0


def _a(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=float)


# --------------------------------------------------------------------------------------------- control
def torque_split(t_req_nm: ArrayLike, t_llim_nm: ArrayLike, t_hlim_nm: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """B2022 Eq. 4: the engine and machine torques for a load torque.

    Below the lower threshold the engine runs at T_Llim and the machine generates the difference (T_EM < 0);
    between the thresholds the engine follows the load alone; above T_Hlim(ω) it gives T_Hlim and the machine
    boosts (T_EM > 0). T_ICE + T_EM = T_req always (direct drive, speed ratio 1, §IV-B).
    """
    req, lo, hi = np.broadcast_arrays(_a(t_req_nm), _a(t_llim_nm), _a(t_hlim_nm))
    if np.any(lo > hi):
        raise ValueError("the lower torque threshold T_Llim is above the upper one T_Hlim")
    t_ice = np.where(req <= lo, lo, np.where(req <= hi, req, hi))
    return t_ice, req - t_ice


def machine_electric_power_kw(t_em_nm: ArrayLike, speed_rad_s: ArrayLike,
                              efficiency: float = EM_CONVERTER_EFFICIENCY) -> FloatArray:
    """The electric power the machine and converter draw from the battery bus [kW], discharge positive: the shaft
    power / η when motoring (T_EM > 0), × η when generating (§IV-B: a constant 0.85)."""
    shaft_kw = _a(t_em_nm) * _a(speed_rad_s) / 1000.0
    return np.where(shaft_kw >= 0.0, shaft_kw / efficiency, shaft_kw * efficiency)


# --------------------------------------------------------------------------------------------- battery
def cell_current_a(ocv_v: ArrayLike, r_cell_ohm: ArrayLike, p_cell_w: ArrayLike) -> FloatArray:
    """B2022 Eq. 1 (Schaltz's steady-state cell) for discharge-positive power: the current I that delivers
    P = U_oc I − R I² at the terminals, I = (U_oc − √(U_oc² − 4 R P)) / (2 R) — positive when discharging (P > 0),
    negative when charging (P < 0). A discharge power above U_oc² / (4 R), the most the cell can give, is NaN."""
    u, r, p = _a(ocv_v), _a(r_cell_ohm), _a(p_cell_w)
    disc = u * u - 4.0 * r * p
    with np.errstate(invalid="ignore"):
        return np.where(disc >= 0.0, (u - np.sqrt(np.maximum(disc, 0.0))) / (2.0 * r), np.nan)


def soc_after(soc0: float, current_a: ArrayLike, dt_s: float, capacity_ah: float) -> FloatArray:
    """B2022 Eq. 2 with discharge-positive current: SoC(t) = SoC(0) − ∫ I dt / Cap (the SoC after each step)."""
    return soc0 - np.cumsum(_a(current_a)) * dt_s / 3600.0 / capacity_ah


def battery_energy_kwh(soc: ArrayLike, v_nom: float, capacity_ah: float, n_cells: int) -> FloatArray:
    """B2022 Eq. 3: E = SoC × V_nom × Cap_cell × N_cell [kWh]."""
    return _a(soc) * v_nom * capacity_ah * n_cells / 1000.0


def c_rate_violation(current_a: ArrayLike, dt_s: float, capacity_ah: float) -> str | None:
    """§IV-C's limits on a cell-current trace (discharge positive): continuous charge 1C and discharge 3C; above
    those, peaks of at most 10 s up to 3C charging and 6C discharging. None if the trace respects them, else
    what it breaks first."""
    c = _a(current_a) / capacity_ah
    if np.any(c > C_RATE_DISCHARGE_PEAK) or np.any(-c > C_RATE_CHARGE_PEAK):
        worst = float(c[np.nanargmax(np.abs(c))])
        return f"a current of {worst:+.2f} C exceeds the peak limits (+{C_RATE_DISCHARGE_PEAK:g} C discharge, " \
               f"-{C_RATE_CHARGE_PEAK:g} C charge)"
    over = (c > C_RATE_DISCHARGE_CONTINUOUS) | (-c > C_RATE_CHARGE_CONTINUOUS)
    longest = _longest_run(over) * dt_s
    if longest > PEAK_S:
        return f"the current stays above its continuous limit for {longest:g} s (peaks may last {PEAK_S:g} s)"
    return None


def _longest_run(flags: NDArray[np.bool_]) -> int:
    """The longest run of consecutive True values."""
    if not flags.any():
        return 0
    edges = np.diff(np.r_[0, flags.astype(np.int8), 0])
    return int((np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)).max())


def required_capacity_kwh(e_in: float, e_fin: float, e_max: float, e_min: float, t_cycle_s: float, t_min_s: float,
                          dod: float) -> float:
    """B2022 Eq. 5 with SPEC §18's correction (ceil(t_min / t_cycle) repetitions, the text's meaning):
    Cap = [(E_in − E_fin) ceil(t_min / t_cycle) + (E_max − E_in) + (E_fin − E_min)] / DoD [kWh], from one cycle's
    battery energy levels (the start, the end, the highest and the lowest)."""
    if not 0.0 < dod <= 1.0:
        raise ValueError(f"depth of discharge {dod}: must be in (0, 1]")
    reps = math.ceil(t_min_s / t_cycle_s - 1e-12)
    return ((e_in - e_fin) * reps + (e_max - e_in) + (e_fin - e_min)) / dod


# --------------------------------------------------------------------------------------------- machine rating
def thermal_equivalent_torque_nm(t_em_nm: ArrayLike, dt_s: float, tau_s: float) -> FloatArray:
    """B2022 Eq. 6 as SPEC §18 reads it: T_eq = √(LPF_τ[T_EM²]) with a unity-gain first-order low-pass
    (1/(τ s + 1)), discretised exactly for piecewise-constant input: y_k = a y_{k−1} + (1 − a) T_k², a = e^(−dt/τ),
    from y = 0. Its maximum over the cycle rates the machine (§V-B)."""
    if tau_s <= 0 or dt_s <= 0:
        raise ValueError("the time constant and the step must be > 0")
    a = math.exp(-dt_s / tau_s)
    x = _a(t_em_nm) ** 2
    from scipy.signal import lfilter  # (lazy: scipy.signal is slow to import)

    y = lfilter([1.0 - a], [1.0, -a], x)
    return np.sqrt(y)


# --------------------------------------------------------------------------------------------- engine
def engine_torque_limit_nm(speed_rad_s: ArrayLike, rated_kw: float, rated_speed_rad_s: float,
                           downsizing: float = 1.0) -> FloatArray:
    """The engine's full-load torque T_ICElim(ω) = P_max(ω) / ω [N m], from fleetsim's ICE model (PE2024 Eq. 7,
    SPEC §12.1) at R × the rated power (§V-C: the torque curve scaled by the downsizing ratio R)."""
    w = _a(speed_rad_s)
    p_max_kw = ice_max_power_kw(w / rated_speed_rad_s, downsizing * rated_kw)
    return np.where(w > 0.0, p_max_kw * 1000.0 / np.where(w > 0.0, w, 1.0), 0.0)


def engine_fuel_g_per_s(t_ice_nm: ArrayLike, speed_rad_s: ArrayLike, rated_kw: float, rated_speed_rad_s: float,
                        downsizing: float, nominal_efficiency: float, heating_value_mj_per_kg: float) -> FloatArray:
    """Engine fuel flow [g/s] from fleetsim's ICE efficiency model (PE2024 Eq. 2–5) at R × the rated power: B2022's
    BSFC maps are not published, so this is the documented stand-in (SPEC §18). 0 when the engine gives no power."""
    p_kw = np.maximum(_a(t_ice_nm) * _a(speed_rad_s) / 1000.0, 0.0)
    eta = ice_efficiency(p_kw, _a(speed_rad_s) / rated_speed_rad_s, downsizing * rated_kw, nominal_efficiency)
    return ice_fuel_flow_static_g_per_s(p_kw, eta, heating_value_mj_per_kg)
