"""Cost of ownership (A2024 Eq. 30–38, B2022 Capex and Table 2): hand calculations and B2022's printed tables."""

from __future__ import annotations

import numpy as np
import pytest

from fleetsim.economics import (
    battery_replacement_cost,
    battery_replacements,
    capex_b2022,
    co2_kg,
    cost_per_useful_work,
    energy_cost,
    housing_cost,
    infrastructure_cost,
    insurance_cost,
    lubricant_cost,
    price_path,
    purchase_price,
    repair_factor_hybrid,
    repair_maintenance_cost,
    resale_value,
)

#: A2024 Table IV
A2024 = {"engine_per_kw": 128.0, "motor_per_kw": 40.0, "battery_per_kwh": 200.0, "glider_per_kw": 5 * 128.0,
         "sales_tax": 0.085}


def test_b2022_table2_cost_per_unit_useful_work():
    """B2022 Table 2: diesel 0.9 €/L, 0.83 kg/L, 43.1 MJ/kg at efficiency 0.4 → 63 €/GJ; electricity 0.16 €/kWh
    at 0.85 → 52 €/GJ (printed to the €/GJ, so ±0.5)."""
    assert cost_per_useful_work(0.9, 0.83 * 43.1, 0.4) == pytest.approx(63, abs=0.5)
    assert cost_per_useful_work(0.16, 3.6, 0.85) == pytest.approx(52, abs=0.5)


@pytest.mark.parametrize(("engine_kw", "battery_kwh", "motor_rated_kw", "motor_per_kw", "pe_peak_kw", "printed"), [
    # orchard, Hyb. mix: the 55-kW engine of §IV-D; EM 40 €/kW for the orchard tractor (§VI-A-3)
    (55.0, 21, 9, 40.0, 22, 15_233),
    # row crop medium, R = 0.86 of the conventional engine (35,018 € / 200 €/kW)
    (0.86 * 35_018 / 200, 24, 26, 30.0, 66, 36_433),
    # row crop heavy, R = 0.92 of 42,022 € / 200 €/kW
    (0.92 * 42_022 / 200, 14, 14, 30.0, 51, 42_658),
])
def test_b2022_table4_capex_composition(engine_kw, battery_kwh, motor_rated_kw, motor_per_kw, pe_peak_kw, printed):
    """B2022 Table 4 hybrid Capex from its printed specs at the "standard" prices (ICE 200 €/kW, battery 150 €/kWh,
    EM 40 or 30 €/kW rated, power electronics 30 €/kW peak). The specs are printed to the whole kWh and kW, so the
    tolerance is what that rounding can move: ±0.5 kWh × 150 + ±0.5 kW × the EM price + ±0.5 kW × 30."""
    capex = capex_b2022(engine_kw, battery_kwh, motor_rated_kw, pe_peak_kw, engine_per_kw=200.0, battery_per_kwh=150.0,
                        motor_per_kw=motor_per_kw, converter_per_kw=30.0)
    assert abs(capex - printed) <= 0.5 * 150 + 0.5 * motor_per_kw + 0.5 * 30


def test_b2022_conventional_capex_is_the_engine_alone():
    assert capex_b2022(175.09, 0, 0, 0, engine_per_kw=200, battery_per_kwh=150, motor_per_kw=30,
                       converter_per_kw=30) == pytest.approx(35_018)


def test_a2024_purchase_price_eq30_by_hand():
    # a 70-hp (52.2 kW) diesel: (1 + 8.5 %) × (128 + 5 × 128) $/kW × 52.2 kW
    assert purchase_price(52.2, 0, 0, **A2024) == pytest.approx(1.085 * 768 * 52.2)
    # an electric one: motor 52.2 kW at 40 $/kW + a 100-kWh battery at 200 $/kWh + the glider on 52.2 kW
    assert purchase_price(0, 52.2, 100, **A2024) == pytest.approx(1.085 * (40 * 52.2 + 200 * 100 + 640 * 52.2))
    # a hybrid: the engine on its own power, the motor on its own, the glider on their sum (SPEC §18)
    hybrid = purchase_price(30, 22.2, 20, **A2024)
    assert hybrid == pytest.approx(1.085 * (128 * 30 + 40 * 22.2 + 200 * 20 + 640 * 52.2))


