"""Checks of weather values (SPEC §4.1): the accepted ranges, gaps, and the months a season must give.

The readers (:mod:`~fleetsim.weather.smhi`, :mod:`~fleetsim.weather.tables`) and
:meth:`WeatherDataset.load <fleetsim.weather.dataset.WeatherDataset.load>` call them; each raises a
:class:`~fleetsim.exceptions.WeatherDataError` naming the file, the season, the row or month and the value.
"""

from __future__ import annotations

import datetime as dt
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from fleetsim.exceptions import WeatherDataError

#: Accepted ranges (SPEC §4.1).
PRECIPITATION_RANGE_MM_PER_H = (0.0, 100.0)
TEMPERATURE_RANGE_C = (-50.0, 50.0)
SUNSHINE_FACTOR_RANGE = (0.0, 1.5)
#: Accepted Thornthwaite heat index (12 months at 50 °C give ≈ 330).
HEAT_INDEX_RANGE = (0.0, 400.0)

#: Months whose temperature and sunshine factor a season must give (March…October: the evapotranspiration of the
#: study's season; other months may be missing and take the nearest month's value).
REQUIRED_MONTHS = tuple(range(3, 11))


def check_precipitation(values: np.ndarray, file: Any, season: str, first_row: int = 0) -> None:
    """Raise :class:`WeatherDataError` on a gap (NaN) or a value outside 0…100 mm/h."""
    lo, hi = PRECIPITATION_RANGE_MM_PER_H
    bad = np.flatnonzero(np.isnan(values) | (values < lo) | (values > hi))
    if bad.size:
        i = int(bad[0])
        v = values[i]
        problem = "gap (missing value)" if np.isnan(v) else f"precipitation outside {lo}…{hi} mm/h"
        raise WeatherDataError(file, f"season {season}, row {first_row + i}", float(v), problem)


def check_monthly(temp_c: np.ndarray, sunshine: np.ndarray, file: Any, season: str) -> None:
    """Raise on monthly temperature outside −50…50 °C or K_l outside 0…1.5 (±inf included), or on a missing
    value (NaN) in March…October, which the water balance needs; other months may be missing."""
    for arr, (lo, hi), what in (
        (temp_c, TEMPERATURE_RANGE_C, "air temperature (°C)"),
        (sunshine, SUNSHINE_FACTOR_RANGE, "sunshine factor K_l"),
    ):
        bad = np.flatnonzero(~np.isnan(arr) & ((arr < lo) | (arr > hi)))
        if bad.size:
            m = int(bad[0])
            raise WeatherDataError(file, f"season {season}, month {m + 1}", float(arr[m]), f"{what} outside {lo}…{hi}")
        for m in REQUIRED_MONTHS:
            if np.isnan(arr[m - 1]):
                raise WeatherDataError(file, f"season {season}, month {m}", float("nan"),
                                       f"{what} is missing; March…October are needed (the evapotranspiration of the "
                                       "season), other months take the nearest month's value")


def check_monthly_rows(monthly: pd.DataFrame, file: Path) -> None:
    """Month numbers 1…12, no month twice, no infinite value (NaN is a missing value: see :func:`check_monthly`)."""
    month = monthly["month"].to_numpy()
    bad_month = np.flatnonzero(~np.isin(month, np.arange(1, 13)))
    if bad_month.size:
        i = int(bad_month[0])
        raise WeatherDataError(file, f"season {monthly['season'].iloc[i]}, row {i}", month[i], "month must be 1…12")
    for column, what in (("air_temperature_c", "air temperature (°C)"), ("sunshine_factor", "sunshine factor K_l")):
        values = monthly[column].to_numpy(dtype=float)
        bad = np.flatnonzero(np.isinf(values))
        if bad.size:
            i = int(bad[0])
            raise WeatherDataError(file, f"season {monthly['season'].iloc[i]}, month {int(month[i])}", float(values[i]),
                                   f"{what} is infinite")
    dup = monthly.duplicated(["season", "month"])
    if dup.any():
        i = int(np.flatnonzero(dup.to_numpy())[0])
        raise WeatherDataError(file, f"season {monthly['season'].iloc[i]}, month {int(month[i])}", None, "given twice")


def check_heat_index(heat: float, file: Any, season: str) -> None:
    """Raise unless the Thornthwaite heat index is a finite number in :data:`HEAT_INDEX_RANGE`."""
    if not (math.isfinite(heat) and HEAT_INDEX_RANGE[0] <= heat <= HEAT_INDEX_RANGE[1]):
        raise WeatherDataError(file, f"season {season}, column heat_index", heat,
                               f"the Thornthwaite heat index must be a number in {HEAT_INDEX_RANGE[0]}…"
                               f"{HEAT_INDEX_RANGE[1]}")


def validate_season_start(season_start: str) -> None:
    """Raise unless ``season_start`` is a date "MM-DD" (of a non-leap year)."""
    try:
        month, day = (int(x) for x in season_start.split("-"))
        dt.date(2001, month, day)
    except (ValueError, TypeError):
        raise WeatherDataError("season_start", "season_start", season_start, "expected 'MM-DD', e.g. '03-16'") from None
