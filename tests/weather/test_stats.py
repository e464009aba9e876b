"""Dataset statistics (SPEC §4.2 figures: totals, wet hours, dry spells, workable fractions)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fleetsim.refdata.soils import get_soil
from fleetsim.weather.dataset import WeatherDataset, WeatherSeason
from fleetsim.weather.stats import (
    COLUMNS,
    dataset_statistics,
    longest_dry_spell_h,
    season_water_balance,
    wet_hour_fraction,
)

TEMP_C = [-2.5, -6.0, -3.0, 5.0, 13.9, 15.6, 20.2, 18.0, 13.1, 7.4, 3.3, -0.2]


def season(label: str, precipitation_mm: list[float] | np.ndarray) -> WeatherSeason:
    return WeatherSeason(
        label=label,
        year=int(label) if label.isdigit() else None,
        season_start="03-16",
        precipitation_mm=np.asarray(precipitation_mm, dtype=float),
        air_temperature_c=np.array(TEMP_C),
        sunshine_factor=np.full(12, 0.5),
        heat_index=33.18,
    )


def test_wet_hour_fraction_and_longest_dry_spell() -> None:
    p = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0]
    assert wet_hour_fraction(p) == 2 / 8
    assert longest_dry_spell_h(p) == 3  # hours 3, 4, 5
    assert longest_dry_spell_h([0.0] * 5) == 5
    assert longest_dry_spell_h([0.1] * 5) == 0
    assert longest_dry_spell_h([0.0, 0.0, 0.3]) == 2  # a spell at the start counts


def test_per_season_rows_and_the_pooled_all_row() -> None:
    a = np.zeros(48)
    a[[5, 6, 30]] = [1.0, 2.0, 0.5]  # 3 wet hours of 48; dry runs 5, 23, 17
    b = np.zeros(24)
    b[[0, 23]] = [0.2, 0.2]  # 2 wet hours of 24; dry run 22
    ds = WeatherDataset("t", (season("2018", a), season("2019", b)))
    st = dataset_statistics(ds, spring_days=1)
    assert list(st.columns) == list(COLUMNS)
    assert st["season"].tolist() == ["2018", "2019", "all"]
    assert st["precipitation_total_mm"].tolist() == pytest.approx([3.5, 0.4, (3.5 + 0.4) / 2], abs=1e-12)
    # pooled over hours: (3 + 2) wet hours / (48 + 24) hours
    assert st["wet_hour_fraction"].tolist() == pytest.approx([3 / 48, 2 / 24, 5 / 72], abs=1e-15)
    assert st["longest_dry_spell_h"].tolist() == [23, 22, 23]
    # spring = the first 24 h: season 2019 is all spring, so its spring fraction is its season fraction
    row19 = st.iloc[1]
    assert row19["workable_fraction_tillage_spring"] == row19["workable_fraction_tillage"]


def test_workable_fractions_count_hours_at_or_below_the_thresholds() -> None:
    # Without rain the moisture only falls from field capacity (89.76 mm for clay loam, SPEC §4.3), so every
    # hour is at or below the ploughing threshold 1.10 × FC = 98.74 mm: fraction 1 exactly.
    n = 24 * 40
    ds = WeatherDataset("dry", (season("2018", np.zeros(n)),))
    st = dataset_statistics(ds, spring_days=10)
    row = st.iloc[0]
    assert row["workable_fraction_ploughing"] == 1.0
    assert row["workable_fraction_ploughing_spring"] == 1.0
    # Tillage (0.85 × FC = 76.296 mm): hour 0 starts at FC, so it is not workable; the moisture series falls
    # monotonically, so the workable hours are those from the first hour at or below 76.296 mm on.
    m = season_water_balance(ds.seasons[0], get_soil("clay loam")).moisture_mm[:-1]
    assert m[0] == pytest.approx(89.76)
    assert np.all(np.diff(m) <= 0)
    first = int(np.argmax(m <= 0.85 * 89.76))
    assert 0 < first < n
    assert row["workable_fraction_tillage"] == (n - first) / n
    spring_h = 240
    assert row["workable_fraction_tillage_spring"] == max(spring_h - first, 0) / spring_h
    assert st.iloc[1]["workable_fraction_tillage"] == row["workable_fraction_tillage"]  # one season: all = it


def test_the_study_seasons(weather_raw: Path) -> None:
    from fleetsim.weather.tables import import_table

    ds = import_table(
        weather_raw / "lagnelov2020_precip_hourly_wide.csv",
        weather_raw / "lagnelov2020_monthly_temperature.csv",
        weather_raw / "lagnelov2020_sunshine_factor.csv",
    )
    chosen = WeatherDataset("three", tuple(ds.select("1999,2006,2018")))
    st = dataset_statistics(chosen).set_index("season")
    # SOURCES.md: 329 mm in 1999 and 638 mm in 2006
    assert round(st.loc["1999", "precipitation_total_mm"]) == 329
    assert round(st.loc["2006", "precipitation_total_mm"]) == 638
    fractions = st[[c for c in COLUMNS if c.startswith("workable")]].to_numpy()
    assert ((fractions >= 0) & (fractions <= 1)).all()
    # ploughing's threshold is above tillage's, so at least as many hours are workable for it
    assert (st["workable_fraction_ploughing"] >= st["workable_fraction_tillage"]).all()
