"""Road transport between the farm and a field: speed profile, trip time and wheel energy (SPEC §6, L2020 §2.5).

One trip (one way) is a trapezoidal speed profile: accelerate 0 → cruise speed in ``accel_time_h`` (1 min),
cruise, decelerate to 0 in the same time. A trip shorter than the two ramps (0.583 km at 35 km/h) has a
symmetric triangular profile with the same acceleration. Forces (Eq. 4–8): rolling resistance C_rr m g, drag
½ ρ v² C_D A, m a while accelerating, no gradient on the road (SPEC §16). Wheel energy is ∫ max(0, F) v dt:
no recuperation. While decelerating at a the drive supplies max(0, F_rr + F_drag − m a) v; with the defaults
F_rr = 3139 N exceeds m a = 519 N, so the vehicle coasts down against its resistances and the kinetic energy of
the acceleration is spent there. Everything is in closed form and vectorised over distances.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fleetsim.physics.constants import (
    ACCEL_TIME_H,
    AIR_DENSITY_KG_M3,
    DRAG_COEFFICIENT,
    FRONTAL_AREA_M2,
    G_M_S2,
    MASS_KG,
    ROAD_CRUISE_SPEED_KMH,
    ROLLING_RESISTANCE_ROAD,
)
from fleetsim.physics.forces import KMH_PER_M_S, road_resistance_force_n

ArrayLike = npt.ArrayLike
FloatOrArray = float | np.ndarray

J_PER_KWH = 3.6e6
S_PER_H = 3600.0


def _out(x: np.ndarray | float) -> FloatOrArray:
    arr = np.asarray(x, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


def speed_profile(
    distance_km: ArrayLike, cruise_speed_kmh: float = ROAD_CRUISE_SPEED_KMH, accel_time_h: float = ACCEL_TIME_H
) -> tuple[FloatOrArray, FloatOrArray, FloatOrArray]:
    """Peak speed, duration of each ramp and cruise time of a one-way trip (SPEC §6).

    Acceleration a = cruise speed / accel time. Both ramps together cover cruise × accel time (0.583 km at
    35 km/h, 1 min). Shorter trips: peak = √(a D), ramp time = peak / a, no cruise.

    Parameters
    ----------
    distance_km : trip distance D [km], ≥ 0
    cruise_speed_kmh : cruise speed [km/h]
    accel_time_h : time from 0 to the cruise speed [h]

    Returns
    -------
    (peak_speed_kmh [km/h], ramp_time_h [h] each of acceleration and deceleration, cruise_time_h [h])
    """
    d = np.asarray(distance_km, dtype=float)
    if np.any(d < 0) or np.any(~np.isfinite(d)):
        raise ValueError("distance_km must be finite and ≥ 0")
    accel_kmh_per_h = cruise_speed_kmh / accel_time_h
    ramps_km = cruise_speed_kmh * accel_time_h  # ½ v t for each of the two ramps
    long_trip = d >= ramps_km
    peak = np.where(long_trip, cruise_speed_kmh, np.sqrt(accel_kmh_per_h * d))
    ramp_time = peak / accel_kmh_per_h
    cruise_time = np.where(long_trip, (d - ramps_km) / cruise_speed_kmh, 0.0)
    return _out(peak), _out(ramp_time), _out(cruise_time)


def trip_time_h(
    distance_km: ArrayLike, cruise_speed_kmh: float = ROAD_CRUISE_SPEED_KMH, accel_time_h: float = ACCEL_TIME_H
) -> FloatOrArray:
    """Duration of a one-way road trip [h] (SPEC §6, L2020 §2.5.1).

    T = (D − v_c t_a)/v_c + 2 t_a for D ≥ v_c t_a (0.583 km), else 2 √(D / a), a = v_c / t_a.

    Parameters
    ----------
    distance_km : trip distance D [km]
    cruise_speed_kmh : cruise speed v_c [km/h]
    accel_time_h : acceleration (and deceleration) time t_a [h]
    """
    _, ramp, cruise = speed_profile(distance_km, cruise_speed_kmh, accel_time_h)
    return _out(2.0 * np.asarray(ramp) + np.asarray(cruise))


def average_road_speed_kmh(
    distance_km: ArrayLike, cruise_speed_kmh: float = ROAD_CRUISE_SPEED_KMH, accel_time_h: float = ACCEL_TIME_H
) -> FloatOrArray:
    """Average road speed S_road = D / T [km/h] (L2020 Table A.1: 22.1 km/h at 1 km, 33.1 km/h at 10 km).

    Tends to 0 as D → 0 (S_road = √(a D)/2 on the triangular profile); 0 is returned at D = 0.

    Parameters
    ----------
    distance_km : trip distance D [km]
    cruise_speed_kmh : cruise speed [km/h]
    accel_time_h : acceleration time [h]
    """
    d = np.asarray(distance_km, dtype=float)
    t = np.asarray(trip_time_h(d, cruise_speed_kmh, accel_time_h))
    return _out(np.where(d > 0, d / np.where(t > 0, t, 1.0), 0.0))


def trip_wheel_energy_kwh(
    distance_km: ArrayLike,
    mass_kg: ArrayLike = MASS_KG,
    *,
    cruise_speed_kmh: float = ROAD_CRUISE_SPEED_KMH,
    accel_time_h: float = ACCEL_TIME_H,
    rolling_resistance: float = ROLLING_RESISTANCE_ROAD,
    drag_coefficient: float = DRAG_COEFFICIENT,
    frontal_area_m2: float = FRONTAL_AREA_M2,
    air_density_kg_m3: float = AIR_DENSITY_KG_M3,
    g_m_s2: float = G_M_S2,
) -> FloatOrArray:
    """Energy at the wheels of a one-way road trip, E_road = ∫ max(0, F_road) v dt [kWh] (L2020 Eq. 4–8).

    With F_rr = C_rr m g, k = ½ ρ C_D A, a = v_p / t_r, ramp distance d_r = ½ v_p t_r (v_p the peak speed):

    - acceleration: F_rr d_r + ½ m v_p² + k v_p³ t_r / 4;
    - cruise: (F_rr + k v_p²) d_cruise;
    - deceleration: (1/a) [(F_rr − m a)(v_p² − v_lo²)/2 + k (v_p⁴ − v_lo⁴)/4], where the drive pushes only
      while F_rr + k v² − m a > 0, i.e. above v_lo = √(max(0, m a − F_rr)/k); below v_lo the vehicle brakes,
      with no recuperation. With the defaults v_lo = 0 and the deceleration returns the ½ m v_p² of the acceleration.

    Gradient is 0 on the road (SPEC §16).

    Parameters
    ----------
    distance_km : trip distance D [km]
    mass_kg : vehicle mass m [kg]
    cruise_speed_kmh : cruise speed [km/h]
    accel_time_h : acceleration time from 0 to cruise [h]
    rolling_resistance : C_rr on the road [-]
    drag_coefficient : C_D [-]
    frontal_area_m2 : A [m^2]
    air_density_kg_m3 : ρ_air [kg/m^3]
    g_m_s2 : gravitational acceleration [m/s^2]

    Returns
    -------
    E_road [kWh]; 0.8925 kWh for 1 km at 3200 kg with the defaults.
    """
    d_km, m = np.broadcast_arrays(np.asarray(distance_km, dtype=float), np.asarray(mass_kg, dtype=float))
    peak_kmh, ramp_h, cruise_h = (np.asarray(x) for x in speed_profile(d_km, cruise_speed_kmh, accel_time_h))
    v_p = peak_kmh / KMH_PER_M_S  # [m/s]
    t_r = ramp_h * S_PER_H  # [s]
    a = (cruise_speed_kmh / KMH_PER_M_S) / (accel_time_h * S_PER_H)  # [m/s^2], the same on every profile
    f_rr = rolling_resistance * m * g_m_s2
    k = 0.5 * air_density_kg_m3 * drag_coefficient * frontal_area_m2
    ramp_m = 0.5 * v_p * t_r
    cruise_m = v_p * cruise_h * S_PER_H

    accel_j = f_rr * ramp_m + 0.5 * m * v_p**2 + k * v_p**3 * t_r / 4.0
    cruise_j = (f_rr + k * v_p**2) * cruise_m
    decel_j = _deceleration_energy_j(v_p, m, a, f_rr, k)
    return _out((accel_j + cruise_j + decel_j) / J_PER_KWH)


def _deceleration_energy_j(
    peak_speed_m_s: np.ndarray, mass_kg: np.ndarray, decel_m_s2: float, rolling_force_n: np.ndarray, drag_k: float
) -> np.ndarray:
    """Drive energy while decelerating from v_p to 0 at a, no recuperation [J] (the last term of
    :func:`trip_wheel_energy_kwh`): (1/a) [(F_rr − m a)(v_p² − v_lo²)/2 + k (v_p⁴ − v_lo⁴)/4].

    ``drag_k`` is k = ½ ρ C_D A [kg/m]; below v_lo (k v_lo² = m a − F_rr) the resistances alone decelerate faster
    than a and the vehicle brakes.
    """
    v_p, m, a, f_rr, k = peak_speed_m_s, mass_kg, decel_m_s2, rolling_force_n, drag_k
    braking_force = np.maximum(m * a - f_rr, 0.0)
    brakes_throughout = (braking_force > 0) & (braking_force >= k * v_p**2)
    v_lo_sq = np.divide(braking_force, k if k > 0 else 1.0, out=np.zeros(np.shape(v_p)),
                        where=~brakes_throughout)
    v_lo_sq = np.where(brakes_throughout, v_p**2, v_lo_sq)
    return ((f_rr - m * a) * (v_p**2 - v_lo_sq) / 2.0 + k * (v_p**4 - v_lo_sq**2) / 4.0) / a


@dataclass(frozen=True)
class RoadTrip:
    """One one-way road trip farm ↔ field (SPEC §6).

    Attributes
    ----------
    distance_km : distance [km]
    time_h : duration [h]
    wheel_energy_kwh : energy at the wheels [kWh]
    """

    distance_km: float
    time_h: float
    wheel_energy_kwh: float

    @property
    def average_speed_kmh(self) -> float:
        """S_road = distance / time [km/h] (0 for a zero-length trip)."""
        return self.distance_km / self.time_h if self.time_h > 0 else 0.0


def road_trip(
    distance_km: float,
    mass_kg: float = MASS_KG,
    *,
    cruise_speed_kmh: float = ROAD_CRUISE_SPEED_KMH,
    accel_time_h: float = ACCEL_TIME_H,
    rolling_resistance: float = ROLLING_RESISTANCE_ROAD,
    drag_coefficient: float = DRAG_COEFFICIENT,
    frontal_area_m2: float = FRONTAL_AREA_M2,
    air_density_kg_m3: float = AIR_DENSITY_KG_M3,
    g_m_s2: float = G_M_S2,
) -> RoadTrip:
    """Time and wheel energy of one one-way trip as a :class:`RoadTrip`; arguments as :func:`trip_wheel_energy_kwh`."""
    energy = trip_wheel_energy_kwh(
        distance_km,
        mass_kg,
        cruise_speed_kmh=cruise_speed_kmh,
        accel_time_h=accel_time_h,
        rolling_resistance=rolling_resistance,
        drag_coefficient=drag_coefficient,
        frontal_area_m2=frontal_area_m2,
        air_density_kg_m3=air_density_kg_m3,
        g_m_s2=g_m_s2,
    )
    return RoadTrip(
        distance_km=float(distance_km),
        time_h=float(trip_time_h(distance_km, cruise_speed_kmh, accel_time_h)),
        wheel_energy_kwh=float(energy),
    )


def authors_road_speed_kmh(accel_distance_km: float = 0.29, accel_time_h: float = 0.03333333) -> float:
    """The road speed of the study authors' transport block [km/h] (system_1727; ``road_speed: authors_constant``).

    The block computes v_n = D / ((D − 2 d_a)/v_{n−1} + t_a) from its own previous output v_{n−1} (a Memory
    block), with d_a = 0.29 km the distance of one acceleration ramp and t_a = 0.0333 h the time of both ramps.
    Meant as "accelerate, cruise at 35 km/h, brake", it never sees 35 km/h: its fixed point solves
    v = D / ((D − 2 d_a)/v + t_a), i.e. v t_a = 2 d_a, so v* = 2 d_a / t_a = 17.4 km/h whatever the distance D.

    The simulation passes both from the authors' model constants (``road_accel_distance_km``,
    ``road_accel_time_h`` of ``data/lagnelov2020_model.yaml``); the defaults repeat those two values.

    Parameters
    ----------
    accel_distance_km : d_a [km]
    accel_time_h : t_a [h]
    """
    return 2.0 * accel_distance_km / accel_time_h


def constant_speed_trip(
    distance_km: float,
    mass_kg: float = MASS_KG,
    *,
    speed_kmh: float,
    rolling_resistance: float = ROLLING_RESISTANCE_ROAD,
    drag_coefficient: float = DRAG_COEFFICIENT,
    frontal_area_m2: float = FRONTAL_AREA_M2,
    air_density_kg_m3: float = AIR_DENSITY_KG_M3,
    g_m_s2: float = G_M_S2,
) -> RoadTrip:
    """A one-way trip at one constant speed (the authors' transport, system_1727 and system_122) [h, kWh].

    T = D / v; E_road = (C_rr m g + ½ ρ C_D A v²) D (L2020 Eq. 4, 7, 8 with no acceleration and no gradient).

    Parameters
    ----------
    distance_km : D [km]; mass_kg : m [kg]; speed_kmh : v [km/h]; the rest as :func:`trip_wheel_energy_kwh`.
    """
    if not (distance_km >= 0 and np.isfinite(distance_km)):
        raise ValueError("distance_km must be finite and ≥ 0")
    force_n = road_resistance_force_n(
        mass_kg,
        speed_kmh,
        rolling_resistance=rolling_resistance,
        drag_coefficient=drag_coefficient,
        frontal_area_m2=frontal_area_m2,
        air_density_kg_m3=air_density_kg_m3,
        g_m_s2=g_m_s2,
    )
    return RoadTrip(
        distance_km=float(distance_km),
        time_h=float(distance_km / speed_kmh),
        wheel_energy_kwh=float(force_n * distance_km * 1000.0 / J_PER_KWH),
    )
