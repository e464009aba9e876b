"""The base case on the 30 observed seasons and on the bundled synthetic seasons (SPEC §4.2, §15 validation).

Reads ../shared/weather-raw/ (skips without it). No published result is compared here — the study's figures are
held back on purpose; the printed tables go to the issue notes and nothing is tuned to them.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from fleetsim.config.experiment import expand_points, load_experiment
from fleetsim.paths import EXPERIMENTS_DIR, WEATHER_DIR
from fleetsim.sim.scenario import run_scenario_year
from fleetsim.weather.dataset import WeatherDataset
from fleetsim.weather.tables import import_table

pytestmark = pytest.mark.validation


def _base_case(seasons) -> dict[str, list[dict]]:
    exp = load_experiment(EXPERIMENTS_DIR / "uppsala_base.yaml")
    by: dict[str, list[dict]] = {}
    for point in expand_points(exp):
        for season in seasons:
            # raises InvariantError on a broken time/energy/battery/area balance
            by.setdefault(point.system.name, []).append(run_scenario_year(point.farm, point.system, season).run)
    return by


@pytest.fixture(scope="module")
def observed_runs(weather_raw):
    ds = import_table(
        weather_raw / "lagnelov2020_precip_hourly_wide.csv",
        weather_raw / "lagnelov2020_monthly_temperature.csv",
        weather_raw / "lagnelov2020_sunshine_factor.csv",
        name="lagnelov2020-observed",
    )
    seasons = [s for s in ds.seasons if s.year is not None]
    assert len(seasons) == 30
    return _base_case(seasons)


@pytest.fixture(scope="module")
def synthetic_runs(observed_runs):
    return _base_case(WeatherDataset.load(WEATHER_DIR / "uppsala").seasons)


def test_base_case_completes_every_observed_season(observed_runs):
    rows = [r for rs in observed_runs.values() for r in rs]
    assert len(rows) == 4 * 30
    assert all(r["complete"] for r in rows), [(r["system"], r["season"]) for r in rows if not r["complete"]]
    assert all(r["unfinished_ha"] == 0 for r in rows)
    for system, rs in observed_runs.items():
        t_d = np.array([r["t_d_days"] for r in rs])
        t_sp = np.array([r["t_spring_days"] for r in rs])
        assert np.all(np.isfinite(t_d)) and np.all(t_sp <= t_d + 1e-9), system
        # all four systems do the same field work: 200 ha of the same operations
        assert np.allclose([r["field_work_days"] for r in rs], rs[0]["field_work_days"], rtol=1e-9)
    # the manned diesel system needs more active days than the autonomous one in every season
    d24 = {r["season"]: r["t_d_days"] for r in observed_runs["Diesel-24"]}
    assert all(r["t_d_days"] > d24[r["season"]] for r in observed_runs["Diesel-10"])


@pytest.mark.parametrize("metric", ["t_d_days", "t_spring_days"])
@pytest.mark.parametrize("system", ["CC", "BES", "Diesel-24", "Diesel-10"])
def test_synthetic_base_case_distribution_matches_observed(observed_runs, synthetic_runs, system, metric):
    """SPEC §4.2's last criterion: the base-case T_D (and T_spring) distribution, synthetic against observed.

    30 seasons against 30: a two-sample Kolmogorov–Smirnov test and a Welch t-test on the means, each at p ≥ 0.05
    (the two samples are each one draw of 30 seasons, so a fixed tolerance in days would test the luck of the draw;
    the tests' false-rejection rate is 5 % per comparison when the distributions are the same).
    """
    obs = np.array([r[metric] for r in observed_runs[system]])
    syn = np.array([r[metric] for r in synthetic_runs[system]])
    assert len(syn) == 30 and np.all(np.isfinite(syn))
    assert stats.ks_2samp(obs, syn).pvalue >= 0.05, (obs.mean(), syn.mean())
    assert stats.ttest_ind(obs, syn, equal_var=False).pvalue >= 0.05, (obs.mean(), syn.mean())
