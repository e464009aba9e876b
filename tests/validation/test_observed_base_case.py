"""The base case (experiments/uppsala_base.yaml, model profile lagnelov2020) on the 30 observed seasons and on 300
synthetic seasons from ten seeds (SPEC §4.2's last criterion, §15 validation).

Reads ../shared/weather-raw/ (skips without it). No published result is compared here — docs/validation.md sets the
observed-weather results beside the study's Table 4 and traces the differences; nothing is tuned to them.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from fleetsim.config.experiment import expand_points, load_experiment
from fleetsim.paths import EXPERIMENTS_DIR, WEATHER_DIR
from fleetsim.sim.scenario import run_scenario_year
from fleetsim.weather.generator import generate, load_parameters
from fleetsim.weather.tables import import_table

pytestmark = pytest.mark.validation


def _base_case(seasons) -> dict[str, list[dict]]:
    exp = load_experiment(EXPERIMENTS_DIR / "uppsala_base.yaml")
    by: dict[str, list[dict]] = {}
    for point in expand_points(exp):
        for season in seasons:
            # raises InvariantError on a broken time/energy/battery/area balance
            run = run_scenario_year(point.farm, point.system, season, model=point.model).run
            # the run record holds the metrics; the keys (system, season) are the caller's, as in the batch
            by.setdefault(point.system.name, []).append({**run.as_dict(), "system": point.system.name,
                                                         "season": season.label})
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
    # the generator's distribution: 300 seasons from seeds 1…10 (not the bundled one; test_synthetic_weather.py)
    params = load_parameters(WEATHER_DIR / "uppsala" / "generator.yaml")
    return _base_case([s for seed in range(1, 11) for s in generate(params, 30, seed).seasons])


def test_base_case_completes_every_observed_season(observed_runs):
    rows = [r for rs in observed_runs.values() for r in rs]
    assert len(rows) == 4 * 30
    assert all(r["complete"] for r in rows), [(r["system"], r["season"]) for r in rows if not r["complete"]]
    assert all(r["unfinished_ha"] == 0 for r in rows)
    for system, rs in observed_runs.items():
        t_d = np.array([r["t_d_days"] for r in rs])
        t_sp = np.array([r["t_spring_days"] for r in rs])
        assert np.all(np.isfinite(t_d)) and np.all(t_sp <= t_d + 1e-9), system
    # the two electric systems have the same vehicles (the authors' mass rule: 3527 kg) and do the same field work
    # within the carry-over runs lost at period ends (< 1 %); so do the two diesel ones (4479 kg)
    for a, b in (("CC", "BES"), ("Diesel-24", "Diesel-10")):
        fa = np.mean([r["field_work_days"] for r in observed_runs[a]])
        fb = np.mean([r["field_work_days"] for r in observed_runs[b]])
        assert abs(fa / fb - 1) < 0.01, (a, fa, b, fb)
    # the manned diesel system needs more active days than the autonomous one in every season
    d24 = {r["season"]: r["t_d_days"] for r in observed_runs["Diesel-24"]}
    assert all(r["t_d_days"] > d24[r["season"]] for r in observed_runs["Diesel-10"])


@pytest.mark.parametrize("metric", ["t_d_days", "t_spring_days"])
@pytest.mark.parametrize("system", ["CC", "BES", "Diesel-24", "Diesel-10"])
def test_synthetic_base_case_distribution_matches_observed(observed_runs, synthetic_runs, system, metric):
    """SPEC §4.2's last criterion: the base-case T_D (and T_spring) distribution, synthetic against observed.

    300 synthetic seasons against the 30 observed: a two-sample Kolmogorov–Smirnov test and a Welch t-test on the
    means, each at p ≥ 0.05 (the observed sample is one draw of 30 seasons, so a fixed tolerance in days would test
    its luck; each test's false-rejection rate is 5 % when the distributions are the same).
    """
    obs = np.array([r[metric] for r in observed_runs[system]])
    syn = np.array([r[metric] for r in synthetic_runs[system]])
    assert len(syn) == 300 and np.all(np.isfinite(syn))
    assert stats.ks_2samp(obs, syn).pvalue >= 0.05, (obs.mean(), syn.mean())
    assert stats.ttest_ind(obs, syn, equal_var=False).pvalue >= 0.05, (obs.mean(), syn.mean())
