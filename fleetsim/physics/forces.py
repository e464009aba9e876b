"""Forces on a vehicle and the power of a force at a speed (SPEC §5–§6; L2020 Eq. 4–10, 12).

Pure, vectorised functions (scalars or numpy arrays). Equation numbers are those of Lagnelöv et al. (2020),
"L2020"; where SPEC §16 resolves a typo or ambiguity of the paper, the SPEC choice is implemented and named in
the docstring. Units: force [N], power [kW], speed [km/h] (converted to v [m/s] inside force × speed), mass [kg].
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from fleetsim.physics.constants import (
    AIR_DENSITY_KG_M3,
    DRAG_COEFFICIENT,
    FIELD_GRADIENT_DEG,
    FRONTAL_AREA_M2,
    G_M_S2,
    MOTION_RESISTANCE_BN,
    ROLLING_RESISTANCE_FIELD,
    ROLLING_RESISTANCE_ROAD,
    SLIP,
)

ArrayLike = npt.ArrayLike
FloatOrArray = float | np.ndarray

#: km/h → m/s
KMH_PER_M_S = 3.6


def _out(x: np.ndarray | float) -> FloatOrArray:
    """Return a Python float for 0-d results, the array otherwise."""
    arr = np.asarray(x, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


def motion_resistance_ratio(bn: ArrayLike, slip: ArrayLike) -> FloatOrArray:
    """ASAE D497 motion-resistance ratio 1/B_n + 0.04 + 0.5 s/√B_n [-] (L2020 Eq. 12, SPEC §16).

    L2020 Eq. 12 prints 0.05 s; ASAE D497 and the authors' model use 0.5 s, and so does fleetsim (SPEC §16).
    Eq. 12's division by 1000 only converts N to kN and is not applied here (this module works in N).

    Parameters
    ----------
    bn : mobility number B_n [-]
    slip : wheel slip s [decimal]
    """
    bn_ = np.asarray(bn, dtype=float)
    return _out(1.0 / bn_ + 0.04 + 0.5 * np.asarray(slip, dtype=float) / np.sqrt(bn_))


def drag_force_n(
    speed_kmh: ArrayLike, *, drag_coefficient: float, frontal_area_m2: float, air_density_kg_m3: float
) -> FloatOrArray:
    """Aerodynamic drag ½ ρ v² C_D A [N] (L2020 Eq. 7), v = speed / 3.6 [m/s], still air.

    Parameters
    ----------
    speed_kmh : vehicle speed [km/h]
    drag_coefficient : C_D [-]
    frontal_area_m2 : A [m^2]
    air_density_kg_m3 : ρ_air [kg/m^3]
    """
    v = np.asarray(speed_kmh, dtype=float) / KMH_PER_M_S
    return _out(0.5 * air_density_kg_m3 * v**2 * drag_coefficient * frontal_area_m2)


def road_resistance_force_n(
    mass_kg: float,
    speed_kmh: float,
    *,
    rolling_resistance: float = ROLLING_RESISTANCE_ROAD,
    drag_coefficient: float = DRAG_COEFFICIENT,
    frontal_area_m2: float = FRONTAL_AREA_M2,
    air_density_kg_m3: float = AIR_DENSITY_KG_M3,
    g_m_s2: float = G_M_S2,
) -> float:
    """Resistance of the road at a constant speed, F_rr + F_drag = C_rr m g + ½ ρ C_D A v² [N] (L2020 Eq. 7–8).

    No acceleration and no gradient on the road (SPEC §16). Written as k v² with k = ½ ρ C_D A evaluated first,
    the order of :func:`fleetsim.physics.road.trip_wheel_energy_kwh`'s cruise force, so both give the same bits.
    3243 N for 3200 kg at 35 km/h with the SPEC §6 constants (3139 N rolling + 104 N drag).

    Parameters
    ----------
    mass_kg : vehicle mass m [kg]
    speed_kmh : speed [km/h]
    rolling_resistance : C_rr on the road [-]
    drag_coefficient : C_D [-]
    frontal_area_m2 : A [m^2]
    air_density_kg_m3 : ρ_air [kg/m^3]
    g_m_s2 : gravitational acceleration [m/s^2]
    """
    v_m_s = speed_kmh / KMH_PER_M_S
    return rolling_resistance * mass_kg * g_m_s2 + 0.5 * air_density_kg_m3 * drag_coefficient * frontal_area_m2 * v_m_s**2


def no_task_force_n(
    mass_kg: ArrayLike,
    speed_kmh: ArrayLike,
    *,
    rolling_resistance: float = ROLLING_RESISTANCE_FIELD,
    bn: float = MOTION_RESISTANCE_BN,
    slip: float = SLIP,
    gradient_deg: float = FIELD_GRADIENT_DEG,
    drag_coefficient: float = DRAG_COEFFICIENT,
    frontal_area_m2: float = FRONTAL_AREA_M2,
    air_density_kg_m3: float = AIR_DENSITY_KG_M3,
    g_m_s2: float = G_M_S2,
) -> FloatOrArray:
    """Force on the vehicle in the field besides the implement, F_nt [N] (L2020 Eq. 10 without F_D, Eq. 12).

    F_nt = F_rr + F_MR + F_grad + F_drag with, for F_N = m g,
    F_rr = C_rr F_N (Eq. 8), F_MR = F_N (1/B_n + 0.04 + 0.5 s/√B_n) (Eq. 12 as SPEC §16),
    F_grad = F_N sin(α) (Eq. 6), F_drag = ½ ρ v² C_D A (Eq. 7); no acceleration in the field (F_a = 0).
    L2020 Eq. 11 adds F_MR to the draft; here it belongs to the vehicle, which gives the same P_field.

    Parameters
    ----------
    mass_kg : vehicle mass m [kg]
    speed_kmh : field speed S [km/h]
    rolling_resistance : C_rr in the field [-]
    bn : ASAE mobility number B_n [-]
    slip : wheel slip s [decimal]
    gradient_deg : field gradient α [°]
    drag_coefficient : C_D [-]
    frontal_area_m2 : A [m^2]
    air_density_kg_m3 : ρ_air [kg/m^3]
    g_m_s2 : gravitational acceleration [m/s^2]

    Returns
    -------
    F_nt [N]; 5938.9 N for 3200 kg at 5 km/h with the defaults (8.25 kW).
    """
    normal_force_n = np.asarray(mass_kg, dtype=float) * g_m_s2
    rolling = rolling_resistance * normal_force_n
    motion = normal_force_n * motion_resistance_ratio(bn, slip)
    gradient = normal_force_n * math.sin(math.radians(gradient_deg))
    drag = drag_force_n(
        speed_kmh,
        drag_coefficient=drag_coefficient,
        frontal_area_m2=frontal_area_m2,
        air_density_kg_m3=air_density_kg_m3,
    )
    return _out(rolling + motion + gradient + drag)


def force_power_kw(force_n: ArrayLike, speed_kmh: ArrayLike) -> FloatOrArray:
    """Power of a force at a speed, F v / 1000 [kW] (L2020 Eq. 9), v = speed / 3.6 [m/s].

    Parameters
    ----------
    force_n : force [N]
    speed_kmh : speed [km/h]
    """
    return _out(np.asarray(force_n, dtype=float) * np.asarray(speed_kmh, dtype=float) / KMH_PER_M_S / 1000.0)


def no_task_power_kw(mass_kg: ArrayLike, speed_kmh: ArrayLike, **constants: float) -> FloatOrArray:
    """Power of the no-task force, F_nt v [kW] (L2020 Eq. 9–10); ``constants`` as :func:`no_task_force_n`."""
    return force_power_kw(no_task_force_n(mass_kg, speed_kmh, **constants), speed_kmh)