def test_infrastructure_eq31_is_piecewise_linear_per_kw():
    charger = ([1.4, 50.0], [0.0, 400.0])  # (a made-up charger curve for the arithmetic)
    upgrade = ([1.4, 7.2, 50.0], [0.0, 1315.0, 586.0])  # A2024 §III-B: 1315 $/kW at Level 2, 586 $/kW from 50 kW
    assert infrastructure_cost(50.0, *charger, *upgrade) == pytest.approx((400 + 586) * 50)
    mid = 7.2 + (50 - 7.2) / 2
    assert infrastructure_cost(mid, *charger, *upgrade) == pytest.approx(
        (400 * (mid - 1.4) / 48.6 + (1315 + 586) / 2) * mid)
    assert infrastructure_cost(100.0, *charger, *upgrade) == pytest.approx((400 + 586) * 100)  # flat beyond 50 kW
    assert infrastructure_cost(0.0, *charger, *upgrade) == 0.0


def test_energy_cost_eq32_with_flat_and_growing_prices():
    flat = price_path(1.2, 15)
    assert energy_cost(flat, 3000.0) == pytest.approx(15 * 1.2 * 3000)
    growing = price_path(1.0, 3, 0.03)  # scenario B: +3 % a year
    assert growing.tolist() == pytest.approx([1.0, 1.03, 1.0609])
    assert energy_cost(growing, 100.0) == pytest.approx(309.09)
    # one price path per row: vectorised over scenarios
    both = price_path(np.array([1.0, 2.0]), 2)
    assert energy_cost(both, 10.0).tolist() == [20.0, 40.0]


def test_other_costs_table_iv_by_hand():
    c0 = 50_000.0
    assert housing_cost(c0, 15, 0.002) == pytest.approx(15 * 0.002 * c0)
    assert insurance_cost(c0, 15, 0.0025) == pytest.approx(15 * 0.0025 * c0)
    assert lubricant_cost(20_000.0, 0.1) == pytest.approx(2_000.0)
    # Eq. 35: C_0 k1 (n T / 1000)^k2 = 50,000 × 0.0069 × (15 × 500 / 1000)² = 19,406.25
    assert repair_maintenance_cost(c0, 15, 500, k1=0.0069, k2=2) == pytest.approx(19_406.25)
    # Eq. 36: k_e × the diesel's; the hybrid linear in γ_e (SPEC §18)
    assert repair_maintenance_cost(c0, 15, 500, k1=0.0069, k2=2, factor=0.625) == pytest.approx(0.625 * 19_406.25)
    assert repair_factor_hybrid(np.array([0.0, 0.5, 1.0]), 0.625).tolist() == pytest.approx([1.0, 0.8125, 0.625])
    # Eq. 38: −C_0 (0.981 − 0.093 √15 − 0.0058 √500)²
    expected = -c0 * (0.981 - 0.093 * 15 ** 0.5 - 0.0058 * 500 ** 0.5) ** 2
    assert resale_value(c0, 15, 500, 0.981, 0.093, 0.0058) == pytest.approx(expected)
    assert resale_value(c0, 15, 500, 0.981, 0.093, 0.0058) < 0  # revenue


def test_battery_replacement_eq37():
    assert battery_replacements(np.array([0, 1499, 1500, 2999, 3000]), 1500).tolist() == [0, 0, 1, 1, 2]
    # one replacement: k_midlife × c_bat × E_bat = 0.5 × 200 × 100
    assert battery_replacement_cost(1600, 1500, 100, 200, 0.5) == pytest.approx(10_000)
    assert battery_replacement_cost(1000, 1500, 100, 200, 0.5) == 0.0
    with pytest.raises(ValueError, match="cycles per battery"):
        battery_replacements(10, 0)


def test_co2_b2022_factors_by_hand():
    # 100 L at 0.83 kg/L × 3.92 + 1000 kWh × 0.33 + 20 kWh of battery × 100
    got = co2_kg(100.0, 1000.0, 20.0, kg_per_kg_diesel=3.92, diesel_density_kg_per_l=0.83, kg_per_kwh_grid=0.33,
                 kg_per_kwh_battery=100.0)
    assert got == pytest.approx(100 * 0.83 * 3.92 + 330 + 2000)
