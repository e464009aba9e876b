"""Import of SMHI open-data CSV files into a :class:`~fleetsim.weather.dataset.WeatherDataset` (SPEC §4.1).

The files are read by :func:`~fleetsim.weather.smhi.read.read_smhi_csv` and brought to hours and months by
:mod:`~fleetsim.weather.smhi.aggregate`; this module cuts the seasons and records where they came from.
Conventions fleetsim fixes (docs/weather.md):

- an hourly sum stamped ``t`` (UTC) is the amount of the hour ``[t − 1 h, t)`` (the meteorological convention for
  accumulated values, e.g. the 00:00 value closes the previous day);
- a season starts at ``season_start`` 00:00 local time (``Europe/Stockholm``, with ``zoneinfo``) and runs
  ``n_hours`` elapsed hours from there, so a daylight-saving change inside it neither drops nor repeats an hour;
- a season is built for every year whose whole window lies inside the span of the precipitation records;
  inside it, a missing hour (no row, or an empty value) is an error unless ``fill="zero"``.
"""

from __future__ import annotations

import calendar
import datetime as dt
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any, Literal
from zoneinfo import ZoneInfo

import numpy as np

from fleetsim._version import __version__
from fleetsim.exceptions import WeatherDataError
from fleetsim.weather.checks import (
    check_monthly,
    check_precipitation,
    validate_season_start,
)
from fleetsim.weather.dataset import (
    WeatherDataset,
    WeatherSeason,
    thornthwaite_heat_index,
)
from fleetsim.weather.files import input_file_record
from fleetsim.weather.smhi.aggregate import (
    Hourly,
    format_hour,
    hourly_precipitation,
    monthly_sunshine_factor,
    monthly_temperature,
    season_precipitation,
    season_start_hour,
)
from fleetsim.weather.smhi.read import QUALITY_CODES, SmhiSeries, read_smhi_csv
from fleetsim.weather.tables import MonthlyTable, read_monthly_table

#: Months for which a season must have a sunshine factor K_l (SPEC §4.1: March…October).
REQUIRED_SUNSHINE_MONTHS: tuple[int, ...] = tuple(range(3, 11))

LICENCE = "SMHI open data, CC BY 4.0"

_UNITS = {
    "precipitation_mm": "mm per hour",
    "air_temperature_c": "°C, monthly mean",
    "sunshine_factor": "mean daily sunshine hours of the month / 12 h",
    "heat_index": "Thornthwaite annual heat index (dimensionless)",
    "hour": "hours since the season start (00:00 local time)",
}


def import_smhi(
    precipitation: Sequence[str | Path],
    temperature: Sequence[str | Path] = (),
    sunshine: Sequence[str | Path] = (),
    *,
    season_start: str = "03-16",
    n_hours: int = 6380,
    fill: Literal["zero"] | None = None,
    spread_daily: bool = False,
    drop_quality: Iterable[str] = (),
    sunshine_table: str | Path | None = None,
    temperature_table: str | Path | None = None,
    time_zone: str = "Europe/Stockholm",
    name: str = "smhi",
) -> WeatherDataset:
    """Build a weather dataset from SMHI open-data CSV files (SPEC §4.1).

    Parameters
    ----------
    precipitation : hourly precipitation files (parameter 7) [mm]; with ``spread_daily=True`` also daily files
        (parameter 5), each day's amount spread evenly over the 24 hours of its period. Files must not overlap.
    temperature : monthly mean (22) or daily mean (2) air temperature files [°C]; twelve months of each season's
        calendar year are needed (for the heat index). Without files, ``temperature_table`` (the wide-table format)
        must give them.
    sunshine : hourly sunshine duration files (10) [s]; K_l of March…October of each season's year. Months they do
        not cover completely come from ``sunshine_table`` (the wide-table format ``season,mar,…,oct``) or are an
        error.
    season_start : "MM-DD" of hour 0 (00:00 local time in ``time_zone``).
    n_hours : length of a season [h].
    fill : ``"zero"`` fills missing precipitation hours with 0 mm (counted in the metadata); None makes a gap an
        error.
    drop_quality : quality codes whose rows are dropped (treated as missing), e.g. ``("Y", "R")``.
    name : dataset name.
    """
    validate_season_start(season_start)
    drop = _checked_options(precipitation, fill, n_hours, drop_quality)
    tz = ZoneInfo(time_zone)
    p_series, t_series, s_series, t_table, s_table = _read_inputs(
        precipitation, temperature, sunshine, spread_daily, temperature_table, sunshine_table
    )

    hourly = hourly_precipitation(p_series, drop)
    years = _season_years(hourly, p_series[0].path, season_start, n_hours, time_zone)
    temps = monthly_temperature(t_series, drop)
    k_l = monthly_sunshine_factor(s_series, drop)
    seasons = []
    filled: dict[str, int] = {}
    for y in years:
        label = str(y)
        precip, n_filled = season_precipitation(hourly, label, season_start_hour(y, season_start, tz), n_hours, fill)
        if n_filled:
            filled[label] = n_filled
        check_precipitation(precip, p_series[0].path, label)
        temp, heat_index = _season_temperature(y, t_series, temps, t_table)
        sun = _season_sunshine(y, s_series, k_l, s_table)
        check_monthly(temp, sun, t_series[0].path if t_series else "temperature", label)
        seasons.append(
            WeatherSeason(
                label=label,
                year=y,
                season_start=season_start,
                precipitation_mm=precip,
                air_temperature_c=temp,
                sunshine_factor=sun,
                heat_index=float(heat_index),
            )
        )
    groups = {"precipitation": p_series, "temperature": t_series, "sunshine": s_series}
    files = [input_file_record(s.path, role) for role, group in groups.items() for s in group] + [
        input_file_record(table.path, role)
        for role, table in (("temperature_table", t_table), ("sunshine_table", s_table))
        if table
    ]
    metadata = _metadata(name, groups, time_zone, season_start, n_hours, drop, fill, filled, files)
    metadata["daily_precipitation_spread"] = spread_daily and any(s.parameter == 5 for s in p_series)
    return WeatherDataset(name=name, seasons=tuple(seasons), metadata=metadata)


