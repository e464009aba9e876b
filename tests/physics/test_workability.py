"""Tests of workability thresholds, masks and the next-workable-hour lookup (SPEC §4.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fleetsim.exceptions import ConfigError
from fleetsim.physics.soil import get_soil, season_water_balance
from fleetsim.physics.workability import (
    Workability,
    next_workable_hour,
    season_workability,
    threshold_mm,
    workable_mask,
)
from fleetsim.weather.dataset import WeatherSeason


# ----------------------------------------------------------------------------------------- thresholds
@pytest.mark.parametrize(
    ("criterion", "want_mm"),
    [
        ("0.85*FC", 76.296),  # 0.85 × 89.76 = 76.296 (SPEC: 76.3)
        ("1.10*FC", 98.736),  # 1.10 × 89.76 = 98.736 (SPEC: 98.7)
        ("0.85 × FC", 76.296),
        ("1.1 * field_capacity", 98.736),
        ("FC", 89.76),
        ("field_capacity", 89.76),
        ("plastic_limit", 93.39),  # 28.3 × 3.3
        (92.4, 92.4),
        (69.3, 69.3),
        (70, 70.0),
        ("69.3", 69.3),
        ("92.4 mm", 92.4),
    ],
)
def test_threshold_parsing_clay_loam(criterion, want_mm: float) -> None:
    assert threshold_mm(criterion, "clay_loam") == pytest.approx(want_mm, rel=1e-12)


def test_threshold_depends_on_the_soil() -> None:
    # sandy loam FC 25.5 × 3.6 = 91.8 mm → 0.85 × 91.8 = 78.03 mm; plastic limit 30.5 × 3.6 = 109.8 mm
    assert threshold_mm("0.85*FC", "sandy_loam") == pytest.approx(78.03, rel=1e-12)
    assert threshold_mm("plastic_limit", "sandy_loam") == pytest.approx(109.8, rel=1e-12)


@pytest.mark.parametrize(
    "criterion", ["0.85*SAT", "", "wet", "FC*0.85", "-5", "0", 0.0, -1.0, math.nan, math.inf, True, None, "1e400"]
)
def test_threshold_parsing_errors(criterion) -> None:
    with pytest.raises(ConfigError) as info:
        threshold_mm(criterion, "clay_loam", file="farms/x.yaml", field="operations.ploughing.threshold")
    assert info.value.field == "operations.ploughing.threshold"
    assert "farms/x.yaml" in str(info.value)
    assert "FC" in info.value.allowed and "plastic_limit" in info.value.allowed


# ----------------------------------------------------------------------------------------- masks
def test_mask_uses_start_of_hour_moisture_and_includes_the_threshold() -> None:
    moisture = np.array([80.0, 76.296, 76.0, 90.0])
    np.testing.assert_array_equal(workable_mask(moisture, 76.296), [False, True, True, False])


def test_next_workable_hour_hand_made_mask() -> None:
    mask = np.array([False, True, True, False, False, True, False])
    # hour:        0  1  2  3  4  5  6 | end
    # next:        1  1  2  5  5  5  7 | 7   (7 = n: none left)
    np.testing.assert_array_equal(next_workable_hour(mask), [1, 1, 2, 5, 5, 5, 7, 7])


def test_next_workable_hour_edge_cases() -> None:
    np.testing.assert_array_equal(next_workable_hour(np.zeros(3, bool)), [3, 3, 3, 3])
    np.testing.assert_array_equal(next_workable_hour(np.ones(3, bool)), [0, 1, 2, 3])
    np.testing.assert_array_equal(next_workable_hour(np.zeros(0, bool)), [0])


@given(st.lists(st.booleans(), max_size=200))
def test_next_workable_hour_matches_a_search(mask_list: list[bool]) -> None:
    mask = np.array(mask_list, dtype=bool)
    n = mask.size
    want = [next((j for j in range(h, n) if mask[j]), n) for h in range(n + 1)]
    np.testing.assert_array_equal(next_workable_hour(mask), want)


@pytest.fixture()
def hand_made() -> Workability:
    mask = np.array([False, True, True, False, False, True, False])
    return Workability(threshold_mm=76.3, mask=mask, next_hour=next_workable_hour(mask))


def test_workable_at(hand_made: Workability) -> None:
    got = [hand_made.workable_at(t) for t in (0.0, 0.99, 1.0, 2.99, 3.0, 5.5, 6.0, 7.0, 100.0)]
    assert got == [False, False, True, True, False, True, False, False, False]


def test_next_workable_time(hand_made: Workability) -> None:
    w = hand_made
    assert w.next_workable_time_h(0.25) == 1.0  # hour 0 is not workable → start of hour 1
    assert w.next_workable_time_h(1.5) == 1.5  # already workable: t itself
    assert w.next_workable_time_h(2.75) == 2.75
    assert w.next_workable_time_h(3.2) == 5.0
    assert w.next_workable_time_h(5.7) == 5.7
    assert w.next_workable_time_h(6.0) == math.inf  # nothing workable left
    assert w.next_workable_time_h(7.0) == math.inf  # beyond the record
    assert w.next_workable_time_h(1e9) == math.inf
    with pytest.raises(ValueError):
        w.next_workable_time_h(-0.5)
    with pytest.raises(ValueError):
        w.workable_at(math.nan)


def test_workable_fraction(hand_made: Workability) -> None:
    assert hand_made.workable_fraction() == pytest.approx(3 / 7, rel=1e-15)
    assert hand_made.workable_fraction(0, 3) == pytest.approx(2 / 3, rel=1e-15)
    assert hand_made.workable_fraction(3, 5) == 0.0
    assert hand_made.workable_fraction(5) == pytest.approx(1 / 2, rel=1e-15)
    for bad in ((3, 3), (-1, 2), (0, 8)):
        with pytest.raises(ValueError):
            hand_made.workable_fraction(*bad)


def test_workability_is_read_only_and_checks_shapes(hand_made: Workability) -> None:
    with pytest.raises(ValueError):
        hand_made.mask[0] = True
    with pytest.raises(ValueError, match="one longer"):
        Workability(76.3, np.ones(3, bool), np.arange(3))


def test_from_moisture(hand_made: Workability) -> None:
    moisture = np.array([80.0, 70.0, 76.3, 77.0, 90.0, 60.0, 100.0])
    w = Workability.from_moisture(moisture, 76.3)
    np.testing.assert_array_equal(w.mask, hand_made.mask)
    np.testing.assert_array_equal(w.next_hour, hand_made.next_hour)


# ----------------------------------------------------------------------------------------- a season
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
    balance = season_water_balance(season, "clay_loam", substeps_per_hour=20)
    start = balance.moisture_start_of_hour_mm
    for name, criterion in criteria.items():
        w = got[name]
        assert w.threshold_mm == threshold_mm(criterion, "clay_loam")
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
        season_workability(_dry_spring_season(), get_soil("clay_loam"), {"harrowing": "dry"})
    assert info.value.field == "workability.harrowing"
