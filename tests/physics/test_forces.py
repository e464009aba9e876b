"""Forces on the vehicle (L2020 Eq. 4–10, 12; SPEC §5–§6, §16) against hand calculations (1e-9 relative)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetsim.physics.forces import (
    drag_force_n,
    force_power_kw,
    motion_resistance_ratio,
    no_task_force_n,
    no_task_power_kw,
    road_resistance_force_n,
)
from fleetsim.physics.road import constant_speed_trip, trip_wheel_energy_kwh

HAND = dict(rel=1e-9)


def test_no_task_force_hand_calculation() -> None:
    # F_N = 3200 × 9.81 = 31 392 N
    # rolling 0.1 F_N = 3139.2 N
    # motion F_N (1/55 + 0.04 + 0.5·0.2/√55) = 31 392 × (0.0181818 + 0.04 + 0.0134840) = 2249.7 N
    # gradient F_N sin 1° = 31 392 × 0.0174524 = 547.87 N
    # drag ½ · 1.225 · (5/3.6)² · 0.9 · 2 = 2.127 N            → F_nt = 5938.9 N
    f_n = 3200 * 9.81
    expected = (f_n * 0.1 + f_n * (1 / 55 + 0.04 + 0.5 * 0.2 / math.sqrt(55))
                + f_n * math.sin(math.radians(1)) + 0.5 * 1.225 * (5 / 3.6) ** 2 * 0.9 * 2)
    assert no_task_force_n(3200, 5) == pytest.approx(expected, **HAND)
    assert no_task_force_n(3200, 5) == pytest.approx(5938.9, abs=0.05)
    # P_nt = 5938.9 N × 1.3889 m/s = 8.2485 kW
    assert no_task_power_kw(3200, 5) == pytest.approx(expected * 5 / 3.6 / 1000, **HAND)


def test_motion_resistance_uses_half_slip_not_the_printed_typo() -> None:
    # SPEC §16: 0.5 s (ASAE) rather than Eq. 12's 0.05 s; the two differ by F_N × 0.45 × 0.2/√55 = 381 N.
    f_n = 3200 * 9.81
    with_typo = f_n * (1 / 55 + 0.04 + 0.05 * 0.2 / math.sqrt(55))
    assert motion_resistance_ratio(55, 0.2) * f_n - with_typo == pytest.approx(
        f_n * 0.45 * 0.2 / math.sqrt(55), **HAND)


def test_no_task_force_is_vectorised() -> None:
    masses = np.array([1600.0, 3200.0, 6400.0])
    forces = no_task_force_n(masses, 5.0)
    assert isinstance(forces, np.ndarray) and forces.shape == (3,)
    assert forces[1] == pytest.approx(no_task_force_n(3200.0, 5.0), **HAND)
    # Everything but drag is proportional to mass.
    drag = drag_force_n(5.0, drag_coefficient=0.9, frontal_area_m2=2.0, air_density_kg_m3=1.225)
    assert (forces[2] - drag) == pytest.approx(4 * (forces[0] - drag), **HAND)


def test_road_resistance_hand_calculation() -> None:
    # rolling 0.1 × 3200 × 9.81 = 3139.2 N; drag ½ · 1.225 · 0.9 · 2 · (35/3.6)² = 1.1025 × 94.522 = 104.21 N
    expected = 0.1 * 3200 * 9.81 + 0.5 * 1.225 * 0.9 * 2.0 * (35 / 3.6) ** 2
    assert road_resistance_force_n(3200.0, 35.0) == pytest.approx(expected, **HAND)
    assert road_resistance_force_n(3200.0, 35.0) == pytest.approx(3243.4, abs=0.05)
    # the same drag as drag_force_n, to rounding (a different order of the products)
    drag = drag_force_n(35.0, drag_coefficient=0.9, frontal_area_m2=2.0, air_density_kg_m3=1.225)
    assert road_resistance_force_n(3200.0, 35.0) - 3139.2 == pytest.approx(drag, **HAND)
    # 31.5 kW at the wheels at 35 km/h (docs/hybrid_fleet.md)
    assert force_power_kw(road_resistance_force_n(3200.0, 35.0), 35.0) == pytest.approx(31.53, abs=0.005)


def test_road_resistance_is_the_force_of_the_road_trips() -> None:
    # constant-speed trips: E = F D exactly (the same function)
    trip = constant_speed_trip(4.0, 3200.0, speed_kmh=17.4)
    assert trip.wheel_energy_kwh == road_resistance_force_n(3200.0, 17.4) * 4.0 * 1000.0 / 3.6e6
    # profile trips: one more cruise kilometre costs the cruise force × 1 km
    extra_kwh = trip_wheel_energy_kwh(6.0, 3200.0) - trip_wheel_energy_kwh(5.0, 3200.0)
    assert extra_kwh == pytest.approx(road_resistance_force_n(3200.0, 35.0) * 1000.0 / 3.6e6, **HAND)


def test_motion_resistance_ratio_is_vectorised() -> None:
    got = motion_resistance_ratio(np.array([30.0, 55.0]), 0.2)
    assert got.shape == (2,)
    assert got[1] == pytest.approx(1 / 55 + 0.04 + 0.5 * 0.2 / math.sqrt(55), **HAND)
