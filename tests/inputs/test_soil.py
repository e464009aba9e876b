"""A season's soil on the model floor (fleetsim.inputs.soil, SPEC §4.3–§4.4): one balance, one workability per
criterion, the farm's soil settings, and the in-process cache."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fleetsim.config.load import load_farm
from fleetsim.exceptions import ConfigError
from fleetsim.inputs.soil import PLOUGHING_CRITERION, TILLAGE_CRITERION, season_soil, season_workability
from fleetsim.paths import FARMS_DIR
from fleetsim.physics.workability import threshold_mm
from fleetsim.refdata.soils import get_soil
from fleetsim.weather.dataset import WeatherSeason
from fleetsim.weather.stats import season_water_balance

CLAY_LOAM = get_soil("clay_loam")
FARM = load_farm(FARMS_DIR / "uppsala_200ha.yaml")


def _dry_spring_season() -> WeatherSeason:
    temp = np.full(12, np.nan)
    sun = np.full(12, np.nan)
    temp[2:10] = [2.0, 6.0, 11.0, 15.0, 17.0, 15.0, 11.0, 6.0]
    sun[2:10] = [0.45, 0.6, 0.77, 0.73, 0.75, 0.62, 0.47, 0.31]
    p = np.zeros(2000)
    p[300:306] = 2.0  # one rainy spell on day 13
    p[1000] = 8.0
    return WeatherSeason("2001", 2001, "03-16", p, temp, sun, heat_index=27.0)


def test_season_workability_runs_one_balance_for_all_criteria() -> None:
    season = _dry_spring_season()
    criteria = {"tillage": "0.85*FC", "ploughing": "1.10*FC", "mueller": 69.3}
    got = season_workability(season, "clay_loam", criteria, substeps_per_hour=20)
    assert list(got) == ["tillage", "ploughing", "mueller"]
    balance = season_water_balance(season, CLAY_LOAM, substeps_per_hour=20)
    start = balance.moisture_start_of_hour_mm
    for name, criterion in criteria.items():
        w = got[name]
        assert w.threshold_mm == threshold_mm(criterion, CLAY_LOAM)
        np.testing.assert_array_equal(w.mask, start <= w.threshold_mm)
        assert w.n_hours == season.n_hours
    # the thresholds nest: what is workable for tillage (76.3 mm) is workable for ploughing (98.7 mm)
    assert not (got["tillage"].mask & ~got["ploughing"].mask).any()
    fractions = [got[name].workable_fraction() for name in ("ploughing", "tillage", "mueller")]
    assert fractions == sorted(fractions, reverse=True)
    # hour 0 starts at FC (89.76 mm): workable for ploughing, not for tillage
    assert got["ploughing"].workable_at(0.0) and not got["tillage"].workable_at(0.0)
    t_first = got["tillage"].next_workable_time_h(0.0)
    assert 0 < t_first < season.n_hours and got["tillage"].workable_at(t_first)
    assert not got["tillage"].mask[: int(t_first)].any()


def test_season_workability_bad_criterion_names_its_field() -> None:
    with pytest.raises(ConfigError) as info:
        season_workability(_dry_spring_season(), CLAY_LOAM, {"harrowing": "dry"})
    assert info.value.field == "workability.harrowing"


def test_season_workability_accepts_a_soil_name() -> None:
    season = _dry_spring_season()
    by_name = season_workability(season, "Clay loam", {"tillage": "0.85*FC"})
    by_soil = season_workability(season, CLAY_LOAM, {"tillage": "0.85*FC"})
    np.testing.assert_array_equal(by_name["tillage"].mask, by_soil["tillage"].mask)


def test_season_soil_has_tillage_ploughing_and_every_farm_criterion() -> None:
    season = _dry_spring_season()
    farm = FARM.model_copy(update={"workability": FARM.workability.model_copy(update={"by_operation": {"sow": 69.3}})})
    soil = season_soil(farm, season)
    assert {TILLAGE_CRITERION, PLOUGHING_CRITERION, farm.workability.default, "69.3"} <= set(soil.workability)
    assert soil.tillage is soil.workability[TILLAGE_CRITERION]
    assert soil.ploughing is soil.workability[PLOUGHING_CRITERION]
    assert soil.n_hours == season.n_hours
    assert soil.workability["69.3"].threshold_mm == 69.3
    # the same balance as the weather layer's, with the farm's soil model (k = 20 substeps by default)
    want = season_water_balance(season, CLAY_LOAM, substeps_per_hour=farm.soil_model.substeps_per_hour)
    np.testing.assert_array_equal(soil.tillage.mask, want.moisture_start_of_hour_mm <= threshold_mm("0.85*FC", CLAY_LOAM))


def test_season_soil_is_cached_and_follows_the_soil_model() -> None:
    season = _dry_spring_season()
    assert season_soil(FARM, season) is season_soil(FARM, season)
    compacted = FARM.model_copy(update={"soil_model": FARM.soil_model.model_copy(update={"k_sat_factor": 0.26})})
    soil = season_soil(compacted, season)
    slower = replace(CLAY_LOAM, k_sat_mm_per_d=CLAY_LOAM.k_sat_mm_per_d * 0.26)
    want = season_water_balance(season, slower, substeps_per_hour=20)
    np.testing.assert_array_equal(soil.tillage.mask, want.moisture_start_of_hour_mm <= soil.tillage.threshold_mm)
    # slower drainage keeps the soil wet longer: fewer workable hours than the uncompacted soil (1787 vs 1797 h)
    assert soil.tillage.mask.sum() < season_soil(FARM, season).tillage.mask.sum()


def test_season_soil_rejects_an_unknown_soil() -> None:
    with pytest.raises(ConfigError, match="soil"):
        season_soil(FARM.model_copy(update={"soil": "peat"}), _dry_spring_season())
