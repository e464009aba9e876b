"""Reader of SMHI open-data CSV files and their import into a :class:`WeatherDataset` (SPEC §4.1).

The files are the corrected-archive downloads of ``opendata-download-metobs.smhi.se``: UTF-8, ``;``-separated,
Swedish headers. They open with a metadata block (``Stationsnamn;Stationsnummer;Stationsnät;Mäthöjd …``), the
parameter (``Parameternamn;Beskrivning;Enhet``) and the station's periods (``Tidsperiod (fr.o.m);…``), blocks
separated by blank lines, then the data header and one row per observation::

    Datum;Tid (UTC);Nederbördsmängd;Kvalitet;;Tidsutsnitt:                                  (hourly: 7, 10)
    Från Datum Tid (UTC);Till Datum Tid (UTC);Representativt dygn;Nederbördsmängd;Kvalitet  (daily: 5, 2)
    Från Datum Tid (UTC);Till Datum Tid (UTC);Representativ månad;Lufttemperatur;Kvalitet   (monthly: 22)

Cells after the quality column (SMHI's free-text notes, ``Tidsutsnitt:``) are ignored. Quality codes: G checked
and approved, Y suspect or aggregated, R raw (unchecked); all are kept and counted, ``drop_quality`` drops some.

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
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal
from zoneinfo import ZoneInfo

import numpy as np
import pandas as pd

from fleetsim._version import __version__
from fleetsim.exceptions import WeatherDataError
from fleetsim.weather.dataset import (
    PRECIPITATION_RANGE_MM_PER_H,
    TEMPERATURE_RANGE_C,
    WeatherDataset,
    WeatherSeason,
    check_monthly,
    check_precipitation,
    input_file_record,
    thornthwaite_heat_index,
)

#: Quality codes of SMHI open data.
QUALITY_CODES: dict[str, str] = {
    "G": "checked and approved",
    "Y": "suspect or aggregated (roughly checked archive data, unchecked real-time data)",
    "R": "raw, not checked",
}

#: Months for which a season must have a sunshine factor K_l (SPEC §4.1: March…October).
REQUIRED_SUNSHINE_MONTHS: tuple[int, ...] = tuple(range(3, 11))

#: Length of the sunshine-factor reference day [h]: K_l = mean daily sunshine hours / 12 h (SPEC §4.1).
SUNSHINE_REFERENCE_DAY_H = 12.0

SECONDS_PER_HOUR = 3600.0
LICENCE = "SMHI open data, CC BY 4.0"

Kind = Literal["hourly", "daily", "monthly"]

_UNITS = {
    "precipitation_mm": "mm per hour",
    "air_temperature_c": "°C, monthly mean",
    "sunshine_factor": "mean daily sunshine hours of the month / 12 h",
    "heat_index": "Thornthwaite annual heat index (dimensionless)",
    "hour": "hours since the season start (00:00 local time)",
}


@dataclass(frozen=True)
class SmhiParameter:
    """One SMHI meteorological parameter fleetsim reads.

    Attributes
    ----------
    id : SMHI parameter number.
    name : ``Parameternamn`` as SMHI writes it (also the value column of the data header).
    description_key : start of ``Beskrivning`` that tells parameters of the same name apart.
    kind : time step of the rows.
    units : accepted spellings of ``Enhet``.
    value_range : accepted values (inclusive) in the file's unit.
    """

    id: int
    name: str
    description_key: str
    kind: Kind
    units: tuple[str, ...]
    value_range: tuple[float, float]

    def data_header(self) -> list[str]:
        if self.kind == "hourly":
            return ["Datum", "Tid (UTC)", self.name, "Kvalitet"]
        middle = "Representativt dygn" if self.kind == "daily" else "Representativ månad"
        return ["Från Datum Tid (UTC)", "Till Datum Tid (UTC)", middle, self.name, "Kvalitet"]


_P_LO, _P_HI = PRECIPITATION_RANGE_MM_PER_H
#: The parameters fleetsim reads. A day of precipitation may hold at most 24 h at the hourly maximum.
PARAMETERS: dict[int, SmhiParameter] = {
    p.id: p
    for p in (
        SmhiParameter(7, "Nederbördsmängd", "summa 1 timme", "hourly", ("millimeter", "mm"), (_P_LO, _P_HI)),
        SmhiParameter(5, "Nederbördsmängd", "summa 1 dygn", "daily", ("millimeter", "mm"), (_P_LO, 24 * _P_HI)),
        SmhiParameter(2, "Lufttemperatur", "medelvärde 1 dygn", "daily", ("celsius", "degree celsius"), TEMPERATURE_RANGE_C),
        SmhiParameter(22, "Lufttemperatur", "medel, 1 gång per månad", "monthly", ("celsius", "degree celsius"), TEMPERATURE_RANGE_C),
        SmhiParameter(10, "Solskenstid", "summa 1 timme", "hourly", ("second", "sekund", "s"), (0.0, SECONDS_PER_HOUR)),
    )
}

_DATA_HEADER_STARTS = ("Datum", "Från Datum Tid (UTC)")
_FILENAME_PARAMETER = re.compile(r"smhi-opendata_(\d+)_(\d+)")


def _norm(text: str) -> str:
    return " ".join(text.split()).casefold()


@dataclass(frozen=True, eq=False)
class SmhiSeries:
    """The content of one SMHI open-data CSV file.

    Attributes
    ----------
    path : the file read.
    parameter : SMHI parameter number (7, 5, 2, 22 or 10).
    metadata : ``station`` (name, number, network, measuring height), ``parameter`` (name, description, unit),
        ``periods`` (the station's positions over time) — SMHI's own words, as read.
    data : one row per observation: ``time_utc`` (hourly: the row's stamp; daily/monthly: the period start),
        ``value`` (in the file's unit; NaN where the cell was empty), ``quality`` (G/Y/R), ``line`` (1-based line of
        the file); daily and monthly files add ``from_utc``, ``to_utc`` and ``representative`` (``YYYY-MM-DD`` or
        ``YYYY-MM``).
    """

    path: Path
    parameter: int
    metadata: dict[str, Any]
    data: pd.DataFrame = field(repr=False)

    @property
    def spec(self) -> SmhiParameter:
        return PARAMETERS[self.parameter]

    def quality_counts(self) -> dict[str, int]:
        counts = self.data["quality"].value_counts()
        return {q: int(counts.get(q, 0)) for q in QUALITY_CODES}


# ---------------------------------------------------------------------------------------------------- reading
def _epoch_ns(times: pd.Series) -> np.ndarray:
    """Nanoseconds since 1970-01-01 00:00 UTC of tz-aware stamps."""
    naive = times.dt.tz_convert("UTC").dt.tz_localize(None).astype("datetime64[ns]")
    return naive.to_numpy().view(np.int64)


def _read_lines(path: Path) -> list[str]:
    if not path.is_file():
        raise WeatherDataError(path, "file", str(path), "not found")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise WeatherDataError(path, f"line {line}", raw[exc.start : exc.start + 8], "not UTF-8 text") from None
    lines = text.splitlines()
    if not any(line.strip() for line in lines):
        raise WeatherDataError(path, "line 1", "", "the file is empty")
    return lines


def _identify_parameter(path: Path, line_no: int, row: list[str]) -> SmhiParameter:
    name = row[0].strip() if row else ""
    description = row[1].strip() if len(row) > 1 else ""
    unit = row[2].strip() if len(row) > 2 else ""
    for p in PARAMETERS.values():
        if _norm(name) == _norm(p.name) and _norm(description).startswith(_norm(p.description_key)):
            if _norm(unit) not in {_norm(u) for u in p.units}:
                raise WeatherDataError(
                    path, f"line {line_no}, column 'Enhet'", unit, f"unit of parameter {p.id} must be one of {p.units}"
                )
            return p
    supported = ", ".join(f"{p.id} ({p.name}, {p.description_key})" for p in PARAMETERS.values())
    raise WeatherDataError(
        path, f"line {line_no}, column 'Parameternamn'", ";".join(row[:2]), f"unknown or unsupported SMHI parameter; fleetsim reads {supported}"
    )


def read_smhi_csv(path: str | Path) -> SmhiSeries:
    """Read one SMHI open-data CSV file (parameter 7, 5, 2, 22 or 10), checking layout, codes and ranges.

    Raises
    ------
    WeatherDataError
        naming the file, the line (1-based, as a text editor shows it), the column and the value of the first
        problem: wrong separator, a bad or missing header, an unknown parameter, a text in a number column, a bad
        date, an unknown quality code, a value out of range, rows out of time order.
    """
    path = Path(path)
    lines = _read_lines(path)
    first = lines[0]
    if ";" not in first:
        found = next((s for s in (",", "\t", "|") if s in first), None)
        problem = (
            f"wrong separator {found!r}: SMHI open-data files are ';'-separated"
            if found
            else "not an SMHI open-data CSV: expected a ';'-separated 'Stationsnamn;…' header"
        )
        raise WeatherDataError(path, "line 1", first[:80], problem)
    if first.split(";")[0].strip() != "Stationsnamn":
        raise WeatherDataError(path, "line 1", first[:80], "bad header: an SMHI open-data file starts with 'Stationsnamn;…'")

    # Metadata blocks: a header line, value lines, a blank line; the data header ends them.
    blocks: dict[str, tuple[int, list[str], list[tuple[int, list[str]]]]] = {}
    i, data_header_idx = 0, None
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        header = lines[i].split(";")
        if header[0].strip() in _DATA_HEADER_STARTS:
            data_header_idx = i
            break
        rows = []
        j = i + 1
        while j < len(lines) and lines[j].strip():
            rows.append((j + 1, lines[j].split(";")))
            j += 1
        blocks[header[0].strip()] = (i + 1, [h.strip() for h in header], rows)
        i = j
    if data_header_idx is None:
        raise WeatherDataError(
            path, f"line {len(lines)}", None, "bad header: no data header ('Datum;Tid (UTC);…' or 'Från Datum Tid (UTC);…') found"
        )

    station: dict[str, Any] = {}
    line_no, header, rows = blocks["Stationsnamn"]
    if not rows:
        raise WeatherDataError(path, f"line {line_no + 1}", None, "the station block has no values")
    station = {h: v.strip() for h, v in zip(header, rows[0][1]) if h}

    if "Parameternamn" in blocks:
        line_no, header, rows = blocks["Parameternamn"]
        if not rows:
            raise WeatherDataError(path, f"line {line_no + 1}", None, "the parameter block has no values")
        spec = _identify_parameter(path, rows[0][0], rows[0][1])
        parameter_meta = {h: v.strip() for h, v in zip(header, rows[0][1]) if h}
    else:
        m = _FILENAME_PARAMETER.search(path.name)
        if m is None or int(m.group(1)) not in PARAMETERS:
            raise WeatherDataError(
                path, "line 1", path.name, "no 'Parameternamn' block and the file name does not name a supported parameter"
            )
        spec = PARAMETERS[int(m.group(1))]
        parameter_meta = {"Parameternamn": spec.name, "source": "file name"}

    periods = []
    if "Tidsperiod (fr.o.m)" in blocks:
        _, header, rows = blocks["Tidsperiod (fr.o.m)"]
        periods = [{h: v.strip() for h, v in zip(header, r) if h} for _, r in rows]

    # The data header must be the one of the parameter named above.
    header_line = data_header_idx + 1
    header_cells = [c.strip() for c in lines[data_header_idx].split(";")]
    expected = spec.data_header()
    if header_cells[: len(expected)] != expected:
        raise WeatherDataError(
            path,
            f"line {header_line}",
            ";".join(header_cells[: len(expected)]),
            f"bad header for parameter {spec.id}: expected {';'.join(expected)!r}",
        )

    data = _parse_rows(path, spec, lines, data_header_idx + 1)
    metadata = {"station": station, "parameter": {"id": spec.id, **parameter_meta}, "periods": periods}
    return SmhiSeries(path=path, parameter=spec.id, metadata=metadata, data=data)


def _parse_rows(path: Path, spec: SmhiParameter, lines: list[str], start: int) -> pd.DataFrame:
    n_cols = len(spec.data_header())
    value_col = n_cols - 2
    cells: list[list[str]] = []
    line_numbers: list[int] = []
    for k in range(start, len(lines)):
        text = lines[k]
        if not text.strip():
            continue
        row = text.split(";")
        if len(row) < n_cols:
            raise WeatherDataError(
                path, f"line {k + 1}", text[:80], f"expected at least {n_cols} ';'-separated cells, found {len(row)}"
            )
        cells.append([c.strip() for c in row[:n_cols]])
        line_numbers.append(k + 1)
    if not cells:
        raise WeatherDataError(path, f"line {start}", None, "no data rows after the header")
    table = np.array(cells, dtype=object)
    lines_arr = np.asarray(line_numbers)

    def fail(idx: int, column: str, value: Any, problem: str) -> None:
        raise WeatherDataError(path, f"line {lines_arr[idx]}, column '{column}'", value, problem)

    # Time stamps.
    if spec.kind == "hourly":
        stamp_text = table[:, 0] + " " + table[:, 1]
        time = pd.to_datetime(pd.Series(stamp_text), format="%Y-%m-%d %H:%M:%S", utc=True, errors="coerce")
        bad = np.flatnonzero(time.isna().to_numpy())
        if bad.size:
            fail(int(bad[0]), "Datum;Tid (UTC)", stamp_text[bad[0]], "not a date and time 'YYYY-MM-DD;HH:MM:SS'")
        off_hour = np.flatnonzero(((time.dt.minute != 0) | (time.dt.second != 0)).to_numpy())
        if off_hour.size:
            fail(int(off_hour[0]), "Tid (UTC)", table[off_hour[0], 1], "an hourly value must be stamped on the full hour")
        frame = pd.DataFrame({"time_utc": time})
    else:
        columns = {}
        for c, name in ((0, "from_utc"), (1, "to_utc")):
            t = pd.to_datetime(pd.Series(table[:, c]), format="%Y-%m-%d %H:%M:%S", utc=True, errors="coerce")
            bad = np.flatnonzero(t.isna().to_numpy())
            if bad.size:
                fail(int(bad[0]), spec.data_header()[c], table[bad[0], c], "not a date and time 'YYYY-MM-DD HH:MM:SS'")
            columns[name] = t
        rep_format = "%Y-%m-%d" if spec.kind == "daily" else "%Y-%m"
        rep = pd.to_datetime(pd.Series(table[:, 2]), format=rep_format, errors="coerce")
        bad = np.flatnonzero(rep.isna().to_numpy())
        if bad.size:
            fail(int(bad[0]), spec.data_header()[2], table[bad[0], 2], f"not a date '{rep_format}'")
        frame = pd.DataFrame(
            {
                "time_utc": columns["from_utc"],
                "from_utc": columns["from_utc"],
                "to_utc": columns["to_utc"],
                "representative": pd.Series(table[:, 2], dtype=object),
            }
        )

    # Values: empty = missing (a gap to be dealt with by the importer), anything else must be a finite number.
    raw_values = table[:, value_col]
    empty = raw_values == ""
    values = pd.to_numeric(pd.Series(np.where(empty, "nan", raw_values)), errors="coerce").to_numpy(dtype=float)
    bad = np.flatnonzero((np.isnan(values) & ~empty) | np.isinf(values))
    if bad.size:
        fail(int(bad[0]), spec.name, raw_values[bad[0]], "not a number")
    lo, hi = spec.value_range
    bad = np.flatnonzero(~np.isnan(values) & ((values < lo) | (values > hi)))
    if bad.size:
        what = "negative" if values[bad[0]] < lo and lo == 0 else "out of range"
        fail(int(bad[0]), spec.name, raw_values[bad[0]], f"{what}: parameter {spec.id} accepts {lo}…{hi}")

    quality = table[:, value_col + 1]
    bad = np.flatnonzero(~np.isin(quality, list(QUALITY_CODES)))
    if bad.size:
        fail(int(bad[0]), "Kvalitet", quality[bad[0]], f"unknown quality code; SMHI uses {', '.join(QUALITY_CODES)}")

    t_ns = _epoch_ns(frame["time_utc"])
    bad = np.flatnonzero(np.diff(t_ns) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        fail(k, spec.data_header()[0], str(frame["time_utc"].iloc[k]), f"not after the row on line {lines_arr[k - 1]} (rows must be in time order, without repeats)")

    frame["value"] = values
    frame["quality"] = pd.Series(quality, dtype=object)
    frame["line"] = lines_arr
    return frame


# ---------------------------------------------------------------------------------------------------- import
def _hours_since_epoch(times: pd.Series) -> np.ndarray:
    """Whole hours since 1970-01-01 00:00 UTC of tz-aware stamps (floored)."""
    return np.floor_divide(_epoch_ns(times), 3_600_000_000_000)


def _season_start_hour(year: int, season_start: str, tz: ZoneInfo) -> int:
    month, day = (int(x) for x in season_start.split("-"))
    local = dt.datetime(year, month, day, tzinfo=tz)
    return int(local.timestamp() // SECONDS_PER_HOUR)


def _format_hour(hour: int) -> str:
    start = dt.datetime(1970, 1, 1) + dt.timedelta(hours=int(hour))
    return f"{start:%Y-%m-%d %H:%M} UTC"


def _format_hour_interval(hour: int) -> str:
    """The hour starting ``hour`` h after the epoch as 'YYYY-MM-DD HH:00–HH:00 UTC'."""
    start = dt.datetime(1970, 1, 1) + dt.timedelta(hours=int(hour))
    return f"hour {start:%Y-%m-%d %H:%M}–{start + dt.timedelta(hours=1):%H:%M} UTC"


@dataclass
class _Hourly:
    """Hourly values keyed by the start of their hour (hours since the epoch), with where each came from."""

    hour: np.ndarray
    value: np.ndarray
    file_idx: np.ndarray
    line: np.ndarray
    files: list[Path]


def _hourly_precipitation(series: Sequence[SmhiSeries], drop_quality: frozenset[str]) -> _Hourly:
    hours, values, file_idx, lines = [], [], [], []
    files = [s.path for s in series]
    for fi, s in enumerate(series):
        d = s.data
        keep = ~d["quality"].isin(drop_quality).to_numpy()
        v = np.where(keep, d["value"].to_numpy(dtype=float), np.nan)
        if s.parameter == 7:
            # the amount stamped t fell in [t - 1 h, t)
            h = _hours_since_epoch(d["time_utc"]) - 1
            hours.append(h)
            values.append(v)
            ln = d["line"].to_numpy()
        else:  # parameter 5, spread evenly over the hours of its period
            start = _hours_since_epoch(d["from_utc"])
            end = _hours_since_epoch(d["to_utc"])
            n = end - start
            bad = np.flatnonzero(n <= 0)
            if bad.size:
                raise WeatherDataError(s.path, f"line {d['line'].iloc[bad[0]]}", str(d["to_utc"].iloc[bad[0]]), "period ends before it starts")
            h = np.concatenate([np.arange(a, b) for a, b in zip(start, end)])
            hours.append(h)
            values.append(np.repeat(v / n, n))
            ln = np.repeat(d["line"].to_numpy(), n)
        file_idx.append(np.full(h.size, fi))
        lines.append(ln)
    hour = np.concatenate(hours)
    order = np.argsort(hour, kind="stable")
    out = _Hourly(
        hour=hour[order],
        value=np.concatenate(values)[order],
        file_idx=np.concatenate(file_idx)[order],
        line=np.concatenate(lines)[order],
        files=files,
    )
    dup = np.flatnonzero(np.diff(out.hour) == 0)
    if dup.size:
        k = int(dup[0])
        a, b = out.file_idx[k], out.file_idx[k + 1]
        raise WeatherDataError(
            files[b],
            f"line {out.line[k + 1]}",
            _format_hour_interval(out.hour[k + 1]),
            f"this hour is already given by {files[a].name} line {out.line[k]}: precipitation files must not overlap",
        )
    return out


def _season_precipitation(
    hourly: _Hourly, label: str, h0: int, n_hours: int, fill: str | None
) -> tuple[np.ndarray, int]:
    lo = np.searchsorted(hourly.hour, h0)
    hi = np.searchsorted(hourly.hour, h0 + n_hours)
    values = np.full(n_hours, np.nan)
    values[hourly.hour[lo:hi] - h0] = hourly.value[lo:hi]
    missing = np.flatnonzero(np.isnan(values))
    if missing.size and fill is None:
        first = int(missing[0])
        # name the row the gap is in (an empty value) or the last row before it
        k = int(np.searchsorted(hourly.hour, h0 + first, side="right")) - 1
        k = max(k, 0)
        raise WeatherDataError(
            hourly.files[hourly.file_idx[k]],
            f"line {hourly.line[k]}",
            _format_hour_interval(h0 + first),
            f"gap: {missing.size} hour(s) of precipitation missing in season {label}, the first at season hour "
            f"{first} (fill them with fill='zero' / --fill zero, or drop fewer quality codes)",
        )
    values[missing] = 0.0
    return values, int(missing.size)


def _monthly_temperature(series: Sequence[SmhiSeries], drop_quality: frozenset[str]) -> dict[tuple[int, int], tuple[float, Path, int]]:
    """(year, month) → (mean temperature [°C], file, line) from parameter 22 rows or parameter 2 daily means."""
    out: dict[tuple[int, int], tuple[float, Path, int]] = {}

    def put(key: tuple[int, int], value: float, path: Path, line: int) -> None:
        if key in out:
            prev = out[key]
            raise WeatherDataError(
                path, f"line {line}", f"{key[0]}-{key[1]:02d}", f"month already given by {prev[1].name} line {prev[2]}: temperature files must not overlap"
            )
        out[key] = (value, path, line)

    for s in series:
        d = s.data[~s.data["quality"].isin(drop_quality)]
        d = d[~d["value"].isna()]
        rep = pd.to_datetime(d["representative"], format="%Y-%m" if s.parameter == 22 else "%Y-%m-%d")
        if s.parameter == 22:
            for (y, m), v, ln in zip(zip(rep.dt.year, rep.dt.month), d["value"], d["line"]):
                put((int(y), int(m)), float(v), s.path, int(ln))
        else:
            grouped = d.assign(year=rep.dt.year.to_numpy(), month=rep.dt.month.to_numpy()).groupby(["year", "month"])
            for (y, m), g in grouped:
                days = calendar.monthrange(int(y), int(m))[1]
                if len(g) != days:
                    raise WeatherDataError(
                        s.path,
                        f"lines {g['line'].min()}–{g['line'].max()}",
                        f"{int(y)}-{int(m):02d}",
                        f"a monthly mean from daily means needs all {days} days of the month, found {len(g)}",
                    )
                put((int(y), int(m)), float(g["value"].mean()), s.path, int(g["line"].min()))
    return out


def _monthly_sunshine_factor(series: Sequence[SmhiSeries], drop_quality: frozenset[str]) -> dict[tuple[int, int], tuple[float, int]]:
    """(year, month) → (K_l, hours found) for every month with hourly sunshine rows (SPEC §4.1).

    K_l = (Σ sunshine [s] / 3600 / days in month) / 12 h. Months are taken in UTC: sunshine at midnight is zero
    in every month at Swedish latitudes that matters, so the choice of time zone does not change K_l.
    """
    frames = []
    for s in series:
        d = s.data[~s.data["quality"].isin(drop_quality)]
        d = d[~d["value"].isna()]
        start = d["time_utc"] - pd.Timedelta(hours=1)  # the hour the sum belongs to
        frames.append(pd.DataFrame({"year": start.dt.year.to_numpy(), "month": start.dt.month.to_numpy(), "value": d["value"].to_numpy(dtype=float)}))
    if not frames:
        return {}
    all_rows = pd.concat(frames)
    out = {}
    for (y, m), g in all_rows.groupby(["year", "month"]):
        days = calendar.monthrange(int(y), int(m))[1]
        n = len(g)
        k_l = float(g["value"].sum()) / SECONDS_PER_HOUR / days / SUNSHINE_REFERENCE_DAY_H if n == days * 24 else float("nan")
        out[(int(y), int(m))] = (k_l, n)
    return out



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
    from fleetsim.weather.tables import _validate_season_start, read_monthly_table

    _validate_season_start(season_start)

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
    tz = ZoneInfo(time_zone)

    def read_role(paths: Sequence[str | Path], role: str, allowed: tuple[int, ...]) -> list[SmhiSeries]:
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

    p_series = read_role(precipitation, "precipitation", (7, 5) if spread_daily else (7,))
    t_series = read_role(temperature, "temperature", (22, 2))
    s_series = read_role(sunshine, "sunshine", (10,))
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

    hourly = _hourly_precipitation(p_series, drop)
    first_h, last_h = int(hourly.hour[0]), int(hourly.hour[-1])
    y_first = dt.datetime(1970, 1, 1) + dt.timedelta(hours=first_h)
    y_last = dt.datetime(1970, 1, 1) + dt.timedelta(hours=last_h)
    years = [
        y
        for y in range(y_first.year - 1, y_last.year + 1)
        if (h0 := _season_start_hour(y, season_start, tz)) >= first_h and h0 + n_hours - 1 <= last_h
    ]
    if not years:
        raise WeatherDataError(
            p_series[0].path,
            "time span",
            f"{_format_hour(first_h)} … {_format_hour(last_h)}",
            f"the precipitation records do not cover one whole season ({n_hours} h from {season_start} 00:00 {time_zone})",
        )

    temps = _monthly_temperature(t_series, drop)
    k_l = _monthly_sunshine_factor(s_series, drop)
    seasons = []
    filled: dict[str, int] = {}
    for y in years:
        label = str(y)
        h0 = _season_start_hour(y, season_start, tz)
        precip, n_filled = _season_precipitation(hourly, label, h0, n_hours, fill)
        if n_filled:
            filled[label] = n_filled
        check_precipitation(precip, p_series[0].path, label)

        temp = np.full(12, np.nan)
        if t_series:
            missing = [m for m in range(1, 13) if (y, m) not in temps]
            if missing:
                raise WeatherDataError(
                    t_series[0].path,
                    f"season {label}",
                    f"{y}: months {missing}",
                    "the heat index needs all twelve monthly mean temperatures of the season's year",
                )
            temp[:] = [temps[(y, m)][0] for m in range(1, 13)]
            heat_index = thornthwaite_heat_index(temp)
        else:
            assert t_table is not None
            row = t_table.get(label)
            if row is None:
                raise WeatherDataError(t_table.path, "season", label, "no row for this season in the temperature table")
            temp = row.values.copy()
            heat_index = row.heat_index_or_compute(t_table.path)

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

    files = (
        [input_file_record(s.path, "precipitation") for s in p_series]
        + [input_file_record(s.path, "temperature") for s in t_series]
        + [input_file_record(s.path, "sunshine") for s in s_series]
        + ([input_file_record(t_table.path, "temperature_table")] if t_table else [])
        + ([input_file_record(s_table.path, "sunshine_table")] if s_table else [])
    )
    metadata: dict[str, Any] = {
        "name": name,
        "stations": [_station_record(s, r) for r, group in (("precipitation", p_series), ("temperature", t_series), ("sunshine", s_series)) for s in group],
        "source": "SMHI open data, meteorological observations (opendata-download-metobs.smhi.se)",
        "licence": LICENCE,
        "time_zone": time_zone,
        "units": dict(_UNITS),
        "season_start": season_start,
        "n_hours": n_hours,
        "quality": {
            role: {q: sum(s.quality_counts()[q] for s in group) for q in QUALITY_CODES}
            for role, group in (("precipitation", p_series), ("temperature", t_series), ("sunshine", s_series))
            if group
        },
        "dropped_quality": sorted(drop),
        "filled_hours": {"method": fill, "per_season": filled} if fill else None,
        "daily_precipitation_spread": spread_daily and any(s.parameter == 5 for s in p_series),
        "provenance": {
            "kind": "observed",
            "reader": "fleetsim.weather.smhi.import_smhi",
            "fleetsim_version": __version__,
            "files": files,
        },
    }
    return WeatherDataset(name=name, seasons=tuple(seasons), metadata=metadata)


