"""Series-hybrid component equations (PE2024 Eq. 2–13, 17–19) and the control_outcomes interface."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetsim.exceptions import ConfigError, DataError
from fleetsim.powertrain.series_hybrid import components as comp
from fleetsim.powertrain.series_hybrid.model import (
    CONTROL_PAIRS,
    DutyCycle,
    SeriesHybridConfig,
    control_outcomes,
    ice_start_fuel_g,
    load_parameters,
)
from fleetsim.powertrain.series_hybrid.scaling import scale_engine, scale_machine, scale_factor

PARAMS = load_parameters()
REF_EM_MAX_RAD_S = 10_000 * math.pi / 30  # 1047.20 rad/s


def one_step_cycle(speed_m_s=2.0, traction_kw=19.0, pto_kw=0.0, hydraulic_kw=0.0, n=1) -> DutyCycle:
    return DutyCycle(
        time_s=np.arange(n, dtype=float),
        speed_m_s=np.full(n, speed_m_s),
        traction_kw=np.full(n, traction_kw),
        pto_kw=np.full(n, pto_kw),
        hydraulic_kw=np.full(n, hydraulic_kw),
        operation=np.full(n, "test"),
    )


# ------------------------------------------------------------------------------------------ ICE
def test_ice_max_power_eq7():
    # r = 1: 1.7 − 10.7 + 28.7 − 28.2 + 9.5 = 1.0 → rated power
    assert comp.ice_max_power_kw(1.0, 55.4) == pytest.approx(55.4, rel=1e-12)
    # r = 0.7: 1.7 − 7.49 + 14.063 − 9.6726 + 2.28095 = 0.88135
    assert comp.ice_max_power_kw(0.7, 55.4) == pytest.approx(55.4 * 0.88135, rel=1e-9)


def test_ice_coefficients_eq3_eq4():
    # μ_p(1) = 0.60 − 0.17 + 2.50 − 2.11 = 0.82; μ_p(0.5) = 0.6 − 0.085 + 0.625 − 0.26375 = 0.87625
    assert comp.ice_power_coefficient([1.0, 0.5]) == pytest.approx([0.82, 0.87625], rel=1e-12)
    # μ_n(1) = 0.711 + 0.996 − 1.058 + 0.312 = 0.961; μ_n(0.7) = 0.711 + 0.6972 − 0.51842 + 0.107016 = 0.996796
    assert comp.ice_speed_coefficient([1.0, 0.7]) == pytest.approx([0.961, 0.996796], rel=1e-12)


def test_ice_best_efficiency_is_about_037():
    # dμ_p/dp = −0.17 + 5 p − 6.33 p² = 0 → p* = (5 + √(25 − 4.3044)) / 12.66 = 0.75428
    p_star = comp.ice_best_power_ratio()
    assert p_star == pytest.approx(0.75428, abs=1e-5)
    # η at the 70 %-speed best point: 0.38 × μ_p(p*) 0.98864 × μ_n(0.7) 0.99680 = 0.37448 (SPEC §15: ≈ 0.37)
    pe = comp.ice_max_power_kw(0.7, 55.4)
    eta_best = float(comp.ice_efficiency(p_star * pe, 0.7, 55.4, 0.38))
    assert eta_best == pytest.approx(0.37448, abs=1e-4)
    assert eta_best == pytest.approx(0.37, abs=0.01)
    # and it is the maximum of the map to within 0.001 (the true speed optimum is r = 0.668, not 0.70)
    r, p = np.meshgrid(np.linspace(0.3, 1.0, 141), np.linspace(0.01, 1.0, 199))
    eta_map = comp.ice_efficiency(p * comp.ice_max_power_kw(r, 55.4), r, 55.4, 0.38)
    assert eta_map.max() == pytest.approx(eta_best, abs=1e-3)
    assert eta_map.max() < 0.38


def test_ice_fuel_eq5_eq6():
    # 10 kW at η 0.25 with HV 44 MJ/kg: 10 / (0.25 × 44) = 0.90909 g/s; 0 kW burns nothing
    assert comp.ice_fuel_flow_static_g_per_s([10.0, 0.0], [0.25, 0.3], 44.0) == pytest.approx([0.909091, 0.0], rel=1e-5)
    # transient: 1 + 0.2 × |20 − 10| / 50 = 1.04
    assert comp.ice_transient_fuel_factor(20.0, 10.0, 50.0) == pytest.approx(1.04)


# ------------------------------------------------------------------------------------------ EM
def test_em_efficiency_eq8():
    assert comp.em_efficiency(0.0, 0.0) == pytest.approx(0.80)
    # (0.5, 0.5): 0.8 + 0.09 + 0.155 − 0.03 + 0.21 − 0.225 − 0.0825 − 0.0225 + 0.0675 = 0.9625
    assert comp.em_efficiency(0.5, 0.5) == pytest.approx(0.9625, abs=1e-12)
    # the generator uses |T_r|
    assert comp.em_efficiency(0.5, -0.5) == pytest.approx(0.9625, abs=1e-12)


def test_em_torque_limit_eq9():
    # constant torque at w_r ≤ 0.3 (including 0.3 itself), the cubic above
    assert comp.em_max_torque_ratio([0.0, 0.1, 0.3]) == pytest.approx([1.0, 1.0, 1.0])
    # w = 0.5: −0.28125 + 1.3975 − 2.48 + 1.90 = 0.53625; w = 1: −2.25 + 5.59 − 4.96 + 1.90 = 0.28
    assert comp.em_max_torque_ratio([0.5, 1.0]) == pytest.approx([0.53625, 0.28], abs=1e-12)


def test_em_torque_limit_in_power_at_low_speed():
    # w_r = 0.2: ω = 209.44 rad/s; 280 N m × 209.44 rad/s = 58.64 kW is the most the EM can deliver
    omega = 0.2 * REF_EM_MAX_RAD_S
    _, ok = comp.em_electric_power_kw(np.array([58.0, 59.3, -59.3]), omega, REF_EM_MAX_RAD_S, 280.0)
    assert ok.tolist() == [True, False, False]
    # w_r = 0.5: 0.53625 × 280 × 523.6 = 78.62 kW
    _, ok = comp.em_electric_power_kw(np.array([78.0, 79.2]), 0.5 * REF_EM_MAX_RAD_S, REF_EM_MAX_RAD_S, 280.0)
    assert ok.tolist() == [True, False]
    # over-speed is infeasible even without load; power at standstill is infeasible, zero power is fine
    _, ok = comp.em_electric_power_kw(np.array([0.0, 1.0, 0.0]), np.array([1.01, 0.0, 0.0]) * REF_EM_MAX_RAD_S,
                                      REF_EM_MAX_RAD_S, 280.0)
    assert ok.tolist() == [False, False, True]


def test_em_electric_power_direction():
    omega = 0.5 * REF_EM_MAX_RAD_S  # 523.6 rad/s; 0.5 × 280 N m × 523.6 rad/s = 73.30 kW → T_r = 0.5
    shaft = 0.5 * 280.0 * omega / 1000.0
    elec, _ = comp.em_electric_power_kw(np.array([shaft, -shaft]), omega, REF_EM_MAX_RAD_S, 280.0)
    assert elec == pytest.approx([shaft / 0.9625, -shaft * 0.9625])


# ------------------------------------------------------------------------------------- battery
def test_battery_efficiency_eq11_and_chemical_power():
    # discharge 5C: 1 − 0.123 + 0.0558 = 0.9328; charge 2C: 0.99814 − 0.0594 + 0.0132 = 0.95194
    assert comp.battery_efficiency(5.0, False) == pytest.approx(0.9328, abs=1e-12)
    assert comp.battery_efficiency(2.0, True) == pytest.approx(0.95194, abs=1e-12)
    # 50 kW from 10 kWh (5C) takes 50 / 0.9328 = 53.602 kW from the store; −20 kW (2C) stores 19.039 kW
    assert comp.battery_chemical_power_kw([50.0, -20.0], 10.0) == pytest.approx([53.6021, -19.0388], abs=1e-4)
    # Eq. 10: 0.1 kWh out of 20 kWh lowers SoC by 0.005
    assert comp.soc_change(0.1, 20.0) == pytest.approx(-0.005)


def test_transmission_and_dcdc():
    assert comp.drive_side_power_kw([9.5, -10.0], 0.95) == pytest.approx([10.0, -9.5])
    assert comp.gear_input_speed_rad_s(2.0, 72) == pytest.approx(144.0)
    assert comp.gear_output_torque_nm(100.0, 72, 0.95) == pytest.approx(6840.0)  # 100 × 72 × 0.95
    assert comp.hydraulic_bus_power_kw(9.5, 0.95) == pytest.approx(10.0)
    assert comp.wheel_speed_rad_s(1.4, 0.7) == pytest.approx(2.0)


# ------------------------------------------------------------------------------------- scaling
def test_scaling_eq17_to_19():
    # ICE 70 kW: x = √(70 / 55.4) = √1.263538 = 1.124072; n_d = 2600 / x = 2313.02 rpm
    assert scale_factor(70.0, 55.4) == pytest.approx(1.124072, rel=1e-6)
    assert scale_engine(70.0, 55.4, 2600.0).rated_speed_rpm == pytest.approx(2313.02, abs=0.01)
    # generator 50 kW from the 80 kW EM: x = 0.790569; 10 000 / x = 12 649 rpm; 0.625 × 280 = 175 N m
    gen = scale_machine(50.0, 80.0, 10_000.0, 280.0)
    assert gen.max_speed_rpm == pytest.approx(12_649.11, abs=0.01)
    assert gen.max_torque_nm == pytest.approx(175.0)
    # the reference itself is unchanged
    em = scale_machine(80.0, 80.0, 10_000.0, 280.0)
    assert (em.max_speed_rpm, em.max_torque_nm) == (10_000.0, 280.0)


# -------------------------------------------------------------------------------- configuration
@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"gear_ratio": 0.0}, "gear_ratio"),
        ({"battery_kwh": -10.0}, "battery_kwh"),
        ({"ice_kw": float("nan")}, "ice_kw"),
        ({"em_kw": 0}, "em_kw"),
    ],
)
def test_config_validation(kwargs, field):
    base = {"ice_kw": 50.0, "generator_kw": 50.0, "battery_kwh": 30.0, "gear_ratio": 0.25}
    base.update(kwargs)
    with pytest.raises(ConfigError) as info:
        SeriesHybridConfig(**base)
    assert field in str(info.value)
    assert repr(next(iter(kwargs.values()))) in str(info.value)


def test_load_parameters_names_missing_key(tmp_path):
    text = (PARAMS.source and open(PARAMS.source, encoding="utf-8").read())
    bad = tmp_path / "p.yaml"
    bad.write_text("\n".join(l for l in text.splitlines() if not l.startswith("gearbox_ratio_work")))
    with pytest.raises(DataError, match="gearbox_ratio_work"):
        load_parameters(bad)
    bad.write_text(text + "\nnot_a_key: 1\n")
    with pytest.raises(DataError, match="not_a_key"):
        load_parameters(bad)


def test_parameters_aliases():
    assert PARAMS.alpha_kg_per_kwh == pytest.approx(0.265)
    # c_EE + α WC = 0.26 + 0.265 kg/kWh × 0.087 €/kg = 0.283055 €/kWh
    assert PARAMS.grid_energy_price_eur_per_kwh == pytest.approx(0.283055)


def test_ice_start_fuel():
    # 0.1 mL/kW × 55 kW × 0.85 g/mL = 4.675 g
    assert ice_start_fuel_g(SeriesHybridConfig(55.0, 55.0, 30.0, 0.25), PARAMS) == pytest.approx(4.675)


# ----------------------------------------------------------------------------- control outcomes
CONFIG = SeriesHybridConfig(ice_kw=55.4, generator_kw=55.0, battery_kwh=30.0, gear_ratio=0.3)


def test_outcomes_shapes_and_flat_order():
    out = control_outcomes(CONFIG, one_step_cycle(n=5), PARAMS)
    for name in ("fuel_g", "battery_chem_kwh", "feasible", "dissipated_kw", "ice_on", "regen_kwh", "ice_kw",
                 "battery_chem_no_regen_kwh", "feasible_no_regen", "generator_kw", "em_electric_kw"):
        assert getattr(out, name).shape == (5, 4, 2), name
    assert out.transition_fuel_g(1.0).shape == (5, 8, 8)
    assert CONTROL_PAIRS[:3] == ((1, "road"), (1, "work"), (2, "road"))
    assert out.ice_on[0].tolist() == [[False, False], [True, True], [True, True], [True, True]]


def test_all_electric_step_by_hand():
    # 2 m/s, 19 kW at the wheels, road gear 72: ω_EM = 2 / 0.7 × 72 = 205.71 rad/s (w_r = 0.19644)
    # shaft = 19 / 0.95 = 20 kW → T = 97.22 N m, T_r = 0.34722; Eq. 8 → η_EM = 0.89666 → 22.305 kW electric
    # c = 22.305 / 30 = 0.74350 → η_dis = 1 − 0.018290 + 0.001234 = 0.98294 → 22.692 kW → 0.0063034 kWh in 1 s
    out = control_outcomes(CONFIG, one_step_cycle(), PARAMS)
    assert out.em_electric_kw[0, 0, 0] == pytest.approx(22.3051, abs=1e-3)
    assert out.battery_chem_kwh[0, 0, 0] == pytest.approx(0.0063034, rel=1e-4)
    assert out.fuel_g[0, 0, 0] == 0.0
    assert out.feasible[0, 0, 0]


def test_ice_best_point_step():
    # u1 = 2: P_ICE = 0.75428 × 0.88135 × 55.4 = 36.830 kW at η 0.37448 → 36.830 / (0.37448 × 44) = 2.2352 g/s
    out = control_outcomes(CONFIG, one_step_cycle(), PARAMS)
    assert out.ice_kw[0, 1, 0] == pytest.approx(36.830, abs=1e-3)
    assert out.fuel_g[0, 1, 0] == pytest.approx(2.2352, abs=1e-3)
    # battery = EM electric − generator electric (no hydraulics here)
    assert out.battery_kw[0, 1, 0] == pytest.approx(out.em_electric_kw[0, 1, 0] - out.generator_kw[0, 1, 0])
    # u1 = 3 runs at rated power, μ_p(1) μ_n(1) η_o = 0.82 × 0.961 × 0.38 = 0.29945
    assert out.ice_kw[0, 2, 0] == pytest.approx(55.4)
    assert out.fuel_g[0, 2, 0] == pytest.approx(55.4 / (0.29945 * 44.0), rel=1e-4)


def test_load_following_supplies_the_bus_load():
    cycle = one_step_cycle(traction_kw=19.0, hydraulic_kw=4.75)  # hydraulics 4.75 / 0.95 = 5 kW on the bus
    out = control_outcomes(CONFIG, cycle, PARAMS)
    load = out.em_electric_kw[0, 3, 0] + 5.0
    assert out.generator_kw[0, 3, 0] == pytest.approx(load, rel=1e-6)
    assert out.battery_kw[0, 3, 0] == pytest.approx(0.0, abs=1e-6)
    assert out.feasible[0, 3, 0]
    # zero load → idle, no fuel (Eq. 5 at zero power; idle fuel parameter is 0)
    idle = control_outcomes(CONFIG, one_step_cycle(traction_kw=0.0), PARAMS)
    assert idle.ice_kw[0, 3, 0] == 0.0 and idle.fuel_g[0, 3, 0] == 0.0 and idle.ice_on[0, 3, 0]


def test_discharge_limit_5c():
    # 10 kWh battery: 5C = 50 kW at the terminals. All-electric at 2 m/s, road gear.
    small = SeriesHybridConfig(55.4, 55.0, 10.0, 0.3)
    out = control_outcomes(small, DutyCycle(
        time_s=np.arange(2.0), speed_m_s=np.full(2, 5.0), traction_kw=np.array([40.0, 60.0]),
        pto_kw=np.zeros(2), hydraulic_kw=np.zeros(2), operation=np.array(["a", "b"])), PARAMS)
    bat = out.battery_kw[:, 0, 0]
    assert bat[0] < 50.0 < bat[1]
    assert out.feasible[:, 0, 0].tolist() == [True, False]


def test_charge_limit_2c_dissipation():
    # 10 kWh: 2C = 20 kW charge. u1 = 3 makes ≈ 51 kW electric with a 1 kW wheel load → dissipation
    small = SeriesHybridConfig(55.4, 55.0, 10.0, 0.3)
    out = control_outcomes(small, one_step_cycle(traction_kw=1.0), PARAMS)
    gen, load = out.generator_kw[0, 2, 0], out.em_electric_kw[0, 2, 0]
    assert out.battery_kw[0, 2, 0] == pytest.approx(-20.0)
    assert out.dissipated_kw[0, 2, 0] == pytest.approx(gen - load - 20.0)
    assert out.dissipated_kw[0, 0, 0] == 0.0 and out.dissipated_kw[0, 3, 0] == 0.0
    # the charge efficiency at 2C applies: stored = 20 × 0.95194 / 3600 kWh
    assert out.battery_chem_kwh[0, 2, 0] == pytest.approx(-20.0 * 0.95194 / 3600.0, rel=1e-6)


def test_regeneration_variants():
    out = control_outcomes(CONFIG, one_step_cycle(traction_kw=-10.0), PARAMS)
    # −10 kW at the wheels → −9.5 kW at the EM shaft → charges the battery only in the regen variant
    assert out.em_electric_kw[0, 0, 0] < 0.0
    assert out.battery_chem_kwh[0, 0, 0] < 0.0
    assert out.battery_chem_no_regen_kwh[0, 0, 0] == 0.0
    assert out.regen_kwh[0, 0, 0] == pytest.approx(-out.battery_chem_kwh[0, 0, 0])
    assert out.feasible[0, 0, 0] and out.feasible_no_regen[0, 0, 0]


def test_genset_overspeed_is_infeasible():
    # G = 0.2: ICE 55.4 kW at 2600 rpm → generator 13 000 rpm > 12 060 rpm of a 55 kW generator (u1 = 3)
    out = control_outcomes(SeriesHybridConfig(55.4, 55.0, 30.0, 0.2), one_step_cycle(), PARAMS)
    assert not out.feasible[0, 2].any()
    assert out.feasible[0, 1].all()  # 70 % speed: 9100 rpm


def test_transition_fuel_start_and_transient():
    out = control_outcomes(CONFIG, one_step_cycle(n=3), PARAMS)
    trans = out.transition_fuel_g(start_fuel_g=4.0)
    k_elec, k_best, k_max = 0, 2, 4  # (1, road), (2, road), (3, road)
    static_best = out.fuel_static_g[1, 1, 0]
    assert trans[1, k_best, k_best] == pytest.approx(static_best)
    # 1 → 2: start fuel + 0.2 × |0 − 36.83| / 55.4 of transient
    assert trans[1, k_elec, k_best] == pytest.approx(static_best * (1 + 0.2 * 36.830 / 55.4) + 4.0, rel=1e-5)
    # 3 → 2: no start, transient on |55.4 − 36.83|
    assert trans[1, k_max, k_best] == pytest.approx(static_best * (1 + 0.2 * (55.4 - 36.830) / 55.4), rel=1e-5)
    assert trans[1, k_best, k_elec] == 0.0
