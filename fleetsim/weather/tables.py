"""Reader of wide weather tables and their import into a :class:`WeatherDataset` (SPEC §4.1).

The layout is the one of the study's inputs (``../shared/weather-raw/lagnelov2020_*.csv``), comma-separated,
one header line:

- precipitation: ``hour,1989,1990,…,2018,gotland_2016`` — one row per hour of the season (``hour`` = 0, 1, 2, …
  hours since the season start), one column per season, mm in that hour;
- temperature: ``season,mar_c,apr_c,…,oct_c,heat_index`` — one row per season, monthly means [°C] and, optionally,
  the annual Thornthwaite heat index (computed from twelve months when the column or the cell is absent);
- sunshine: ``season,mar,apr,…,oct`` — one row per season, the monthly sunshine factor K_l [-].

Month columns may be any of ``jan…dec`` (with ``_c`` for temperature) in any order. A season label that is a
four-digit year gives the season that year; any other label (``gotland_2016``) is kept as a named season with
no year, selected only by name or by ``all``. Every season of the precipitation table needs a row in both
monthly tables. Errors name the file, the line (1-based, as a text editor shows it), the column and the value.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from fleetsim._version import __version__
from fleetsim.exceptions import WeatherDataError
from fleetsim.weather.checks import (
    PRECIPITATION_RANGE_MM_PER_H,
    SUNSHINE_FACTOR_RANGE,
    TEMPERATURE_RANGE_C,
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

MONTHS: tuple[str, ...] = ("jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec")

TableKind = Literal["temperature", "sunshine"]


def _read_rows(path: str | Path) -> tuple[Path, list[tuple[int, list[str]]]]:
    """The file's non-blank trailing-trimmed rows as (line number, cells); blank lines inside are an error."""
    path = Path(path)
    if not path.is_file():
        raise WeatherDataError(path, "file", str(path), "not found")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise WeatherDataError(path, f"line {line}", raw[exc.start : exc.start + 8], "not UTF-8 text") from None
    lines = text.splitlines()
    while lines and not lines[-1].strip():
        lines.pop()
    if not lines:
        raise WeatherDataError(path, "line 1", "", "the file is empty")
    header = lines[0]
    if "," not in header:
        found = next((s for s in (";", "\t", "|") if s in header), None)
        problem = f"wrong separator {found!r}: the table must be comma-separated" if found else "bad header: expected comma-separated column labels"
        raise WeatherDataError(path, "line 1", header[:80], problem)
    rows = []
    for i, cells in enumerate(csv.reader(lines)):
        if not cells or not any(c.strip() for c in cells):
            raise WeatherDataError(path, f"line {i + 1}", "", "empty line inside the table (a gap)")
        rows.append((i + 1, [c.strip() for c in cells]))
    return path, rows


def _check_ragged(path: Path, rows: list[tuple[int, list[str]]]) -> None:
    n = len(rows[0][1])
    for line, cells in rows[1:]:
        if len(cells) != n:
            raise WeatherDataError(path, f"line {line}", ",".join(cells)[:80], f"ragged row: {len(cells)} cells, the header has {n}")


def _to_float(path: Path, line: int, column: str, text: str) -> float:
    if text == "":
        raise WeatherDataError(path, f"line {line}, column '{column}'", text, "empty cell (a gap)")
    try:
        value = float(text)
    except ValueError:
        raise WeatherDataError(path, f"line {line}, column '{column}'", text, "not a number") from None
    if not np.isfinite(value):
        raise WeatherDataError(path, f"line {line}, column '{column}'", text, "not a finite number")
    return value


def _check_range(path: Path, line: int, column: str, text: str, value: float, bounds: tuple[float, float], what: str) -> None:
    lo, hi = bounds
    if not lo <= value <= hi:
        kind = "negative" if value < 0 <= lo else "out of range"
        raise WeatherDataError(path, f"line {line}, column '{column}'", text, f"{what} {kind}: allowed {lo}…{hi}")


@dataclass(frozen=True, eq=False)
class PrecipitationTable:
    """A wide hourly precipitation table: ``values[hour, j]`` [mm] of season ``labels[j]``."""

    path: Path
    labels: tuple[str, ...]
    values: np.ndarray

    @property
    def n_hours(self) -> int:
        return int(self.values.shape[0])


