"""B2022's study engine (issue 14, part 5): a sized variant respects its own sizing rules, the orchard's modes use
the machine as §V-C says, and the pricing is Eq. 7 and the Capex of the compared elements by hand."""

from __future__ import annotations

import math

import pytest

from fleetsim.economics import life_cycle_cost, present_value_factor
from fleetsim.powertrain.parallel_hybrid.cycles import (
    RPM_TO_RAD_S,
    calibrated_efficiency,
    tractor_cycles,
)
from fleetsim.powertrain.parallel_hybrid.simulate import Engine
from fleetsim.powertrain.parallel_hybrid.sizing import capacity_for
from fleetsim.powertrain.parallel_hybrid.study import design_variant, price_variant
from fleetsim.refdata.parallel_hybrid import default_tractors

TRACTORS = default_tractors()
PRICES = {"engine_per_kw": 200.0, "battery_per_kwh": 150.0, "motor_per_kw": 30.0, "converter_per_kw": 30.0,
          "diesel_per_l": 0.9, "electricity_per_kwh": 0.16, "discount_rate": 0.08, "service_life_h": 10_000.0,
          "co2_per_kg_diesel": 3.92, "diesel_density": 0.83, "co2_per_kwh_grid": 0.33, "co2_per_kwh_battery": 100.0}


@pytest.fixture(scope="module")
def medium():
    return design_variant(TRACTORS, "row_crop_medium", "R=0.86", 0.86 * 175.0, "boost")


def test_a_sized_variant_fits_every_operation_in_its_battery(medium):
    tractor = TRACTORS.tractors["row_crop_medium"]
    cycles = tractor_cycles(TRACTORS, "row_crop_medium")
    eta = calibrated_efficiency(tractor, cycles, TRACTORS)
    engine = Engine(175.0, tractor.rated_speed_rpm * RPM_TO_RAD_S, 0.86, eta)
    assert medium.engine_kw == pytest.approx(150.5)
    for cyc, op in zip(cycles, medium.operations, strict=True):
        need, _ = capacity_for(cyc, engine, op.t_llim_nm)
        assert need <= medium.battery_kwh * (1 + 1e-6), op.operation  # Fig. 9's rule
        assert op.k_h == 1.0 and not op.electric_only  # the row crop tractors keep k_H = 1 (§V-A)
    assert 0.0 < medium.em_rated_kw <= medium.em_peak_kw
    assert medium.em_rated_nm <= medium.em_peak_nm
    assert sum(o.share for o in medium.operations) == pytest.approx(1.0)


def test_the_orchard_modes_use_the_machine_as_section_vc_says():
    hyb1 = design_variant(TRACTORS, "orchard", "hyb1", 55.0, "boost")
    hyb2 = design_variant(TRACTORS, "orchard", "hyb2", 55.0, "max_electric", battery_kwh=hyb1.battery_kwh)
    mix = design_variant(TRACTORS, "orchard", "mix", 55.0, "mix", battery_kwh=hyb1.battery_kwh)
    assert hyb2.battery_kwh == mix.battery_kwh == hyb1.battery_kwh  # one battery, sized by hybrid 1
    by_op = {v: {o.operation: o for o in d.operations} for v, d in (("1", hyb1), ("2", hyb2), ("mix", mix))}
    assert by_op["2"]["plant lifting plow"].electric_only and by_op["2"]["tying machine"].electric_only
    assert not by_op["mix"]["plant lifting plow"].electric_only and by_op["mix"]["tying machine"].electric_only
    assert not any(o.electric_only for o in hyb1.operations)
    # purely electric running moves energy from diesel to the grid
    tying1, tying2 = by_op["1"]["tying machine"], by_op["2"]["tying machine"]
    assert tying2.fuel_l_per_h < tying1.fuel_l_per_h and tying2.grid_kwh_per_h > tying1.grid_kwh_per_h
    for mode in ("2", "mix"):
        for name in ("atomizer", "grape harvester"):
            assert 0.0 < by_op[mode][name].k_h <= 1.0


def test_pricing_by_hand(medium):
    cost = price_variant(medium, 175.0, **PRICES)
    capex = (200 * medium.engine_kw + 150 * medium.battery_kwh + 30 * medium.em_rated_kw
             + 30 * medium.converter_peak_kw)
    assert cost.capex_eur == pytest.approx(capex)
    assert cost.conventional_capex_eur == pytest.approx(200 * 175)
    hours = 850.0
    assert cost.opex_eur_per_year == pytest.approx(hours * (medium.fuel_l_per_h * 0.9 + medium.grid_kwh_per_h * 0.16))
    assert cost.conventional_opex_eur_per_year == pytest.approx(hours * medium.conventional_fuel_l_per_h * 0.9)
    years = 10_000 / hours
    assert cost.lcc_eur == pytest.approx(capex + cost.opex_eur_per_year * float(present_value_factor(0.08, years)))
    if 0 < cost.payback_years < math.inf:  # at the payback time the two LCCs meet (Eq. 7)
        n = cost.payback_years
        assert float(life_cycle_cost(capex, cost.opex_eur_per_year, 0.08, n)) == pytest.approx(
            float(life_cycle_cost(200 * 175, cost.conventional_opex_eur_per_year, 0.08, n)))
    co2 = (medium.fuel_l_per_h * 10_000 * 0.83 * 3.92 + medium.grid_kwh_per_h * 10_000 * 0.33
           + medium.battery_kwh * 100) / 1000
    assert cost.co2_t == pytest.approx(co2)
