"""Energy stores and supply (SPEC §7–§8, L2020 Eq. 1, 2, 14, 15, §2.8) against the paper's numbers.

Tolerances: printed values are met within ±0.5 in their last printed digit (31.33 kWh → ±0.005 kWh,
1315 kWh → ±0.5 kWh, 30.3 MW → ±0.05 MW). Hand calculations and inverse pairs are checked to 1e-9 relative.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fleetsim.exceptions import PhysicsError
from fleetsim.physics.energy import (
    battery_energy_for_wheel_kwh,
    battery_wheel_energy_kwh,
    charge_time_h,
    diesel_energy_per_litre_kwh,
    diesel_litres_for_wheel_kwh,
    diesel_tank_energy_kwh,
    diesel_wheel_energy_kwh,
    field_run_time_h,
    grid_energy_kwh,
    pump_power_kw,
    rated_power_kw,
    refuel_time_h,
    wheel_energy_from_battery_kwh,
)

HAND = dict(rel=1e-9)


def test_battery_wheel_energy_50_kwh() -> None:
    # 50 × (1.0 − 0.2) × 0.97 × 0.95 × 0.85 = 40 × 0.783275 = 31.331 kWh
    assert battery_wheel_energy_kwh(50) == pytest.approx(31.33, abs=0.005)
    assert battery_wheel_energy_kwh(50) == pytest.approx(50 * 0.8 * 0.97 * 0.95 * 0.85, **HAND)


def test_battery_wheel_energy_vectorised_over_table_3_sizes() -> None:
    sizes = np.array([25, 50, 75, 100, 150])
    assert battery_wheel_energy_kwh(sizes) == pytest.approx(sizes * 0.8 * 0.783275, **HAND)


def test_battery_conversion_round_trip() -> None:
    # The full window of a 50 kWh battery is 40 kWh of battery energy, 31.331 kWh at the wheels.
    assert battery_energy_for_wheel_kwh(battery_wheel_energy_kwh(50)) == pytest.approx(40.0, **HAND)
    assert wheel_energy_from_battery_kwh(40.0) == pytest.approx(battery_wheel_energy_kwh(50), **HAND)
    # 10 kWh at the wheels draws 10 / 0.783275 = 12.767 kWh from the battery
    assert battery_energy_for_wheel_kwh(10.0) == pytest.approx(10 / 0.783275, **HAND)


def test_rated_power() -> None:
    # Eq. 1: P_R = 50 / 0.85 = 58.82 kW (L2020 prints 58.5 kW, an arithmetic slip)
    assert rated_power_kw(50, 0.85) == pytest.approx(58.82, abs=0.005)


def test_diesel_tank_energy_1315_kwh() -> None:
    # 130 L × 0.845 kg/L × 43.1 MJ/kg = 4734.5 MJ / 3.6 = 1315.1 kWh
    assert diesel_tank_energy_kwh(130) == pytest.approx(1315, abs=0.5)
    assert diesel_tank_energy_kwh(130) == pytest.approx(130 * 0.845 * 43.1 / 3.6, **HAND)
    assert diesel_energy_per_litre_kwh() == pytest.approx(0.845 * 43.1 / 3.6, **HAND)


def test_diesel_wheel_energy_and_litres() -> None:
    # 1315.15 × 0.30 × 0.85 = 335.36 kWh at the wheels from a full tank
    assert diesel_wheel_energy_kwh(130) == pytest.approx(1315.1486 * 0.255, rel=1e-7)
    assert diesel_litres_for_wheel_kwh(diesel_wheel_energy_kwh(130)) == pytest.approx(130.0, **HAND)
    # 1 kWh at the wheels: 1 / 0.255 / 10.1165 kWh/L = 0.3876 L
    assert diesel_litres_for_wheel_kwh(1.0) == pytest.approx(1 / 0.255 / (0.845 * 43.1 / 3.6), **HAND)


def test_pump_power_30_3_mw() -> None:
    # 50 L/min × 60 min/h × 10.1165 kWh/L = 30 349.6 kW
    assert pump_power_kw(50) / 1000 == pytest.approx(30.3, abs=0.05)
    assert pump_power_kw(50) == pytest.approx(3000 * 0.845 * 43.1 / 3.6, **HAND)


def test_refuel_time_under_three_minutes() -> None:
    # L2020 §2.8: a full 130 L tank at 50 L/min takes 2.6 min (< 3 min)
    assert refuel_time_h(130, 50) * 60 == pytest.approx(2.6, **HAND)
    # the same as charging the tank's energy at the pump's power with no losses
    assert refuel_time_h(130, 50) == pytest.approx(
        charge_time_h(diesel_tank_energy_kwh(130), pump_power_kw(50), 1.0), **HAND)


def test_charge_time_and_grid_energy() -> None:
    # Eq. 15: the full window of a 50 kWh battery, 40 kWh, at 50 kW × 0.95 = 47.5 kW → 0.8421 h;
    # grid 40 / 0.95 = 42.105 kWh
    assert charge_time_h(40.0, 50.0, 0.95) == pytest.approx(40 / 47.5, **HAND)
    assert grid_energy_kwh(40.0, 0.95) == pytest.approx(40 / 0.95, **HAND)
    # Linear: half the energy used, half the time (SPEC §16)
    assert charge_time_h(20.0, 50.0) == pytest.approx(charge_time_h(40.0, 50.0) / 2, **HAND)
    times = charge_time_h(40.0, np.array([10.0, 25.0, 50.0, 75.0, 100.0]))
    assert times == pytest.approx(40 / (np.array([10, 25, 50, 75, 100]) * 0.95), **HAND)
    with pytest.raises(PhysicsError, match="charger power"):
        charge_time_h(40.0, 0.0)


def test_field_run_time_equation_14() -> None:
    # Full 50 kWh battery (31.331 kWh at the wheels), field 1 km away (0.89250 kWh each way), 50 kW:
    # (31.331 − 2 × 0.89250) / 50 = 29.546 / 50 = 0.59092 h
    e_wheel = battery_wheel_energy_kwh(50)
    assert field_run_time_h(e_wheel, 0.8925043, 50.0) == pytest.approx((e_wheel - 2 * 0.8925043) / 50, **HAND)
    # Not enough energy to reach the field and come back: no field time, never negative.
    assert field_run_time_h(1.0, 0.8925, 50.0) == 0.0
    runs = field_run_time_h(np.array([31.331, 10.0, 1.0]), np.array([0.8925, 2.0, 1.0]), 50.0)
    assert runs == pytest.approx([(31.331 - 1.785) / 50, 6 / 50, 0.0], **HAND)
    with pytest.raises(PhysicsError, match="field power"):
        field_run_time_h(31.3, 0.9, 0.0)


@settings(max_examples=200, deadline=None)
@given(wheel_kwh=st.floats(0.0, 1e4), road_kwh=st.floats(0.0, 50.0), power_kw=st.floats(1e-3, 500.0))
def test_field_run_time_scalars_give_the_bits_of_the_array_form(wheel_kwh: float, road_kwh: float,
                                                                 power_kw: float) -> None:
    # the DES calls Eq. 14 with Python floats; 0-d arrays take the numpy path: both must agree to the bit
    scalar = field_run_time_h(wheel_kwh, road_kwh, power_kw)
    array = field_run_time_h(np.array(wheel_kwh), np.array(road_kwh), np.array(power_kw))
    assert type(scalar) is float and scalar == array and scalar >= 0.0


def test_field_run_time_keeps_a_nan_energy_nan_in_both_forms() -> None:
    # a NaN upstream must reach the run's balance checks, not turn into a silent 0-h run
    assert math.isnan(field_run_time_h(float("nan"), 0.9, 50.0))
    assert math.isnan(float(field_run_time_h(np.array(float("nan")), np.array(0.9), np.array(50.0))))


@settings(max_examples=50, deadline=None)
@given(wheel_kwh=st.floats(0.0, 1e4), eta_b=st.floats(0.5, 1.0), eta_m=st.floats(0.5, 1.0),
       eta_t=st.floats(0.5, 1.0))
def test_battery_conversions_are_inverse(wheel_kwh: float, eta_b: float, eta_m: float, eta_t: float) -> None:
    battery = battery_energy_for_wheel_kwh(wheel_kwh, eta_b, eta_m, eta_t)
    assert battery >= wheel_kwh
    assert wheel_energy_from_battery_kwh(battery, eta_b, eta_m, eta_t) == pytest.approx(wheel_kwh, rel=1e-12,
                                                                                        abs=1e-12)


def test_the_powertrains_take_their_chain_efficiencies_from_physics() -> None:
    # one source for L2020 Eq. 2's chain and the diesel chain: the DES's powertrains build theirs with these
    from fleetsim.config.schema import VehicleSpec
    from fleetsim.physics.energy import battery_chain_efficiency, diesel_chain_efficiency, diesel_energy_per_litre_kwh
    from fleetsim.powertrain.diesel import Diesel
    from fleetsim.powertrain.electric import BatteryElectric

    assert battery_chain_efficiency() == 0.97 * 0.95 * 0.85
    assert diesel_chain_efficiency() == 0.30 * 0.85
    electric = BatteryElectric.from_spec(VehicleSpec(powertrain="battery_electric"))
    assert electric.chain_efficiency == battery_chain_efficiency()
    diesel = Diesel.from_spec(VehicleSpec(powertrain="diesel"))
    assert (diesel.chain_efficiency, diesel.kwh_per_l) == (diesel_chain_efficiency(), diesel_energy_per_litre_kwh())
