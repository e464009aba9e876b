"""Reader of SMHI open-data CSV files (SPEC §4.1): one file → an :class:`SmhiSeries`, checked.

The files are the corrected-archive downloads of ``opendata-download-metobs.smhi.se``: UTF-8, ``;``-separated,
Swedish headers. They open with a metadata block (``Stationsnamn;Stationsnummer;Stationsnät;Mäthöjd …``), the
parameter (``Parameternamn;Beskrivning;Enhet``) and the station's periods (``Tidsperiod (fr.o.m);…``), blocks
separated by blank lines, then the data header and one row per observation::

    Datum;Tid (UTC);Nederbördsmängd;Kvalitet;;Tidsutsnitt:                                  (hourly: 7, 10)
    Från Datum Tid (UTC);Till Datum Tid (UTC);Representativt dygn;Nederbördsmängd;Kvalitet  (daily: 5, 2)
    Från Datum Tid (UTC);Till Datum Tid (UTC);Representativ månad;Lufttemperatur;Kvalitet   (monthly: 22)

Cells after the quality column (SMHI's free-text notes, ``Tidsutsnitt:``) are ignored. Quality codes: G checked
and approved, Y suspect or aggregated, R raw (unchecked); all are kept and counted, ``drop_quality`` drops some.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, NoReturn

import numpy as np
import pandas as pd

from fleetsim.exceptions import WeatherDataError
from fleetsim.weather.checks import PRECIPITATION_RANGE_MM_PER_H, TEMPERATURE_RANGE_C

#: Quality codes of SMHI open data.
QUALITY_CODES: dict[str, str] = {
    "G": "checked and approved",
    "Y": "suspect or aggregated (roughly checked archive data, unchecked real-time data)",
    "R": "raw, not checked",
}

SECONDS_PER_HOUR = 3600.0

Kind = Literal["hourly", "daily", "monthly"]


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


def epoch_ns(times: pd.Series) -> np.ndarray:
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
    _check_first_line(path, lines[0])
    blocks, data_header_idx = _metadata_blocks(path, lines)

    line_no, header, rows = blocks["Stationsnamn"]
    if not rows:
        raise WeatherDataError(path, f"line {line_no + 1}", None, "the station block has no values")
    station = {h: v.strip() for h, v in zip(header, rows[0][1]) if h}
    spec, parameter_meta = _parameter(path, blocks)
    periods = []
    if "Tidsperiod (fr.o.m)" in blocks:
        _, header, rows = blocks["Tidsperiod (fr.o.m)"]
        periods = [{h: v.strip() for h, v in zip(header, r) if h} for _, r in rows]

    # The data header must be the one of the parameter named above.
    header_cells = [c.strip() for c in lines[data_header_idx].split(";")]
    expected = spec.data_header()
    if header_cells[: len(expected)] != expected:
        raise WeatherDataError(
            path,
            f"line {data_header_idx + 1}",
            ";".join(header_cells[: len(expected)]),
            f"bad header for parameter {spec.id}: expected {';'.join(expected)!r}",
        )

    data = _parse_rows(path, spec, lines, data_header_idx + 1)
    metadata = {"station": station, "parameter": {"id": spec.id, **parameter_meta}, "periods": periods}
    return SmhiSeries(path=path, parameter=spec.id, metadata=metadata, data=data)


def _check_first_line(path: Path, first: str) -> None:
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


#: A metadata block: (1-based line of its header, header cells, [(1-based line, cells) of each value row]).
_Block = tuple[int, list[str], list[tuple[int, list[str]]]]


def _metadata_blocks(path: Path, lines: list[str]) -> tuple[dict[str, _Block], int]:
    """The metadata blocks by their first header cell, and the index of the data header line.

    A block is a header line, value lines and a blank line; the data header ends them.
    """
    blocks: dict[str, _Block] = {}
    i = 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        header = lines[i].split(";")
        if header[0].strip() in _DATA_HEADER_STARTS:
            return blocks, i
        rows = []
        j = i + 1
        while j < len(lines) and lines[j].strip():
            rows.append((j + 1, lines[j].split(";")))
            j += 1
        blocks[header[0].strip()] = (i + 1, [h.strip() for h in header], rows)
        i = j
    raise WeatherDataError(
        path, f"line {len(lines)}", None, "bad header: no data header ('Datum;Tid (UTC);…' or 'Från Datum Tid (UTC);…') found"
    )


def _parameter(path: Path, blocks: dict[str, _Block]) -> tuple[SmhiParameter, dict[str, str]]:
    """The file's parameter from its 'Parameternamn' block, or else from the file name."""
    if "Parameternamn" in blocks:
        line_no, header, rows = blocks["Parameternamn"]
        if not rows:
            raise WeatherDataError(path, f"line {line_no + 1}", None, "the parameter block has no values")
        spec = _identify_parameter(path, rows[0][0], rows[0][1])
        return spec, {h: v.strip() for h, v in zip(header, rows[0][1]) if h}
    m = _FILENAME_PARAMETER.search(path.name)
    if m is None or int(m.group(1)) not in PARAMETERS:
        raise WeatherDataError(
            path, "line 1", path.name, "no 'Parameternamn' block and the file name does not name a supported parameter"
        )
    spec = PARAMETERS[int(m.group(1))]
    return spec, {"Parameternamn": spec.name, "source": "file name"}


