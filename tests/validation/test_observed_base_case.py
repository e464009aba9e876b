"""The base case on the 30 observed seasons (SPEC §15 validation): every season completes, invariants hold.

Reads ../shared/weather-raw/ (skips without it). No published result is compared here — the study's figures are
held back on purpose; the printed table goes to the issue note, and nothing is tuned to it.
"""

from __future__ import annotations

import numpy as np
import pytest

from fleetsim.config.experiment import expand_points, load_experiment
from fleetsim.paths import EXPERIMENTS_DIR
from fleetsim.sim.prepare import season_soil
from fleetsim.sim.scenario import run_scenario_year
from fleetsim.weather.tables import import_table

pytestmark = pytest.mark.validation


@pytest.fixture(scope="module")
def observed(weather_raw):
    ds = import_table(
        weather_raw / "lagnelov2020_precip_hourly_wide.csv",
        weather_raw / "lagnelov2020_monthly_temperature.csv",
        weather_raw / "lagnelov2020_sunshine_factor.csv",
        name="lagnelov2020-observed",
    )
    return [s for s in ds.seasons if s.year is not None]


def test_base_case_completes_every_observed_season(observed):
    exp = load_experiment(EXPERIMENTS_DIR / "uppsala_base.yaml")
    assert len(observed) == 30
    rows = []
    for point in expand_points(exp):
        for season in observed:
            soil = season_soil(point.farm, season)
            res = run_scenario_year(point.farm, point.system, season, soil=soil)  # raises on a broken invariant
            rows.append(res.run)
    assert len(rows) == 4 * 30
    assert all(r["complete"] for r in rows), [(r["system"], r["season"]) for r in rows if not r["complete"]]
    assert all(r["unfinished_ha"] == 0 for r in rows)
    by = {}
    for r in rows:
        by.setdefault(r["system"], []).append(r)
    for system, rs in by.items():
        t_d = np.array([r["t_d_days"] for r in rs])
        t_sp = np.array([r["t_spring_days"] for r in rs])
        assert np.all(np.isfinite(t_d)) and np.all(t_sp <= t_d + 1e-9), system
        # all four systems do the same field work: 200 ha of the same operations
        assert np.allclose([r["field_work_days"] for r in rs], rs[0]["field_work_days"], rtol=1e-9)
    # the manned diesel system needs more active days than the autonomous one in every season
    d24 = {r["season"]: r["t_d_days"] for r in by["Diesel-24"]}
    assert all(r["t_d_days"] > d24[r["season"]] for r in by["Diesel-10"])
