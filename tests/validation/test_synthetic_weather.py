"""The bundled synthetic Uppsala weather (weather/uppsala/) against the 30 observed seasons (SPEC §4.2).

Reads the observed series from ../shared/weather-raw (the ``weather_raw`` fixture skips without them) and
compares them with the committed 30 synthetic seasons, criterion by criterion, each tolerance with its reason
(docs/generator.md has the numbers). A second group checks the generator's *expectation* on 1000 fresh seasons,
where sampling noise is small enough for tighter bounds.

Not here: SPEC's last criterion, the base-case T_D distribution synthetic against observed, needs the fleet
engine (not written yet).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from fleetsim.paths import WEATHER_DIR
from fleetsim.weather.dataset import WeatherDataset, WeatherSeason
from fleetsim.weather.fit import long_dry_spells, season_precipitation_statistics, workable_fractions
from fleetsim.weather.generator import generate, load_parameters, month_of_hour

pytestmark = pytest.mark.validation

YEARS = [str(y) for y in range(1989, 2019)]
MONTHS = ("mar", "apr", "may", "jun", "jul", "aug", "sep", "oct")
#: Months compared: March (16–31) … November. December holds 5 days: its 30-season mean has a sampling SE of
#: ≈ 19 % on its own (CV 1.03 / √30), so it is reported, not tested.
COMPARED_MONTHS = list(range(3, 12))


@pytest.fixture(scope="module")
def observed(weather_raw: Path) -> list[WeatherSeason]:
    precip = pd.read_csv(weather_raw / "lagnelov2020_precip_hourly_wide.csv")
    temp = pd.read_csv(weather_raw / "lagnelov2020_monthly_temperature.csv", dtype={"season": str}).set_index("season")
    sun = pd.read_csv(weather_raw / "lagnelov2020_sunshine_factor.csv", dtype={"season": str}).set_index("season")
    out = []
    for y in YEARS:  # the 30 Uppsala seasons; gotland_2016 is another station
        t, k = np.full(12, np.nan), np.full(12, np.nan)
        t[2:10] = temp.loc[y, [f"{m}_c" for m in MONTHS]].to_numpy(dtype=float)
        k[2:10] = sun.loc[y, list(MONTHS)].to_numpy(dtype=float)
        p = precip[y].to_numpy(dtype=float)
        out.append(WeatherSeason(y, int(y), "03-16", p, t, k, float(temp.loc[y, "heat_index"])))
    return out


@pytest.fixture(scope="module")
def synthetic() -> list[WeatherSeason]:
    return list(WeatherDataset.load(WEATHER_DIR / "uppsala").seasons)


@pytest.fixture(scope="module")
def large_sample() -> list[WeatherSeason]:
    # seed 1 is not the bundled seed: an independent draw of the generator
    return list(generate(load_parameters(WEATHER_DIR / "uppsala" / "generator.yaml"), 1000, 1).seasons)


def _stats(seasons: list[WeatherSeason]) -> dict[str, np.ndarray]:
    p = np.vstack([s.precipitation_mm for s in seasons])
    return season_precipitation_statistics(p, month_of_hour(p.shape[1], "03-16"))


def _long_dry(seasons: list[WeatherSeason]) -> np.ndarray:
    return long_dry_spells(np.vstack([s.precipitation_mm for s in seasons]), 24)


# ------------------------------------------------------------------ the committed 30 against the observed 30
def test_monthly_mean_totals_within_10_percent(synthetic, observed):
    # Tolerance of SPEC §4.2 / the issue: 10 % of the observed 30-season mean total of each month.
    syn, obs = _stats(synthetic), _stats(observed)
    for m in COMPARED_MONTHS:
        a, b = syn["month_total_mm"][:, m - 1].mean(), obs["month_total_mm"][:, m - 1].mean()
        assert abs(a / b - 1) <= 0.10, f"month {m}: synthetic {a:.1f} mm, observed {b:.1f} mm"


def test_wet_hour_fraction_within_10_percent(synthetic, observed):
    # Tolerance of SPEC §4.2: 10 % of the observed mean fraction of wet hours (≥ 0.1 mm), 0.091.
    a, b = _stats(synthetic)["wet_fraction"].mean(), _stats(observed)["wet_fraction"].mean()
    assert abs(a / b - 1) <= 0.10, (a, b)


def test_dry_spells_of_at_least_24_h_same_distribution(synthetic, observed):
    # Two-sample Kolmogorov–Smirnov test on the uncensored dry spells ≥ 24 h (≈ 1800 spells each side): the
    # distributions must not differ at the 5 % level (p ≥ 0.05). Ties (whole hours) make KS conservative.
    ds, do = _long_dry(synthetic), _long_dry(observed)
    assert stats.ks_2samp(ds, do).pvalue >= 0.05
    # and their number per season within 10 % (observed 59.6 per season; Poisson SE of the 30-season total 2.4 %)
    assert abs(ds.size / do.size - 1) <= 0.10, (ds.size, do.size)


def test_spread_of_season_totals(synthetic, observed):
    # Two-sided F-test of equal variance of the 30 season totals at the 5 % level (p ≥ 0.05), i.e. SD ratio
    # within ≈ [0.69, 1.45]: the resolution 30 against 30 seasons allows. The observed SD is 92 mm.
    a, b = _stats(synthetic)["total_mm"], _stats(observed)["total_mm"]
    f = np.var(a, ddof=1) / np.var(b, ddof=1)
    p = 2 * min(stats.f.cdf(f, a.size - 1, b.size - 1), stats.f.sf(f, a.size - 1, b.size - 1))
    assert p >= 0.05, (np.std(a, ddof=1), np.std(b, ddof=1))


@pytest.fixture(scope="module")
def workable(synthetic, observed):
    return workable_fractions(synthetic), workable_fractions(observed)


@pytest.mark.parametrize("task", ["tillage", "ploughing"])
def test_mean_workable_fraction_within_3_points(workable, task):
    # SPEC §4.2, the criterion that matters for the model: the mean over seasons of the fraction of hours with
    # soil moisture at or below the threshold (tillage 0.85 FC = 76.3 mm, ploughing 1.10 FC = 98.7 mm; clay
    # loam, k = 20) within 3 percentage points of the observed (0.49 and 0.82).
    syn, obs = workable
    assert abs(syn[task].mean() - obs[task].mean()) <= 0.03, (syn[task].mean(), obs[task].mean())


@pytest.mark.parametrize("task", ["tillage", "ploughing"])
def test_spring_workable_fraction(workable, task):
    # The first 61 days (16 March – 15 May). Spring fractions vary much between years (SD ≈ 13 pp for tillage),
    # so the 30-season means have SE ≈ 2.4 pp each and a fixed 3 pp would test luck: Welch's t-test of equal
    # means at the 5 % level (p ≥ 0.05) instead.
    syn, obs = workable
    a, b = syn[f"{task}_spring"], obs[f"{task}_spring"]
    assert stats.ttest_ind(a, b, equal_var=False).pvalue >= 0.05, (a.mean(), b.mean())


# ------------------------------------------------------------------ the generator's expectation (1000 seasons)
def test_expected_monthly_totals_and_wet_fraction(large_sample, observed):
    # 1000 seasons: SE of a monthly mean ≈ 0.6 / √1000 ≈ 1.9 %, plus ≈ 1.3 % from the 2000-season calibration
    # → ≈ 2.3 %; 7 % is 3 SE. The season wet fraction (CV 0.19) has SE ≈ 0.7 %; 3 % is > 4 SE.
    syn, obs = _stats(large_sample), _stats(observed)
    for m in COMPARED_MONTHS:
        a, b = syn["month_total_mm"][:, m - 1].mean(), obs["month_total_mm"][:, m - 1].mean()
        assert abs(a / b - 1) <= 0.07, f"month {m}: synthetic {a:.1f} mm, observed {b:.1f} mm"
    assert abs(syn["wet_fraction"].mean() / obs["wet_fraction"].mean() - 1) <= 0.03


def test_expected_spread_of_season_totals(large_sample, observed):
    # The generator's SD of season totals must lie in the 95 % confidence interval of the observed SD
    # (χ² with 29 degrees of freedom: [0.80, 1.34] × 91.8 mm).
    a = _stats(large_sample)["total_mm"].std(ddof=1)
    b = _stats(observed)["total_mm"].std(ddof=1)
    lo, hi = np.sqrt(29 / stats.chi2.ppf([0.975, 0.025], 29))
    assert lo * b <= a <= hi * b, (a, b)


def test_expected_long_dry_spell_quantiles(large_sample, observed):
    # Quartiles and 90 % quantile of dry spells ≥ 24 h within 10 % (with ≈ 1800 observed spells the sampling
    # SE of these quantiles is ≈ 3–6 %).
    qs = [0.25, 0.5, 0.75, 0.9]
    a, b = np.quantile(_long_dry(large_sample), qs), np.quantile(_long_dry(observed), qs)
    assert np.all(np.abs(a / b - 1) <= 0.10), (a, b)