#: Raises the error of one data row: (row index, column, value, problem).
_Fail = Callable[[int, str, Any, str], NoReturn]


def _parse_rows(path: Path, spec: SmhiParameter, lines: list[str], start: int) -> pd.DataFrame:
    """The data rows from line index ``start`` on: times, values, quality codes and line numbers, checked."""
    table, lines_arr = _cells(path, spec, lines, start)
    value_col = len(spec.data_header()) - 2

    def fail(idx: int, column: str, value: Any, problem: str) -> NoReturn:
        raise WeatherDataError(path, f"line {lines_arr[idx]}, column '{column}'", value, problem)

    frame = _times(spec, table, fail)
    values = _values(spec, table[:, value_col], fail)
    quality = table[:, value_col + 1]
    bad = np.flatnonzero(~np.isin(quality, list(QUALITY_CODES)))
    if bad.size:
        fail(int(bad[0]), "Kvalitet", quality[bad[0]], f"unknown quality code; SMHI uses {', '.join(QUALITY_CODES)}")

    t_ns = epoch_ns(frame["time_utc"])
    bad = np.flatnonzero(np.diff(t_ns) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        fail(k, spec.data_header()[0], str(frame["time_utc"].iloc[k]), f"not after the row on line {lines_arr[k - 1]} (rows must be in time order, without repeats)")

    frame["value"] = values
    frame["quality"] = pd.Series(quality, dtype=object)
    frame["line"] = lines_arr
    return frame


def _cells(path: Path, spec: SmhiParameter, lines: list[str], start: int) -> tuple[np.ndarray, np.ndarray]:
    """The non-blank data lines as a (rows, columns) table of stripped texts, and their 1-based line numbers."""
    n_cols = len(spec.data_header())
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
    return np.array(cells, dtype=object), np.asarray(line_numbers)


def _times(spec: SmhiParameter, table: np.ndarray, fail: _Fail) -> pd.DataFrame:
    """The rows' time stamps (UTC): ``time_utc``, and for daily and monthly files their period and representative day."""
    if spec.kind == "hourly":
        stamp_text = table[:, 0] + " " + table[:, 1]
        time = pd.to_datetime(pd.Series(stamp_text), format="%Y-%m-%d %H:%M:%S", utc=True, errors="coerce")
        bad = np.flatnonzero(time.isna().to_numpy())
        if bad.size:
            fail(int(bad[0]), "Datum;Tid (UTC)", stamp_text[bad[0]], "not a date and time 'YYYY-MM-DD;HH:MM:SS'")
        off_hour = np.flatnonzero(((time.dt.minute != 0) | (time.dt.second != 0)).to_numpy())
        if off_hour.size:
            fail(int(off_hour[0]), "Tid (UTC)", table[off_hour[0], 1], "an hourly value must be stamped on the full hour")
        return pd.DataFrame({"time_utc": time})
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
    return pd.DataFrame(
        {
            "time_utc": columns["from_utc"],
            "from_utc": columns["from_utc"],
            "to_utc": columns["to_utc"],
            "representative": pd.Series(table[:, 2], dtype=object),
        }
    )


def _values(spec: SmhiParameter, raw_values: np.ndarray, fail: _Fail) -> np.ndarray:
    """The value column [the file's unit]: empty = missing (NaN: a gap for the importer), else a number in range."""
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
    return values
