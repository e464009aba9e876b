"""Tests of the soil water balance (SPEC §4.3; L2020 Eq. 3).

Hand calculations show their arithmetic. Tolerances: 1e-12 relative for formulas evaluated in the same
floating-point order as the hand calculation; 1e-6 absolute where the hand value is rounded to the digits
written in the comment.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fleetsim.physics.soil as soil_module
from fleetsim.exceptions import ConfigError, PhysicsError, WaterBalanceError
from fleetsim.physics.soil import soil_water_balance
from fleetsim.physics.soil_fluxes import (
    RUNOFF_RETENTION_LIMIT_MM,
    crop_stage_factor,
    drainage_mm_per_h,
    evapotranspiration_mm_per_h,
    moisture_factor,
    runoff_mm_per_h,
    thornthwaite_exponent,
    thornthwaite_potential_et_mm_per_month,
    wetness_factor,
)
from fleetsim.physics.soil_parameters import SoilParameters
from fleetsim.refdata.soils import get_soil
from fleetsim.weather.dataset import WeatherSeason
from fleetsim.weather.stats import season_water_balance

SOIL_NAMES = ("clay_loam", "loam", "sandy_loam")


@pytest.fixture()
def clay_loam() -> SoilParameters:
    return get_soil("clay_loam")


# ----------------------------------------------------------------------------------------- soil constants
@pytest.mark.parametrize(
    ("name", "fc_mm", "sat_mm", "pwp_mm", "plastic_mm"),
    [
        # clay loam, ×3.3 (300 mm × 1.1 g/cm³ / 100): 27.2×3.3 = 89.76, 46×3.3 = 151.8, 17×3.3 = 56.1,
        # 28.3×3.3 = 93.39 — SPEC §4.3's table.
        ("clay_loam", 89.76, 151.8, 56.1, 93.39),
        # loam, ×3.3: 25.7→84.81, 49.1→162.03, 14→46.2, 27.5→90.75
        ("loam", 84.81, 162.03, 46.2, 90.75),
        # sandy loam, ×3.6 (density 1.2): 25.5→91.8, 46.2→166.32, 12.5→45.0, 30.5→109.8
        ("sandy_loam", 91.8, 166.32, 45.0, 109.8),
    ],
)
def test_soil_percent_to_mm(name: str, fc_mm: float, sat_mm: float, pwp_mm: float, plastic_mm: float) -> None:
    soil = get_soil(name)
    assert soil.depth_mm == 300.0
    for got, want in (
        (soil.field_capacity_mm, fc_mm),
        (soil.saturation_mm, sat_mm),
        (soil.wilting_point_mm, pwp_mm),
        (soil.plastic_limit_mm, plastic_mm),
    ):
        assert got == pytest.approx(want, rel=1e-12)


def test_drainage_exponent_clay_loam(clay_loam: SoilParameters) -> None:
    # b = ln(21.3/0.5) / ln(46/27.2) = ln(42.6) / ln(1.691176) = 3.751854 / 0.525424 = 7.1406 (SPEC: 7.14)
    assert clay_loam.drainage_exponent == pytest.approx(7.1406, abs=5e-5)
    assert round(clay_loam.drainage_exponent, 2) == 7.14


# ----------------------------------------------------------------------------------------- runoff
def test_runoff_positive_hand_calculation() -> None:
    # clay loam (PWP 17 %), P = 5 mm/h, m = 150 mm:
    # I_m = 150 − 3×17 = 99; Q_p = 24×5 = 120 mm/d
    # retention 615 − 2.85×99 = 332.85; denominator 120 + 529 − 2.44×99 = 407.44
    # Q_r = (120 − 120 × 332.85/407.44) / 24 = 5 × (1 − 0.8169301) = 0.9153495 mm/h
    assert float(runoff_mm_per_h(5.0, 150.0, 17.0)) == pytest.approx(0.9153495, abs=1e-6)


def test_runoff_negative_is_clipped() -> None:
    # P = 1, m = FC = 89.76: I_m = 38.76, Q_p = 24; 504.534 / 458.4256 = 1.1006 > 1 → Q_r < 0 → 0
    assert float(runoff_mm_per_h(1.0, 89.76, 17.0)) == 0.0


def test_runoff_no_rain_is_zero() -> None:
    np.testing.assert_array_equal(runoff_mm_per_h(0.0, np.array([0.0, 89.76, 200.0, 400.0]), 17.0), 0.0)


def test_runoff_beyond_retention_limit_is_all_rain() -> None:
    # Limit I_m = 615/2.85 = 215.79 mm: m = 51 + 215.79 = 266.79 mm on clay loam. At m = 300 (I_m = 249)
    # all rain runs off; just below the limit the literal formula gives nearly all of it.
    assert RUNOFF_RETENTION_LIMIT_MM == pytest.approx(215.789, abs=1e-3)
    assert float(runoff_mm_per_h(2.0, 300.0, 17.0)) == 2.0
    below = 51.0 + RUNOFF_RETENTION_LIMIT_MM - 1e-6
    assert float(runoff_mm_per_h(2.0, below, 17.0)) == pytest.approx(2.0, abs=1e-6)


def test_runoff_never_exceeds_rain() -> None:
    p = np.linspace(0.0, 100.0, 41)[:, None]
    m = np.linspace(0.0, 500.0, 101)[None, :]
    q = runoff_mm_per_h(p, m, 17.0)
    assert q.shape == (41, 101)
    assert (q >= 0).all() and (q <= p + 1e-12).all()


# ----------------------------------------------------------------------------------------- drainage
def test_drainage_at_fc_and_sat(clay_loam: SoilParameters) -> None:
    # at FC: K_FC/24 = 0.5/24 = 0.0208333; at SAT: (SAT/FC)^b = K_SAT/K_FC by the choice of b → 21.3/24 = 0.8875
    got = drainage_mm_per_h(np.array([clay_loam.field_capacity_mm, clay_loam.saturation_mm]), clay_loam)
    np.testing.assert_allclose(got, [0.5 / 24, 21.3 / 24], rtol=1e-12)


def test_drainage_hand_calculation(clay_loam: SoilParameters) -> None:
    # m = 120: (120/89.76)^7.14062 = exp(7.14062 × ln 1.336898) = exp(2.073294) = 7.95097
    # Q_d = 0.5/24 × 7.95097 = 0.165645 mm/h
    assert float(drainage_mm_per_h(120.0, clay_loam)) == pytest.approx(0.165645, abs=1e-6)
    assert float(drainage_mm_per_h(0.0, clay_loam)) == 0.0


# ----------------------------------------------------------------------------------------- ET
def test_thornthwaite_exponent_hand_calculation() -> None:
    # I = 26: 0.675e-6×17576 − 77.1e-6×676 + 0.0179×26 + 0.492 = 0.0118638 − 0.0521196 + 0.4654 + 0.492
    #       = 0.9171442
    assert thornthwaite_exponent(26.0) == pytest.approx(0.9171442, abs=1e-12)


def test_thornthwaite_potential_et_hand_calculation() -> None:
    # T = 5 °C, I = 26: 16 × (50/26)^0.9171442 = 16 × 1.923077^0.9171442 = 16 × 1.821654 = 29.14646 mm/month
    assert float(thornthwaite_potential_et_mm_per_month(5.0, 26.0)) == pytest.approx(29.14646, abs=1e-5)
    # 10 T / I = 1 gives 16 mm/month whatever β
    assert float(thornthwaite_potential_et_mm_per_month(2.6, 26.0)) == pytest.approx(16.0, rel=1e-12)


def test_thornthwaite_below_zero_modes() -> None:
    t = np.array([-2.0, 0.0, 5.0])
    zero = thornthwaite_potential_et_mm_per_month(t, 26.0, "zero")
    signed = thornthwaite_potential_et_mm_per_month(t, 26.0, "signed")
    # signed: −16 × (20/26)^0.9171442 = −16 × 0.7861357 = −12.57817 mm/month
    np.testing.assert_allclose(zero, [0.0, 0.0, 29.14646], atol=1e-5)
    np.testing.assert_allclose(signed, [-12.57817, 0.0, 29.14646], atol=1e-5)


def test_thornthwaite_rejects_bad_inputs() -> None:
    with pytest.raises(ConfigError, match="negative_temperature_et"):
        thornthwaite_potential_et_mm_per_month(5.0, 26.0, "clip")  # type: ignore[arg-type]
    with pytest.raises(PhysicsError):
        thornthwaite_potential_et_mm_per_month(5.0, 0.0)


def test_et_factors(clay_loam: SoilParameters) -> None:
    # K_s = 1 − 0.005 × 15 = 0.925
    assert crop_stage_factor() == pytest.approx(0.925, rel=1e-12)
    # K_d: F = max(m − 56.1, 0) / (151.8 − 56.1) = max(m − 56.1, 0) / 95.7
    #   m = 50 → F = 0 → 0;  m = 120 → F = 63.9/95.7 = 0.667712 → 1.25 F = 0.834639;
    #   m = 132.66 → F = 0.8 exactly → 1.25 × 0.8 = 1;  m = 140 → F = 0.876698 > 0.8 → 1
    np.testing.assert_allclose(
        moisture_factor(np.array([50.0, 120.0, 56.1 + 0.8 * 95.7, 140.0]), clay_loam),
        [0.0, 0.834639, 1.0, 1.0],
        atol=1e-6,
    )
    np.testing.assert_array_equal(wetness_factor(np.array([0.0, 0.1, 3.0])), [1.6, 0.5, 0.5])


def test_evapotranspiration_hand_calculation(clay_loam: SoilParameters) -> None:
    # E_p = 72 mm/month → 72/30/24 = 0.1 mm/h; K_g 0.5, K_s 0.925, K_d(120) 0.834639, K_l 0.6, K_w dry 1.6:
    # Q_e = 0.1 × 0.5 × 0.925 × 0.834639 × 0.6 × 1.6 = 0.0370580 mm/h; a wet hour: × 0.5/1.6 → 0.0115806
    got = evapotranspiration_mm_per_h(120.0, 72.0, 0.6, np.array([0.0, 1.0]), clay_loam)
    np.testing.assert_allclose(got, [0.0370580, 0.0115806], atol=1e-7)


# ----------------------------------------------------------------------------------------- the balance
def test_balance_one_dry_hour_two_substeps_by_hand(clay_loam: SoilParameters) -> None:
    # T = 2.6 °C, I = 26 → E_p = 16 mm/month; K_l 0.5, dry → coefficient 16/720 × 0.5 × 0.925 × 0.5 × 1.6
    #   = 0.0222222 × 0.37 = 0.00822222 mm/h (× K_d)
    # substep 1, m = 89.76: Q_d = 0.5/24 = 0.0208333; F = 33.66/95.7 = 0.351724, K_d = 0.439655,
    #   Q_e = 0.00361494 → m = 89.76 − 0.0208333 − 0.0036149 = 89.735552
    # substep 2, m = 89.735552: Q_d = 0.0208333 × (89.735552/89.76)^7.14062 = 0.0207928;
    #   F = 0.351469, K_d = 0.439336, Q_e = 0.00361232 → m = 89.735552 − 0.0207928 − 0.0036123 = 89.711147
    r = soil_water_balance([0.0], [2.6], [0.5], 26.0, clay_loam, substeps_per_hour=2)
    np.testing.assert_allclose(r.moisture_mm, [89.76, 89.711147], atol=1e-6)
    assert r.drainage_total_mm == pytest.approx(0.0208333 + 0.0207928, abs=1e-6)
    assert r.evapotranspiration_total_mm == pytest.approx(0.0036149 + 0.0036123, abs=1e-6)
    assert r.precipitation_total_mm == 0.0 and r.runoff_total_mm == 0.0 and r.clipped_total_mm == 0.0


def test_balance_one_wet_hour_by_hand(clay_loam: SoilParameters) -> None:
    # P = 2 mm, k = 1, m = FC: runoff 504.534/482.4256 = 1.0458 > 1 → 0; Q_d = 0.0208333;
    # Q_e = 16/720 × 0.5 × 0.925 × 0.5 × 0.5 (wet) × 0.439655 = 0.00112967
    # m = 89.76 + 2 − 0.0208333 − 0.0011297 = 91.738037
    r = soil_water_balance([2.0], [2.6], [0.5], 26.0, clay_loam, substeps_per_hour=1)
    np.testing.assert_allclose(r.moisture_mm, [89.76, 91.738037], atol=1e-6)


def test_substeps_apply_the_full_hourly_precipitation_each_time(clay_loam: SoilParameters) -> None:
    # SPEC §4.3: P is the hour's precipitation at every one of the k substeps → k × ΣP enters the layer.
    p = [0.0, 1.5, 0.0, 0.2]
    r = soil_water_balance(p, [5.0] * 4, [0.5] * 4, 26.0, clay_loam, substeps_per_hour=20)
    assert r.precipitation_total_mm == pytest.approx(20 * 1.7, rel=1e-15)
    assert r.moisture_mm[2] > r.moisture_mm[1] + 20 * 1.5 - 5  # ≈ +30 mm in the wet hour, minus small outflows


def _reference_balance(p, t, kl, heat_index, soil, k, m0, mode):
    """The recursion written with the public vectorised flux functions (slow, obviously right)."""
    ep = thornthwaite_potential_et_mm_per_month(np.asarray(t), heat_index, mode)
    m = m0
    out = [m]
    for h in range(len(p)):
        for _ in range(k):
            q_r = float(runoff_mm_per_h(p[h], m, soil.wilting_point_pct))
            q_d = float(drainage_mm_per_h(m, soil))
            q_e = float(evapotranspiration_mm_per_h(m, ep[h], kl[h], p[h], soil))
            m = max(0.0, m + p[h] - max(q_r, 0.0) - q_d - q_e)
        out.append(m)
    return np.array(out)


@pytest.mark.parametrize("soil_name", SOIL_NAMES)
@pytest.mark.parametrize("mode", ["zero", "signed"])
def test_fast_loop_matches_the_flux_functions(soil_name: str, mode: str) -> None:
    rng = np.random.default_rng(7)
    n = 120
    p = np.where(rng.random(n) < 0.2, rng.gamma(0.8, 3.0, n), 0.0)
    t = rng.uniform(-5.0, 20.0, n)
    kl = rng.uniform(0.2, 0.9, n)
    soil = get_soil(soil_name)
    got = soil_water_balance(p, t, kl, 30.0, soil, substeps_per_hour=3, negative_temperature_et=mode)
    want = _reference_balance(p, t, kl, 30.0, soil, 3, soil.field_capacity_mm, mode)
    # Same operations in a different order (numpy vs math): agreement to rounding, 1e-9 mm
    np.testing.assert_allclose(got.moisture_mm, want, rtol=0, atol=1e-9)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    data=st.data(),
    soil_name=st.sampled_from(SOIL_NAMES),
    mode=st.sampled_from(["zero", "signed"]),
    k=st.integers(1, 20),
    n=st.integers(1, 150),
)
def test_balance_closes_and_stays_non_negative(data, soil_name: str, mode: str, k: int, n: int) -> None:
    soil = get_soil(soil_name)
    rain = st.one_of(st.just(0.0), st.floats(0.0, 100.0, allow_nan=False))
    p = np.array(data.draw(st.lists(rain, min_size=n, max_size=n)))
    t = np.full(n, data.draw(st.floats(-20.0, 30.0)))
    kl = np.full(n, data.draw(st.floats(0.0, 1.5)))
    heat_index = data.draw(st.floats(1.0, 80.0))
    m0 = data.draw(st.floats(0.0, 1.2 * soil.saturation_mm))
    r = soil_water_balance(
        p, t, kl, heat_index, soil, substeps_per_hour=k, initial_moisture_mm=m0, negative_temperature_et=mode
    )
    assert r.moisture_mm.shape == (n + 1,)
    assert r.moisture_mm[0] == m0
    assert np.isfinite(r.moisture_mm).all() and (r.moisture_mm >= 0).all()
    scale = r.precipitation_total_mm + r.runoff_total_mm + r.drainage_total_mm
    scale += abs(r.evapotranspiration_total_mm) + r.clipped_total_mm + m0 + r.moisture_mm[-1]
    assert abs(r.closure_error_mm) <= 1e-9 * max(scale, 1.0)
    assert r.precipitation_total_mm == pytest.approx(k * p.sum(), rel=1e-12, abs=1e-12)


def test_closure_failure_raises(monkeypatch, clay_loam: SoilParameters) -> None:
    real = soil_module._integrate

    def leaky(*args):
        moisture, r, d, e, c = real(*args)
        return moisture, r, d + 1e-3, e, c  # 1 µm of drainage that never left the layer

    monkeypatch.setattr(soil_module, "_integrate", leaky)
    with pytest.raises(WaterBalanceError, match="does not close"):
        soil_water_balance([0.0] * 10, [5.0] * 10, [0.5] * 10, 26.0, clay_loam)


def test_clamp_adds_water_back_and_is_counted() -> None:
    # A made-up soil with K_FC = 5000 mm/d drains 5000/24 = 208 mm in the first substep from FC (89.76 mm):
    # m would go to 89.76 − 208.3 − Q_e < 0, so the clamp sets m = 0 and books the difference as clipped.
    leaky = SoilParameters("leaky", 1.1, 27.2, 46.0, 17.0, 28.3, 5000.0, 200000.0)
    r = soil_water_balance([0.0] * 3, [5.0] * 3, [0.5] * 3, 26.0, leaky, substeps_per_hour=2)
    assert r.moisture_mm.tolist() == [89.76, 0.0, 0.0, 0.0]
    assert r.clipped_total_mm == pytest.approx(r.drainage_total_mm + r.evapotranspiration_total_mm - 89.76, rel=1e-12)
    assert r.clipped_total_mm > 100.0


def test_one_substep_stays_wetter_than_twenty(clay_loam: SoilParameters) -> None:
    # A dry spring: 61 days, 0.5 mm every 96 h (8 mm in all), 8 °C, K_l 0.5, I = 26.
    n = 61 * 24
    p = np.zeros(n)
    p[::96] = 0.5
    common = dict(air_temperature_c=np.full(n, 8.0), sunshine_factor=np.full(n, 0.5), heat_index=26.0)
    k1 = soil_water_balance(p, soil=clay_loam, substeps_per_hour=1, **common)
    k20 = soil_water_balance(p, soil=clay_loam, substeps_per_hour=20, **common)
    threshold = 0.85 * clay_loam.field_capacity_mm
    workable_1 = int((k1.moisture_start_of_hour_mm <= threshold).sum())
    workable_20 = int((k20.moisture_start_of_hour_mm <= threshold).sum())
    # measured: mean 79.6 mm vs 66.9 mm; 459 vs 1411 workable hours of 1464
    assert k1.moisture_start_of_hour_mm.mean() > k20.moisture_start_of_hour_mm.mean() + 5.0
    assert workable_1 < workable_20 / 2


def test_negative_temperature_modes_in_the_balance(clay_loam: SoilParameters) -> None:
    n = 500
    common = dict(
        precipitation_mm=np.zeros(n), air_temperature_c=np.full(n, -3.0), sunshine_factor=np.full(n, 0.4),
        heat_index=26.0, soil=clay_loam,
    )
    zero = soil_water_balance(**common, negative_temperature_et="zero")
    signed = soil_water_balance(**common, negative_temperature_et="signed")
    assert zero.evapotranspiration_total_mm == 0.0
    assert signed.evapotranspiration_total_mm < 0  # frost "ET" adds water in the published model
    assert signed.moisture_mm[-1] > zero.moisture_mm[-1]


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"substeps_per_hour": 0}, "substeps_per_hour"),
        ({"substeps_per_hour": 2.5}, "substeps_per_hour"),
        ({"initial_moisture_mm": -1.0}, "initial_moisture"),
        ({"initial_moisture_mm": "wet"}, "initial_moisture"),
        ({"negative_temperature_et": "clip"}, "negative_temperature_et"),
    ],
)
def test_balance_rejects_bad_options(kw: dict, field: str, clay_loam: SoilParameters) -> None:
    with pytest.raises(ConfigError) as info:
        soil_water_balance([0.0], [5.0], [0.5], 26.0, clay_loam, **kw)
    assert info.value.field == field


def test_initial_moisture_defaults_and_field_capacity_keyword(clay_loam: SoilParameters) -> None:
    a = soil_water_balance([0.0], [5.0], [0.5], 26.0, clay_loam)
    b = soil_water_balance([0.0], [5.0], [0.5], 26.0, clay_loam, initial_moisture_mm="field_capacity")
    c = soil_water_balance([0.0], [5.0], [0.5], 26.0, clay_loam, initial_moisture_mm=140.0)
    assert a.moisture_mm[0] == b.moisture_mm[0] == clay_loam.field_capacity_mm
    assert c.moisture_mm[0] == 140.0


def test_balance_rejects_bad_series(clay_loam: SoilParameters) -> None:
    with pytest.raises(ValueError, match="one length"):
        soil_water_balance([0.0, 1.0], [5.0], [0.5], 26.0, clay_loam)
    with pytest.raises(ValueError, match="negative"):
        soil_water_balance([-0.1], [5.0], [0.5], 26.0, clay_loam)
    with pytest.raises(ValueError, match="NaN"):
        soil_water_balance([0.0], [np.nan], [0.5], 26.0, clay_loam)


def test_season_water_balance_spreads_monthly_tables() -> None:
    # 16 March … 7 December: 6380 h; tables March…October only, so Nov/Dec take October's values.
    temp = np.full(12, np.nan)
    sun = np.full(12, np.nan)
    temp[2:10] = [1.0, 5.0, 11.0, 15.0, 17.0, 15.0, 11.0, 6.0]
    sun[2:10] = [0.45, 0.6, 0.77, 0.73, 0.75, 0.62, 0.47, 0.31]
    rng = np.random.default_rng(3)
    p = np.where(rng.random(6380) < 0.08, 0.4, 0.0)
    season = WeatherSeason("2001", 2001, "03-16", p, temp, sun, heat_index=27.0)
    r = season_water_balance(season, get_soil("clay loam"), substeps_per_hour=20)
    months = season.month_of_hour()
    t_h = np.where(months > 10, 6.0, temp[months - 1])
    k_h = np.where(months > 10, 0.31, sun[months - 1])
    want = soil_water_balance(p, t_h, k_h, 27.0, get_soil("clay_loam"), substeps_per_hour=20)
    np.testing.assert_array_equal(r.moisture_mm, want.moisture_mm)
    assert r.n_hours == 6380


# ----------------------------------------------------------------------------------------- observed data
def _observed_seasons(weather_raw) -> list[WeatherSeason]:
    precip = pd.read_csv(weather_raw / "lagnelov2020_precip_hourly_wide.csv")
    temp = pd.read_csv(weather_raw / "lagnelov2020_monthly_temperature.csv", dtype={"season": str})
    sun = pd.read_csv(weather_raw / "lagnelov2020_sunshine_factor.csv", dtype={"season": str})
    temp, sun = temp.set_index("season"), sun.set_index("season")
    seasons = []
    for year in range(1989, 2019):
        label = str(year)
        t = np.full(12, np.nan)
        k = np.full(12, np.nan)
        t[2:10] = temp.loc[label, ["mar_c", "apr_c", "may_c", "jun_c", "jul_c", "aug_c", "sep_c", "oct_c"]]
        k[2:10] = sun.loc[label, ["mar", "apr", "may", "jun", "jul", "aug", "sep", "oct"]]
        heat_index = float(temp.loc[label, "heat_index"])
        seasons.append(WeatherSeason(label, year, "03-16", precip[label].to_numpy(float), t, k, heat_index))
    return seasons


@pytest.mark.validation
@pytest.mark.parametrize(
    ("soil_name", "mode"),
    [("clay_loam", "zero"), ("clay_loam", "signed"), ("loam", "zero"), ("sandy_loam", "zero")],
)
def test_every_observed_season_computes_and_closes(weather_raw, soil_name: str, mode: str) -> None:
    seasons = _observed_seasons(weather_raw)
    assert len(seasons) == 30
    soil = get_soil(soil_name)
    for season in seasons:
        r = season_water_balance(season, soil, negative_temperature_et=mode)  # raises if it does not close
        assert r.n_hours == 6380
        assert (r.moisture_mm >= 0).all()
        assert r.moisture_mm[0] == soil.field_capacity_mm
        # The observed record never reaches the runoff retention limit (docs/soil.md): the formula is literal.
        assert r.moisture_mm.max() < 3.0 * soil.wilting_point_pct + RUNOFF_RETENTION_LIMIT_MM
        assert math.isfinite(r.closure_error_mm)