def _checked_options(precipitation: Sequence[str | Path], fill: str | None, n_hours: int,
                     drop_quality: Iterable[str]) -> frozenset[str]:
    """Check the options that need no file; returns the quality codes to drop."""
    if fill not in (None, "zero"):
        raise WeatherDataError("import_smhi", "fill", fill, "allowed: None or 'zero'")
    if n_hours <= 0:
        raise WeatherDataError("import_smhi", "n_hours", n_hours, "must be a positive number of hours")
    drop = frozenset(drop_quality)
    unknown = drop - set(QUALITY_CODES)
    if unknown:
        raise WeatherDataError("import_smhi", "drop_quality", sorted(unknown), f"allowed: {', '.join(QUALITY_CODES)}")
    if not precipitation:
        raise WeatherDataError("import_smhi", "precipitation", [], "at least one precipitation file is needed")
    return drop


def _read_inputs(
    precipitation: Sequence[str | Path],
    temperature: Sequence[str | Path],
    sunshine: Sequence[str | Path],
    spread_daily: bool,
    temperature_table: str | Path | None,
    sunshine_table: str | Path | None,
) -> tuple[list[SmhiSeries], list[SmhiSeries], list[SmhiSeries], MonthlyTable | None, MonthlyTable | None]:
    """Read every input file; temperatures and sunshine factors must each come from files or a table."""
    p_series = _read_role(precipitation, "precipitation", (7, 5) if spread_daily else (7,))
    t_series = _read_role(temperature, "temperature", (22, 2))
    s_series = _read_role(sunshine, "sunshine", (10,))
    t_table = read_monthly_table(temperature_table, "temperature") if temperature_table is not None else None
    s_table = read_monthly_table(sunshine_table, "sunshine") if sunshine_table is not None else None
    if not t_series and t_table is None:
        raise WeatherDataError(
            "import_smhi", "temperature", [], "monthly temperatures are needed: give SMHI temperature files (parameter 22 or 2) or a temperature table"
        )
    if not s_series and s_table is None:
        raise WeatherDataError(
            "import_smhi", "sunshine", [], "sunshine factors are needed: give SMHI sunshine files (parameter 10) or a sunshine table (--sunshine-table)"
        )
    return p_series, t_series, s_series, t_table, s_table


def _read_role(paths: Sequence[str | Path], role: str, allowed: tuple[int, ...]) -> list[SmhiSeries]:
    """Read the files given for one role (precipitation, temperature, sunshine); each must hold an allowed parameter."""
    out = []
    for p in paths:
        s = read_smhi_csv(p)
        if s.parameter not in allowed:
            hint = " (daily precipitation is accepted only with spread_daily=True / --spread-daily)" if s.parameter == 5 else ""
            raise WeatherDataError(
                p, "Parameternamn", s.parameter, f"a {role} file must hold SMHI parameter {' or '.join(map(str, allowed))}{hint}"
            )
        out.append(s)
    return out


def _season_years(hourly: Hourly, first_file: Path, season_start: str, n_hours: int, time_zone: str) -> list[int]:
    """The years whose whole season window lies inside the span of the precipitation records."""
    tz = ZoneInfo(time_zone)
    first_h, last_h = int(hourly.hour[0]), int(hourly.hour[-1])
    y_first = dt.datetime(1970, 1, 1) + dt.timedelta(hours=first_h)
    y_last = dt.datetime(1970, 1, 1) + dt.timedelta(hours=last_h)
    years = [
        y
        for y in range(y_first.year - 1, y_last.year + 1)
        if (h0 := season_start_hour(y, season_start, tz)) >= first_h and h0 + n_hours - 1 <= last_h
    ]
    if not years:
        raise WeatherDataError(
            first_file,
            "time span",
            f"{format_hour(first_h)} … {format_hour(last_h)}",
            f"the precipitation records do not cover one whole season ({n_hours} h from {season_start} 00:00 {time_zone})",
        )
    return years


