"""The series-hybrid fleet powertrain (fleetsim.powertrain.series_hybrid.fleet; SPEC §12.5).

Hand-checkable tests use a powertrain with fixed rates; the DP-backed rate cache is tested on the study's
harrow load (P_field 50 kW) with the default configuration (70 kW ICE, 70 kW generator, 30 kWh, G 0.3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fleetsim.config.load import validate
from fleetsim.config.schema import SeriesHybridSpec, SystemSpec, VehicleSpec
from fleetsim.exceptions import ConfigError, PhysicsError
from fleetsim.powertrain import make_powertrain
from fleetsim.powertrain.base import Powertrain, Store
from fleetsim.powertrain.series_hybrid.fleet import (
    OperationLoad,
    OperationRates,
    SeriesHybridFleetPowertrain,
    load_trace,
    operation_rates,
    reference_farm,
    road_load_kw,
)
from fleetsim.powertrain.series_hybrid.model import default_parameters

HYBRID = VehicleSpec(powertrain="series_hybrid")


# ------------------------------------------------------------------------------------- fixed rates
def fixed_rates(name: str = "work", mean_kw: float = 50.0, cd_fuel: float = 12.0, cd_battery: float = 15.0,
                cs_fuel: float = 20.0) -> OperationRates:
    """Rates per hour at ``mean_kw``: per wheel kWh CD 0.24 L + 0.3 kWh, CS 0.4 L (with the defaults)."""
    return OperationRates(name=name, mean_wheel_kw=mean_kw, cd_fuel_l_per_h=cd_fuel, cd_battery_kwh_per_h=cd_battery,
                          cs_fuel_l_per_h=cs_fuel, cs_residual_battery_kwh_per_h=0.0, genset_l_per_kwh=0.27,
                          cd_soc_end=0.5, cs_soc_end=0.5, cd_hours=1.0, dp_seconds=0.0)


@dataclass(frozen=True)
class FixedRatesHybrid(SeriesHybridFleetPowertrain):
    """The fleet powertrain with a given rate table instead of the DP."""

    table: tuple[tuple[str | None, OperationRates], ...] = ()

    def rates(self, operation: str | None) -> OperationRates:
        table = dict(self.table)
        if operation not in table:
            raise PhysicsError(f"operation {operation!r} has no load for the series hybrid")
        return table[operation]


def fixed_hybrid(**table: OperationRates) -> FixedRatesHybrid:
    """Default spec: battery window 30 kWh × (1.0 − 0.5) = 15 kWh, usable fuel 130 L × 0.9 = 117 L."""
    rows = tuple((None if k == "road" else k, v) for k, v in table.items()) or (("work", fixed_rates()),)
    return FixedRatesHybrid(spec=SeriesHybridSpec(), loads={}, params=default_parameters(), table=rows)


def test_protocol_and_full_store() -> None:
    pt = fixed_hybrid()
    assert isinstance(pt, Powertrain) and pt.kind == "series_hybrid"
    assert pt.full_store() == Store(battery_kwh=15.0, fuel_l=117.0)  # 30 × 0.5; 130 − 13


def test_capacity_charge_depleting_then_sustaining() -> None:
    pt = fixed_hybrid()
    # CD until the 15 kWh are gone: 15 / 0.3 = 50 kWh at the wheels for 50 × 0.24 = 12 L;
    # then CS on the other 105 L: 105 / 0.4 = 262.5 kWh → 312.5 kWh
    assert pt.wheel_capacity_kwh(pt.full_store(), "work") == pytest.approx(312.5, rel=1e-12)
    # battery at the CD limit: CS only, 101 / 0.4 = 252.5 kWh
    assert pt.wheel_capacity_kwh(Store(0.0, 101.0), "work") == pytest.approx(252.5, rel=1e-12)
    # fuel runs out while depleting: 6 L / 0.24 = 25 kWh, nothing left for CS
    assert pt.wheel_capacity_kwh(Store(15.0, 6.0), "work") == pytest.approx(25.0, rel=1e-12)


def test_draw_splits_at_the_cd_limit() -> None:
    pt = fixed_hybrid()
    # 60 kWh: 50 kWh CD (12 L, 15 kWh) + 10 kWh CS (4 L)
    store, draw = pt.draw(pt.full_store(), 60.0, "work")
    assert draw.battery_kwh == 15.0  # the battery is emptied exactly, not to rounding
    assert draw.fuel_l == pytest.approx(16.0, rel=1e-12)
    assert store.battery_kwh == 0.0 and store.fuel_l == pytest.approx(101.0, rel=1e-12)
    # 20 kWh within CD: 6 kWh of battery, 4.8 L
    store, draw = pt.draw(pt.full_store(), 20.0, "work")
    assert (draw.battery_kwh, draw.fuel_l) == pytest.approx((6.0, 4.8), rel=1e-12)
    assert pt.draw(store, 0.0, "work") == (store, type(draw)())


def test_non_depleting_cd_keeps_the_battery() -> None:
    # a CD solution that used no battery (a light load): the hybrid runs at its CD fuel rate, battery untouched
    pt = fixed_hybrid(work=fixed_rates(cd_battery=0.0, cd_fuel=10.0))
    assert pt.wheel_capacity_kwh(pt.full_store(), "work") == pytest.approx(117.0 / 0.2, rel=1e-12)  # 10 L/h / 50 kW
    store, draw = pt.draw(pt.full_store(), 100.0, "work")
    assert draw.battery_kwh == 0.0 and draw.fuel_l == pytest.approx(20.0, rel=1e-12)


def test_tank_dry_and_unknown_operation_raise() -> None:
    pt = fixed_hybrid()
    # the reserve (13 L) carries 13 / 0.4 = 32.5 kWh beyond the capacity; 40 kWh more empties the tank
    with pytest.raises(PhysicsError, match="tank dry"):
        pt.draw(pt.full_store(), 312.5 + 40.0, "work")
    store, _ = pt.draw(pt.full_store(), 312.5 + 30.0, "work")  # into the reserve, not beyond
    assert store.fuel_l == pytest.approx(-12.0, rel=1e-9)
    with pytest.raises(PhysicsError, match="'plough'"):
        pt.wheel_capacity_kwh(pt.full_store(), "plough")


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0.0, 60.0), st.sampled_from(["work", "road"])), min_size=1, max_size=12))
def test_draws_balance_the_store(steps) -> None:
    # property: what the draws took is exactly what left the store, for any sequence of draws
    pt = fixed_hybrid(work=fixed_rates(), road=fixed_rates("road", mean_kw=31.5, cd_fuel=10.0, cd_battery=0.3, cs_fuel=10.1))
    store = pt.full_store()
    took_b = took_f = 0.0
    for wheel, op in steps:
        op = None if op == "road" else op
        if wheel > pt.wheel_capacity_kwh(store, op):
            break
        store, draw = pt.draw(store, wheel, op)
        took_b += draw.battery_kwh
        took_f += draw.fuel_l
        assert store.battery_kwh >= 0.0 and draw.battery_kwh >= 0.0 and draw.fuel_l >= 0.0
    assert took_b == pytest.approx(15.0 - store.battery_kwh, rel=1e-12, abs=1e-9)
    assert took_f == pytest.approx(117.0 - store.fuel_l, rel=1e-12, abs=1e-9)


# ------------------------------------------------------------------------------------- loads and traces
def test_reference_loads_are_the_study_operations() -> None:
    pt = SeriesHybridFleetPowertrain.from_spec(HYBRID)
    assert set(pt.loads) == {None, "cultivate", "fertilise", "harrow", "plough", "roll", "sow", "spray"}
    harrow = pt.loads["harrow"]
    # SPEC §5: P_field = 50 kW at P_V 50 kW; F_nt v = 5938.9 N × 5/3.6 m/s = 8.25 kW, the rest is the implement
    assert harrow.mean_wheel_kw == pytest.approx(50.0, rel=1e-9)
    assert harrow.mean_wheel_kw - harrow.spread_kw == pytest.approx(8.2485, abs=1e-3)
    assert (harrow.spread_pct, harrow.speed_kmh) == (30.0, 5.0)
    assert pt.loads["roll"].mean_wheel_kw == pytest.approx(18.5, abs=0.05)  # capped width, SPEC §5 table
    # road: (0.1 × 3200 × 9.81 + ½ 1.225 × 0.9 × 2 × (35/3.6)²) × 35/3.6 / 1000 = (3139.2 + 104.2) × 9.7222 / 1000
    assert road_load_kw(reference_farm(), HYBRID) == pytest.approx(31.533, abs=1e-3)
    assert isinstance(make_powertrain(HYBRID), SeriesHybridFleetPowertrain)


def test_load_trace_mean_spread_and_seed() -> None:
    load = OperationLoad("harrow", mean_wheel_kw=50.0, spread_kw=41.75, spread_pct=30.0, speed_kmh=5.0)
    a = load_trace(load, seed=0)
    assert len(a) == 3600 and a.dt_s == 1.0
    assert a.traction_kw.mean() == pytest.approx(50.0, rel=1e-12)  # mean restored exactly
    d = (a.traction_kw - 8.25) / 41.75 - 1.0
    # sd r/2 = 0.15 before clipping at ±0.3 (about 5 % clipped) — sample sd of 3600 correlated steps within 0.02
    assert 0.12 < d.std() < 0.16
    assert np.abs(d).max() <= 0.3 + abs(d.mean()) + 0.02  # the mean shift after clipping is small
    np.testing.assert_array_equal(a.speed_m_s, 5.0 / 3.6)
    assert np.array_equal(load_trace(load, seed=0).traction_kw, a.traction_kw)
    assert not np.array_equal(load_trace(load, seed=1).traction_kw, a.traction_kw)
    flat = load_trace(OperationLoad("spray", 50.0, 41.75, 0.0, 5.0), seed=0)
    np.testing.assert_array_equal(flat.traction_kw, 50.0)


# ------------------------------------------------------------------------------------- the DP rate cache
def test_rate_cache_cd_draws_battery_cs_keeps_soc() -> None:
    pt = SeriesHybridFleetPowertrain.from_spec(HYBRID)
    r = pt.rates("harrow")
    assert pt.rates("harrow") is r  # solved once per (operation, configuration)
    spec = HYBRID.hybrid
    # CD from SoC 1 draws the battery (≈ 13 kWh in the hour) and saves fuel against CS
    assert r.cd_battery_kwh_per_h > 5.0 and r.cd_soc_end < 0.9
    assert r.cd_fuel_l_per_h < r.cs_fuel_l_per_h
    # CS returns to SoC 0.5 within one grid step: |ΔSoC| E_bat ≤ 0.01 × 30 kWh in the hour
    assert abs(r.cs_soc_end - spec.soc_cd_limit) <= spec.soc_step + 1e-9
    assert abs(r.cs_residual_battery_kwh_per_h) <= spec.soc_step * spec.battery_kwh + 1e-9
    # energy conservation: 50 kWh/h at the wheels needs at least 50 / (10.39 kWh/L × 0.3746) = 12.85 L/h of
    # diesel (0.85 kg/L × 44 MJ/kg / 3.6; the ICE's best efficiency) — the CS fuel cannot be below that
    assert r.cs_fuel_l_per_h > 50.0 / (0.85 * 44.0 / 3.6 * 0.3746)
    # and the battery's CD share cannot exceed what the wheels took: fuel-free energy ≤ 50 kWh/h
    assert r.cd_battery_kwh_per_h < 50.0


def test_undersized_genset_is_rejected_with_the_operation() -> None:
    # a 50 kW genset cannot sustain charge at 50 kW at the wheels (≈ 57 kW electric for the EM)
    small = VehicleSpec(powertrain="series_hybrid", hybrid=SeriesHybridSpec(ice_kw=50, generator_kw=50))
    pt = SeriesHybridFleetPowertrain.from_spec(small)
    with pytest.raises(PhysicsError, match=r"ICE 50 kW.*'harrow'.*charge-sustaining"):
        operation_rates(pt.spec, pt.loads["harrow"])


# ------------------------------------------------------------------------------------- bad configuration
def hybrid_system(hybrid: dict | None = None, supply: dict | None = None, **vehicle) -> dict:
    v = {"powertrain": "series_hybrid", **vehicle}
    if hybrid is not None:
        v["hybrid"] = hybrid
    return {"name": "H", "vehicles": v, "energy_supply": supply or {"kind": "pump_and_charger"}}


@pytest.mark.parametrize(
    ("data", "field", "words"),
    [
        (hybrid_system({"battery_kwh": -1}), "vehicles.hybrid.battery_kwh", "greater than 0"),
        (hybrid_system({"gear_ratio": 0}), "vehicles.hybrid.gear_ratio", "greater than 0"),
        (hybrid_system({"reserve_fraction": 1.0}), "vehicles.hybrid.reserve_fraction", "less than 1"),
        (hybrid_system({"soc_cd_limit": 0.1}), "vehicles.hybrid", "soc_cd_limit"),
        (hybrid_system({"soc_step": 0.007}), "vehicles.hybrid", "soc_step"),
        (hybrid_system({"soc_cd_limit": 0.6, "soc_max": 0.6}), "vehicles.hybrid", "below soc_max"),
        (hybrid_system({"ice_kw": 70, "colour": "red"}), "vehicles.hybrid.colour", "unknown key"),
        (hybrid_system(battery={"rated_kwh": 50}), "vehicles", "under 'hybrid'"),
        (hybrid_system(supply={"kind": "pump"}), "(top level)", "'pump_and_charger'"),
        ({"name": "D", "vehicles": {"powertrain": "diesel", "hybrid": {}}, "energy_supply": {"kind": "pump"}},
         "vehicles", "no 'hybrid'"),
        ({"name": "E", "vehicles": {"powertrain": "battery_electric"}, "energy_supply": {"kind": "pump_and_charger"}},
         "(top level)", "not 'pump_and_charger'"),
    ],
)
def test_bad_config_names_the_field(data: dict, field: str, words: str) -> None:
    with pytest.raises(ConfigError) as err:
        validate(SystemSpec, data, "fleet.yaml")
    assert err.value.field == field
    assert words in str(err.value) and "fleet.yaml" in str(err.value)


def test_bad_supply_names_the_field() -> None:
    with pytest.raises(ConfigError) as err:
        validate(SystemSpec, hybrid_system(supply={"kind": "pump_and_charger", "chargers": -1}), "fleet.yaml")
    assert err.value.field.startswith("energy_supply") and err.value.field.endswith("chargers")


def test_defaults() -> None:
    s = validate(SystemSpec, hybrid_system(), "fleet.yaml")
    h = s.vehicles.hybrid
    assert (h.ice_kw, h.generator_kw, h.battery_kwh, h.gear_ratio, h.em_kw) == (70.0, 70.0, 30.0, 0.3, 80.0)
    assert (h.tank_l, h.reserve_l, h.soc_cd_limit, h.soc_max) == (130.0, 13.0, 0.5, 1.0)
    assert s.energy_supply.chargers == 0 and s.energy_supply.pumps == 1
    assert s.vehicles.battery is None and s.vehicles.diesel is None


def test_bind_takes_another_farms_operations() -> None:
    # L2020 Table A.2 as printed, fixed widths: the harrow draws 13.9 kW (SPEC §5), so P_field = 8.25 + 13.9
    from fleetsim.config.schema import FarmSpec

    ref = reference_farm()
    farm = FarmSpec(**{**ref.model_dump(), "implements": "lagnelov2020_table_a2.csv", "width_rule": "fixed"})
    pt = SeriesHybridFleetPowertrain.from_spec(HYBRID).bind(farm, HYBRID)
    assert pt.loads["harrow"].mean_wheel_kw == pytest.approx(8.2485 + 13.9, abs=0.05)
    assert pt.loads["harrow"].spread_pct == 30.0
    assert pt.spec == HYBRID.hybrid