def read_precipitation_table(path: str | Path) -> PrecipitationTable:
    """Read ``hour,<season>,<season>,…`` (one row per hour, mm in that hour); checks layout, gaps and 0…100 mm/h."""
    path, rows = _read_rows(path)
    header_line, header = rows[0]
    if header[0] != "hour":
        raise WeatherDataError(path, f"line {header_line}, column 1", header[0], "bad header: the first column must be 'hour'")
    labels = header[1:]
    if not labels:
        raise WeatherDataError(path, f"line {header_line}", ",".join(header), "bad header: no season columns")
    for k, label in enumerate(labels):
        if label == "":
            raise WeatherDataError(path, f"line {header_line}, column {k + 2}", label, "bad header: empty season label")
        if labels.index(label) != k:
            raise WeatherDataError(path, f"line {header_line}, column {k + 2}", label, "bad header: season label repeated")
    if len(rows) < 2:
        raise WeatherDataError(path, f"line {header_line + 1}", None, "no hourly rows after the header")
    _check_ragged(path, rows)
    data = rows[1:]
    values = np.empty((len(data), len(labels)))
    for r, (line, cells) in enumerate(data):
        hour = _to_float(path, line, "hour", cells[0])
        if hour != r:
            raise WeatherDataError(path, f"line {line}, column 'hour'", cells[0], f"hours must run 0, 1, 2, … without gaps: expected {r}")
        for j, label in enumerate(labels):
            values[r, j] = _to_float(path, line, label, cells[j + 1])
    bad = np.argwhere((values < PRECIPITATION_RANGE_MM_PER_H[0]) | (values > PRECIPITATION_RANGE_MM_PER_H[1]))
    if bad.size:
        r, j = (int(x) for x in bad[0])
        line, cells = data[r]
        _check_range(path, line, labels[j], cells[j + 1], values[r, j], PRECIPITATION_RANGE_MM_PER_H, "precipitation (mm/h)")
    return PrecipitationTable(path=path, labels=tuple(labels), values=values)


@dataclass(frozen=True, eq=False)
class MonthlyRow:
    """One season of a monthly table: ``values`` index 0 = January, NaN where the table has no column."""

    label: str
    values: np.ndarray
    heat_index: float | None
    line: int

    def heat_index_or_compute(self, path: Any) -> float:
        """The table's heat index, else I computed from twelve monthly means (SPEC §4.1)."""
        if self.heat_index is not None:
            return self.heat_index
        missing = [MONTHS[m] for m in range(12) if np.isnan(self.values[m])]
        if missing:
            raise WeatherDataError(
                path, f"line {self.line}", self.label, f"no heat_index, and computing it needs all twelve months (missing {missing})"
            )
        return thornthwaite_heat_index(self.values)


@dataclass(frozen=True, eq=False)
class MonthlyTable:
    """A monthly temperature or sunshine-factor table keyed by season label."""

    path: Path
    kind: TableKind
    rows: dict[str, MonthlyRow]

    def get(self, label: str) -> MonthlyRow | None:
        return self.rows.get(label)


def read_monthly_table(path: str | Path, kind: TableKind) -> MonthlyTable:
    """Read ``season,mar_c,…,oct_c[,heat_index]`` (temperature [°C]) or ``season,mar,…,oct`` (sunshine K_l [-])."""
    if kind not in ("temperature", "sunshine"):
        raise ValueError(f"kind must be 'temperature' or 'sunshine', not {kind!r}")
    path, rows = _read_rows(path)
    header_line, header = rows[0]
    if header[0] != "season":
        raise WeatherDataError(path, f"line {header_line}, column 1", header[0], "bad header: the first column must be 'season'")
    suffix = "_c" if kind == "temperature" else ""
    allowed = {f"{m}{suffix}": i for i, m in enumerate(MONTHS)}
    columns: list[int | str] = []  # month index, or "heat_index"
    for k, label in enumerate(header[1:], start=2):
        if label in allowed and allowed[label] not in columns:
            columns.append(allowed[label])
        elif label == "heat_index" and kind == "temperature" and "heat_index" not in columns:
            columns.append("heat_index")
        else:
            expected = f"{', '.join(list(allowed)[:3])}, … {list(allowed)[-1]}" + (" or heat_index" if kind == "temperature" else "")
            raise WeatherDataError(path, f"line {header_line}, column {k}", label, f"bad header: unknown or repeated column; expected {expected}")
    if not any(isinstance(c, int) for c in columns):
        raise WeatherDataError(path, f"line {header_line}", ",".join(header), "bad header: no month columns")
    _check_ragged(path, rows)
    bounds, what = (TEMPERATURE_RANGE_C, "air temperature (°C)") if kind == "temperature" else (SUNSHINE_FACTOR_RANGE, "sunshine factor K_l")
    out: dict[str, MonthlyRow] = {}
    for line, cells in rows[1:]:
        label = cells[0]
        if label == "":
            raise WeatherDataError(path, f"line {line}, column 'season'", label, "empty season label")
        if label in out:
            raise WeatherDataError(path, f"line {line}, column 'season'", label, f"season repeated (first on line {out[label].line})")
        values = np.full(12, np.nan)
        heat_index = None
        for col, text, name in zip(columns, cells[1:], header[1:]):
            value = _to_float(path, line, name, text)
            if col == "heat_index":
                if value < 0:
                    raise WeatherDataError(path, f"line {line}, column '{name}'", text, "heat index negative: it is a sum of non-negative terms")
                heat_index = value
            else:
                _check_range(path, line, name, text, value, bounds, what)
                values[col] = value
        out[label] = MonthlyRow(label=label, values=values, heat_index=heat_index, line=line)
    if not out:
        raise WeatherDataError(path, f"line {header_line + 1}", None, "no season rows after the header")
    return MonthlyTable(path=path, kind=kind, rows=out)