def _season_temperature(
    y: int,
    t_series: Sequence[SmhiSeries],
    temps: dict[tuple[int, int], tuple[float, Path, int]],
    t_table: MonthlyTable | None,
) -> tuple[np.ndarray, float]:
    """Monthly mean temperatures [°C] (index 0 = January) and heat index of the season of year ``y``."""
    label = str(y)
    if t_series:
        missing = [m for m in range(1, 13) if (y, m) not in temps]
        if missing:
            raise WeatherDataError(
                t_series[0].path,
                f"season {label}",
                f"{y}: months {missing}",
                "the heat index needs all twelve monthly mean temperatures of the season's year",
            )
        temp = np.full(12, np.nan)
        temp[:] = [temps[(y, m)][0] for m in range(1, 13)]
        return temp, thornthwaite_heat_index(temp)
    assert t_table is not None  # import_smhi refuses to run with neither files nor a table
    row = t_table.get(label)
    if row is None:
        raise WeatherDataError(t_table.path, "season", label, "no row for this season in the temperature table")
    return row.values.copy(), row.heat_index_or_compute(t_table.path)


def _season_sunshine(
    y: int,
    s_series: Sequence[SmhiSeries],
    k_l: dict[tuple[int, int], tuple[float, int]],
    s_table: MonthlyTable | None,
) -> np.ndarray:
    """Monthly K_l [-] of the season of year ``y``: from the files, else the table; March…October are required."""
    label = str(y)
    sun = np.full(12, np.nan)
    for (yy, m), (value, _) in k_l.items():
        if yy == y and not np.isnan(value):
            sun[m - 1] = value
    for m in REQUIRED_SUNSHINE_MONTHS:
        if np.isnan(sun[m - 1]):
            row = s_table.get(label) if s_table is not None else None
            if row is not None and not np.isnan(row.values[m - 1]):
                sun[m - 1] = row.values[m - 1]
                continue
            found = k_l.get((y, m), (np.nan, 0))[1]
            where = s_series[0].path if s_series else (s_table.path if s_table else "import_smhi")
            raise WeatherDataError(
                where,
                f"season {label}",
                f"{y}-{m:02d}",
                f"no sunshine factor: {found} of {calendar.monthrange(y, m)[1] * 24} hourly sunshine values found "
                "and no sunshine-table row gives this month",
            )
    return sun


def _metadata(
    name: str,
    groups: dict[str, list[SmhiSeries]],
    time_zone: str,
    season_start: str,
    n_hours: int,
    drop: frozenset[str],
    fill: str | None,
    filled: dict[str, int],
    files: list[dict[str, str]],
) -> dict[str, Any]:
    """metadata.yaml of an SMHI import: stations, source, licence, quality counts, fills and provenance."""
    return {
        "name": name,
        "stations": [_station_record(s, r) for r, group in groups.items() for s in group],
        "source": "SMHI open data, meteorological observations (opendata-download-metobs.smhi.se)",
        "licence": LICENCE,
        "time_zone": time_zone,
        "units": dict(_UNITS),
        "season_start": season_start,
        "n_hours": n_hours,
        "quality": {
            role: {q: sum(s.quality_counts()[q] for s in group) for q in QUALITY_CODES}
            for role, group in groups.items()
            if group
        },
        "dropped_quality": sorted(drop),
        "filled_hours": {"method": fill, "per_season": filled} if fill else None,
        "daily_precipitation_spread": False,  # set by import_smhi, which knows whether it was allowed
        "provenance": {
            "kind": "observed",
            "reader": "fleetsim.weather.smhi.import_smhi",
            "fleetsim_version": __version__,
            "files": files,
        },
    }


def _station_record(s: SmhiSeries, role: str) -> dict[str, Any]:
    st = s.metadata["station"]
    rec: dict[str, Any] = {
        "role": role,
        "parameter": s.parameter,
        "name": st.get("Stationsnamn"),
        "number": st.get("Stationsnummer", st.get("Klimatnummer")),
    }
    if s.metadata["periods"]:
        last = s.metadata["periods"][-1]
        for key, out in (("Latitud (decimalgrader)", "latitude"), ("Longitud (decimalgrader)", "longitude"), ("Höjd (meter över havet)", "height_m")):
            if key in last:
                try:
                    rec[out] = float(last[key])
                except ValueError:
                    rec[out] = last[key]
    return rec
