"""Road transport (SPEC §6, L2020 §2.5, Eq. 4–8): speed profile, trip time, average speed, wheel energy.

Tolerances: S_road at 1 and 10 km is printed with one decimal (±0.05 km/h). SPEC's closed formula
D / ((D − 0.58)/35 + 2/60) rounds the ramp distance 35 km/h × 1/60 h = 0.5833 km to 0.58 km; that changes
S_road by < 0.04 km/h at 2 and 6 km, so the formula is met within ±0.05 km/h there. Hand calculations and the
numerical integration are checked to 1e-9 and 1e-7 relative.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fleetsim.physics.road import (
    RoadTrip,
    authors_road_speed_kmh,
    average_road_speed_kmh,
    road_trip,
    speed_profile,
    trip_time_h,
    trip_wheel_energy_kwh,
)
from fleetsim.refdata.physics_defaults import load_physics_defaults, road_constants

HAND = dict(rel=1e-9)
RAMPS_KM = 35 / 60  # both ramps: 2 × ½ × 35 km/h × 1/60 h = 0.58333 km


@pytest.mark.parametrize("distance_km, printed_kmh", [(1.0, 22.1), (10.0, 33.1)])
def test_average_speed_as_published(distance_km: float, printed_kmh: float) -> None:
    # 1 km: T = 0.41667/35 + 2/60 = 0.011905 + 0.033333 = 0.045238 h → 22.105 km/h
    # 10 km: T = 9.41667/35 + 2/60 = 0.302381 h → 33.071 km/h
    assert average_road_speed_kmh(distance_km) == pytest.approx(printed_kmh, abs=0.05)


@pytest.mark.parametrize("distance_km", [1.0, 2.0, 6.0, 10.0])
def test_average_speed_against_spec_formula(distance_km: float) -> None:
    spec_formula = distance_km / ((distance_km - 0.58) / 35 + 2 / 60)
    assert average_road_speed_kmh(distance_km) == pytest.approx(spec_formula, abs=0.05)
    exact = distance_km / ((distance_km - RAMPS_KM) / 35 + 2 / 60)
    assert average_road_speed_kmh(distance_km) == pytest.approx(exact, **HAND)


def test_trip_time_trapezoid_hand_calculation() -> None:
    # 2 km: (2 − 0.58333)/35 + 2/60 = 0.040476 + 0.033333 = 0.073810 h
    assert trip_time_h(2.0) == pytest.approx((2 - RAMPS_KM) / 35 + 2 / 60, **HAND)
    assert trip_time_h(2.0) == pytest.approx(0.073810, abs=5e-7)


def test_trip_time_triangular_hand_calculation() -> None:
    # 0.2 km < 0.5833 km: a = 35/(1/60) = 2100 km/h², peak √(2100 × 0.2) = 20.494 km/h,
    # T = 2 × 20.494 / 2100 = 0.019518 h (1.17 min)
    peak, ramp, cruise = speed_profile(0.2)
    assert peak == pytest.approx(math.sqrt(420.0), **HAND)
    assert cruise == 0.0
    assert trip_time_h(0.2) == pytest.approx(2 * math.sqrt(420.0) / 2100, **HAND)


def test_trip_time_continuous_at_the_profile_switch() -> None:
    below, at, above = trip_time_h(np.array([RAMPS_KM - 1e-9, RAMPS_KM, RAMPS_KM + 1e-9]))
    assert at == pytest.approx(2 / 60, **HAND)
    assert below == pytest.approx(at, rel=1e-7) and above == pytest.approx(at, rel=1e-7)


def test_zero_distance() -> None:
    assert trip_time_h(0.0) == 0.0
    assert average_road_speed_kmh(0.0) == 0.0
    assert trip_wheel_energy_kwh(0.0) == 0.0
    with pytest.raises(ValueError):
        trip_time_h(-1.0)


def test_trip_energy_1_km_hand_calculation() -> None:
    # F_rr = 0.1 × 3200 × 9.81 = 3139.2 N over 1000 m               = 3 139 200 J
    # k = ½ × 1.225 × 0.9 × 2 = 1.1025 N s²/m², v_c = 9.7222 m/s
    # drag, cruise: k v_c² × 416.67 m = 104.21 N × 416.67 m         =    43 420 J
    # drag, each ramp: k v_c³ t_a / 4 = 1.1025 × 918.97 × 60 / 4    =    15 197 J (× 2)
    # ½ m v_c² = 151 234 J is spent in acceleration and returned in deceleration (F_rr > m a = 518.5 N)
    # total 3 213 013 J = 0.89250 kWh
    v_c = 35 / 3.6
    k = 0.5 * 1.225 * 0.9 * 2
    expected_j = 3139.2 * 1000 + k * v_c**2 * (1000 - RAMPS_KM * 1000) + 2 * k * v_c**3 * 60 / 4
    assert trip_wheel_energy_kwh(1.0, 3200) == pytest.approx(expected_j / 3.6e6, **HAND)
    assert trip_wheel_energy_kwh(1.0, 3200) == pytest.approx(0.89250, abs=5e-6)


def test_trip_energy_triangular_hand_calculation() -> None:
    # 0.2 km: v_p = 20.494/3.6 = 5.6928 m/s, t_r = v_p / a = 35.13 s, a = 0.16204 m/s²
    # F_rr × 200 m = 627 840 J; drag 2 × k v_p³ t_r / 4 = 2 × 1.1025 × 184.49 × 35.13 / 4 = 3573 J
    v_p = math.sqrt(420.0) / 3.6
    a = (35 / 3.6) / 60
    t_r = v_p / a
    k = 0.5 * 1.225 * 0.9 * 2
    expected_j = 3139.2 * 200 + 2 * k * v_p**3 * t_r / 4
    assert trip_wheel_energy_kwh(0.2, 3200) == pytest.approx(expected_j / 3.6e6, **HAND)


def test_no_recuperation_when_deceleration_needs_brakes() -> None:
    # C_rr 0.01: F_rr = 313.92 N < m a = 518.52 N, and m a − F_rr = 204.6 N > k v_c² = 104.2 N: the vehicle
    # brakes through the whole deceleration minute, the drive delivers nothing there and nothing comes back:
    # E = F_rr (D − 291.67 m) + ½ m v_c² + drag in acceleration and cruise
    #   = 313.92 × 708.33 + 151 234 + 15 197 + 43 420 = 222 360 + 209 851 = 432 211 J = 0.12006 kWh
    v_c = 35 / 3.6
    k = 0.5 * 1.225 * 0.9 * 2
    decel_m = 0.5 * v_c * 60
    expected_j = (313.92 * (1000 - decel_m) + 0.5 * 3200 * v_c**2 + k * v_c**3 * 60 / 4
                  + k * v_c**2 * (1000 - RAMPS_KM * 1000))
    assert trip_wheel_energy_kwh(1.0, 3200, rolling_resistance=0.01) == pytest.approx(expected_j / 3.6e6, **HAND)


def _integrated_energy_kwh(distance_km: float, mass_kg: float, rolling_resistance: float,
                           drag_coefficient: float) -> float:
    """∫ max(0, F) v dt by the trapezoid rule on a fine grid per phase (independent of the closed forms)."""
    peak_kmh, ramp_h, cruise_h = speed_profile(distance_km)
    v_p, t_r, t_c = peak_kmh / 3.6, ramp_h * 3600, cruise_h * 3600
    a = (35 / 3.6) / 60
    k = 0.5 * 1.225 * drag_coefficient * 2
    f_rr = rolling_resistance * mass_kg * 9.81
    total = 0.0
    n = 20001
    if t_r > 0:
        t = np.linspace(0.0, t_r, n)
        v_up, v_down = a * t, v_p - a * t
        total += np.trapezoid(np.maximum(f_rr + k * v_up**2 + mass_kg * a, 0) * v_up, t)
        total += np.trapezoid(np.maximum(f_rr + k * v_down**2 - mass_kg * a, 0) * v_down, t)
    total += (f_rr + k * v_p**2) * v_p * t_c
    return total / 3.6e6


@settings(max_examples=40, deadline=None)
@given(
    distance_km=st.floats(0.01, 12.0),
    mass_kg=st.floats(500.0, 10000.0),
    rolling_resistance=st.floats(0.0, 0.2),
    drag_coefficient=st.floats(0.0, 1.5),
)
def test_closed_form_energy_matches_numerical_integration(distance_km: float, mass_kg: float,
                                                          rolling_resistance: float,
                                                          drag_coefficient: float) -> None:
    # Trapezoid error on 20 001 points per 60-s ramp is ~1e-9 relative; the braking kink adds O(h²) too.
    closed = trip_wheel_energy_kwh(distance_km, mass_kg, rolling_resistance=rolling_resistance,
                                   drag_coefficient=drag_coefficient)
    numeric = _integrated_energy_kwh(distance_km, mass_kg, rolling_resistance, drag_coefficient)
    assert closed == pytest.approx(numeric, rel=1e-7, abs=1e-12)


def test_energy_is_vectorised_and_increasing() -> None:
    distances = np.linspace(0.0, 12.0, 241)
    energy = trip_wheel_energy_kwh(distances, 3200)
    assert isinstance(energy, np.ndarray) and energy.shape == distances.shape
    assert np.all(np.diff(energy) > 0)
    assert energy[20] == pytest.approx(trip_wheel_energy_kwh(1.0, 3200), **HAND)


def test_road_trip_helper() -> None:
    trip = road_trip(6.0, 3200)
    assert isinstance(trip, RoadTrip)
    assert trip.time_h == pytest.approx(trip_time_h(6.0), **HAND)
    assert trip.wheel_energy_kwh == pytest.approx(trip_wheel_energy_kwh(6.0, 3200), **HAND)
    assert trip.average_speed_kmh == pytest.approx(average_road_speed_kmh(6.0), **HAND)
    with pytest.raises(AttributeError):
        trip.time_h = 1.0  # type: ignore[misc]


def test_road_constants_reject_a_gradient() -> None:
    with pytest.raises(ValueError, match="road_gradient_deg"):
        road_constants({**load_physics_defaults(), "road_gradient_deg": 2})


@given(distance_km=st.floats(0.6, 50.0))
def test_authors_road_speed_is_the_fixed_point_of_their_transport_block(distance_km: float) -> None:
    # v* = 2 d_a / t_a = 2 × 0.29 / 0.03333333 = 17.4 km/h; it solves v = D / ((D − 2 d_a)/v + t_a) for every D
    v = authors_road_speed_kmh()
    assert v == pytest.approx(17.4, rel=1e-6)
    assert distance_km / ((distance_km - 2 * 0.29) / v + 0.03333333) == pytest.approx(v, **HAND)