def season_year(label: str) -> int | None:
    """The year of a season label that is a four-digit year, else None (a named season such as gotland_2016)."""
    return int(label) if len(label) == 4 and label.isdigit() else None



def import_table(
    precipitation: str | Path,
    temperature: str | Path,
    sunshine: str | Path,
    *,
    season_start: str = "03-16",
    name: str = "table",
    stations: Sequence[str] = (),
    source: str = "wide weather tables",
    licence: str = "not stated",
    time_zone: str = "not stated (hour 0 = season start as given by the table)",
) -> WeatherDataset:
    """Build a weather dataset from a wide hourly precipitation table and the monthly tables.

    Parameters
    ----------
    precipitation : ``hour,<season>,…`` [mm per hour].
    temperature : ``season,mar_c,…,oct_c[,heat_index]`` [°C].
    sunshine : ``season,mar,…,oct`` [-].
    season_start : "MM-DD" of hour 0.
    name, stations, source, licence, time_zone : recorded in the metadata.
    """
    validate_season_start(season_start)
    ptable = read_precipitation_table(precipitation)
    ttable = read_monthly_table(temperature, "temperature")
    stable = read_monthly_table(sunshine, "sunshine")
    seasons = []
    for j, label in enumerate(ptable.labels):
        trow, srow = ttable.get(label), stable.get(label)
        if trow is None:
            raise WeatherDataError(ttable.path, "column 'season'", label, f"no row for season {label!r} of {ptable.path.name}")
        if srow is None:
            raise WeatherDataError(stable.path, "column 'season'", label, f"no row for season {label!r} of {ptable.path.name}")
        values = ptable.values[:, j]
        check_precipitation(values, ptable.path, label, first_row=2)
        check_monthly(trow.values, srow.values, ttable.path, label)
        seasons.append(
            WeatherSeason(
                label=label,
                year=season_year(label),
                season_start=season_start,
                precipitation_mm=values,
                air_temperature_c=trow.values,
                sunshine_factor=srow.values,
                heat_index=trow.heat_index_or_compute(ttable.path),
            )
        )
    files = [
        input_file_record(ptable.path, "precipitation"),
        input_file_record(ttable.path, "temperature"),
        input_file_record(stable.path, "sunshine"),
    ]
    metadata = _metadata(name, stations, source, licence, time_zone, season_start, ptable.n_hours, files)
    return WeatherDataset(name=name, seasons=tuple(seasons), metadata=metadata)


def _metadata(
    name: str,
    stations: Sequence[str],
    source: str,
    licence: str,
    time_zone: str,
    season_start: str,
    n_hours: int,
    files: list[dict[str, str]],
) -> dict[str, Any]:
    """metadata.yaml of a wide-table import."""
    return {
        "name": name,
        "stations": list(stations),
        "source": source,
        "licence": licence,
        "time_zone": time_zone,
        "units": {
            "precipitation_mm": "mm per hour",
            "air_temperature_c": "°C, monthly mean",
            "sunshine_factor": "mean daily sunshine hours of the month / 12 h",
            "heat_index": "Thornthwaite annual heat index (dimensionless)",
            "hour": "hours since the season start",
        },
        "season_start": season_start,
        "n_hours": n_hours,
        "provenance": {
            "kind": "imported",
            "reader": "fleetsim.weather.tables.import_table",
            "fleetsim_version": __version__,
            "files": files,
        },
    }
