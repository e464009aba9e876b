"""Tests of workability thresholds, masks and the next-workable-hour lookup (SPEC §4.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fleetsim.exceptions import ConfigError
from fleetsim.physics.workability import Workability, next_workable_hour, threshold_mm, workable_mask
from fleetsim.refdata.soils import get_soil

CLAY_LOAM = get_soil("clay_loam")
SANDY_LOAM = get_soil("sandy_loam")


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
    assert threshold_mm(criterion, CLAY_LOAM) == pytest.approx(want_mm, rel=1e-12)


def test_threshold_depends_on_the_soil() -> None:
    # sandy loam FC 25.5 × 3.6 = 91.8 mm → 0.85 × 91.8 = 78.03 mm; plastic limit 30.5 × 3.6 = 109.8 mm
    assert threshold_mm("0.85*FC", SANDY_LOAM) == pytest.approx(78.03, rel=1e-12)
    assert threshold_mm("plastic_limit", SANDY_LOAM) == pytest.approx(109.8, rel=1e-12)


@pytest.mark.parametrize(
    "criterion", ["0.85*SAT", "", "wet", "FC*0.85", "-5", "0", 0.0, -1.0, math.nan, math.inf, True, None, "1e400"]
)
def test_threshold_parsing_errors(criterion) -> None:
    with pytest.raises(ConfigError) as info:
        threshold_mm(criterion, CLAY_LOAM, file="farms/x.yaml", field="operations.ploughing.threshold")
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
