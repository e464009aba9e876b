"""Table 6 cost/volume functions, Eq. 20, and the references of PE2024 §3.1.1 / §3.2.2 (Eq. 1, CO₂)."""

from __future__ import annotations

import pytest

from fleetsim.powertrain.series_hybrid import costs, references
from fleetsim.powertrain.series_hybrid.model import SeriesHybridConfig, load_parameters

PARAMS = load_parameters()
CONFIG = SeriesHybridConfig(ice_kw=50.0, generator_kw=50.0, battery_kwh=30.0, gear_ratio=0.25)  # EM 80 kW


def test_table6_volumes_hand_example():
    # V_ICE = 50 / 300 = 0.166667; V_GEN = (50/10 + 50/13.4) / 1000 = (5 + 3.731343) / 1000 = 0.008731
    # V_EM = (8 + 5.970149) / 1000 = 0.013970; V_BAT = 30 / 240 = 0.125  → total 0.314368 m³
    assert costs.ice_volume_m3(50.0, PARAMS) == pytest.approx(0.166667, abs=1e-6)
    assert costs.machine_volume_m3(50.0, PARAMS) == pytest.approx(0.008731, abs=1e-6)
    assert costs.machine_volume_m3(80.0, PARAMS) == pytest.approx(0.013970, abs=1e-6)
    assert costs.battery_volume_m3(30.0, PARAMS) == pytest.approx(0.125)
    assert costs.hybrid_volume_m3(CONFIG, PARAMS) == pytest.approx(0.314368, abs=1e-6)


def test_table6_costs_and_eq20_hand_example():
    # ICE 75 × 50 = 3750; GEN 15 × 50 + 200 = 950; EM 1.3 × (15 × 80 + 200) = 1820; BAT 190 × 30 = 5700
    assert costs.ice_cost_eur(50.0, PARAMS) == pytest.approx(3750.0)
    assert costs.generator_cost_eur(50.0, PARAMS) == pytest.approx(950.0)
    assert costs.em_cost_eur(80.0, PARAMS) == pytest.approx(1820.0)
    assert costs.battery_cost_eur(30.0, PARAMS) == pytest.approx(5700.0)
    # Σ = 12 220 € → J_components = 12 220 / 0.30 = 40 733.33 €
    assert costs.hybrid_component_cost_eur(CONFIG, PARAMS) == pytest.approx(12_220.0)
    assert costs.hybrid_j_components_eur(CONFIG, PARAMS) == pytest.approx(40_733.333, abs=1e-3)


def test_eq1_electric_energy_and_battery():
    # 58.31 L × 0.85 kg/L × 44 MJ/kg × 0.25 / (3.6 MJ/kWh × 0.88) = 545.199 / 3.168 = 172.10 kWh
    energy = references.electric_energy_kwh(58.31, 0.85, 44.0, 0.25, 0.88)
    assert energy == pytest.approx(172.1, abs=0.05)  # the paper prints one decimal
    # 172.10 / (1 − 0.20) = 215.12 kWh (PE2024: 215 kWh); 215.12 / 240 kWh/m³ = 0.896 m³ (PE2024: 0.9 m³)
    battery = references.electric_battery_kwh(energy, 0.20)
    assert battery == pytest.approx(215.0, abs=0.5)
    assert costs.battery_volume_m3(battery, PARAMS) == pytest.approx(0.9, abs=0.01)


def test_traditional_reference():
    ref = references.traditional_reference(PARAMS)
    # components 75 × 80 / 0.17 = 35 294.12 €; control 58.31 L × 0.87 €/L × 100 d × 14 y = 71 021.58 €
    assert ref.j_components_eur == pytest.approx(35_294.12, abs=0.01)
    assert ref.j_control_eur == pytest.approx(71_021.58, abs=0.01)
    assert ref.j_total_eur == pytest.approx(106_315.70, abs=0.01)
    # CO₂ 58.31 × 2.624 kg × 1400 d = 214.21 t
    assert ref.co2_t_lifetime == pytest.approx(214.2076, abs=1e-3)
    assert ref.fuel_l_per_day == 58.31 and ref.grid_kwh_per_day == 0.0


def test_electric_reference():
    ref = references.electric_reference(PARAMS)
    # grid = 172.0955 / 0.86 = 200.111 kWh/day; price 0.26 + 0.265 × 0.087 = 0.283055 €/kWh
    assert ref.grid_kwh_per_day == pytest.approx(200.111, abs=1e-3)
    assert ref.j_control_eur == pytest.approx(200.111 * 0.283055 * 1400, rel=1e-5)
    # components (1820 + 190 × 215.119) / 0.50 = (1820 + 40 872.7) / 0.5 = 85 385.4 €
    assert ref.j_components_eur == pytest.approx(85_385.4, abs=0.1)
    # CO₂ 200.111 kWh × 0.265 kg/kWh × 1400 d = 74.24 t
    assert ref.co2_t_lifetime == pytest.approx(74.241, abs=1e-3)
    assert ref.volume_m3 > PARAMS.volume_allowed_m3  # technically infeasible, as PE2024 says


def test_co2_helpers():
    # 10 L × 2.624 = 26.24 kg; 100 kWh × 0.265 = 26.5 kg; per day × 1400 d / 1000 = 73.836 t
    assert references.diesel_co2_kg(10.0, PARAMS) == pytest.approx(26.24)
    assert references.grid_co2_kg(100.0, PARAMS) == pytest.approx(26.5)
    assert references.lifetime_co2_t(10.0, 100.0, PARAMS) == pytest.approx((26.24 + 26.5) * 1.4)
    assert references.grid_energy_kwh(86.0, PARAMS) == pytest.approx(100.0)
