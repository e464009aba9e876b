"""The weather dataset (SPEC §4.1): per season an hourly precipitation series and monthly values.

A dataset is a folder ``weather/<name>/`` holding

- ``seasons.parquet``  — one row per season: ``season`` (label), ``year`` (calendar year of the season start,
  null for synthetic seasons), ``season_start`` ("MM-DD"), ``heat_index``, ``n_hours``;
- ``precipitation.parquet`` — tidy: ``season``, ``hour`` (hours since the season start), ``precipitation_mm``
  (mm in that hour);
- ``monthly.parquet`` — tidy: ``season``, ``month`` (1…12), ``air_temperature_c``, ``sunshine_factor``
  (K_l: mean daily sunshine hours / 12 h); months without data are absent;
- ``metadata.yaml`` — stations, source, licence, time zone, units, provenance (observed / imported /
  synthetic with generator version and seed).

Loading checks ranges, gaps and hour continuity and names the file, season, row and value of any problem.
"""

from __future__ import annotations

import datetime as dt
import hashlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from fleetsim.exceptions import WeatherDataError
from fleetsim.weather.checks import (
    check_heat_index,
    check_monthly,
    check_monthly_rows,
    check_precipitation,
)
from fleetsim.weather.files import (
    FILES_KEY,
    check_files,
    file_sha256,
    read_metadata,
    read_table,
)

#: Calendar year used to lay dates on a synthetic season (no year of its own). 2001 is not a leap year.
NOMINAL_YEAR = 2001


def thornthwaite_heat_index(monthly_temperature_c: Sequence[float]) -> float:
    """Annual Thornthwaite heat index I = Σ (T_m / 5)^1.514 over months with T_m > 0 (SPEC §4.1).

    Parameters
    ----------
    monthly_temperature_c : twelve monthly mean air temperatures [°C].
    """
    t = np.asarray(monthly_temperature_c, dtype=float)
    if t.shape != (12,) or np.isnan(t).any():
        raise ValueError("the heat index needs twelve monthly mean temperatures")
    t = t[t > 0]
    return float(np.sum((t / 5.0) ** 1.514))


def season_start_date(year: int, season_start: str) -> dt.date:
    month, day = (int(x) for x in season_start.split("-"))
    return dt.date(year, month, day)


@dataclass(frozen=True, eq=False)
class WeatherSeason:
    """One season (weather year) of hourly weather from the season start.

    Attributes
    ----------
    label : the season's name: its year when observed ("1989"), 1…N when synthetic, or a free name.
    year : calendar year of the season start, or None for a synthetic season.
    season_start : "MM-DD" of hour 0 (00:00 local time).
    precipitation_mm : precipitation in each hour [mm], hour 0 = season start.
    air_temperature_c : monthly mean air temperature, index 0 = January [°C]; NaN where unknown.
    sunshine_factor : monthly K_l, index 0 = January [-]; NaN where unknown.
    heat_index : annual Thornthwaite heat index I [-].
    """

    label: str
    year: int | None
    season_start: str
    precipitation_mm: np.ndarray
    air_temperature_c: np.ndarray
    sunshine_factor: np.ndarray
    heat_index: float

    def __post_init__(self) -> None:
        for name in ("precipitation_mm", "air_temperature_c", "sunshine_factor"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.air_temperature_c.shape != (12,) or self.sunshine_factor.shape != (12,):
            raise ValueError("monthly arrays must have 12 entries (January…December)")

    @property
    def n_hours(self) -> int:
        return int(self.precipitation_mm.size)

    @property
    def calendar_year(self) -> int:
        return self.year if self.year is not None else NOMINAL_YEAR

    @property
    def start(self) -> dt.datetime:
        """Local date-time of hour 0."""
        d = season_start_date(self.calendar_year, self.season_start)
        return dt.datetime(d.year, d.month, d.day)

    def hour_of_date(self, month_day: str) -> int:
        """Hours from the season start to 00:00 of ``"MM-DD"`` in the season's year."""
        month, day = (int(x) for x in month_day.split("-"))
        delta = dt.datetime(self.calendar_year, month, day) - self.start
        return int(delta.total_seconds() // 3600)

    def month_of_hour(self) -> np.ndarray:
        """Calendar month (1…12) of every hour of the season."""
        start = np.datetime64(self.start, "h")
        hours = start + np.arange(self.n_hours).astype("timedelta64[h]")
        return (hours.astype("datetime64[M]").astype(int) % 12 + 1).astype(np.int8)

    def hourly_monthly(self, monthly: np.ndarray) -> np.ndarray:
        """Spread a 12-month table over the hours; a month without data takes the nearest month with data.

        The study's tables cover March…October while a season runs into December: November and December take
        October's value (documented in the README).
        """
        filled = fill_missing_months(monthly)
        return filled[self.month_of_hour() - 1]


def _ranges(values: Sequence[int]) -> str:
    """``[1, 2, 3, 7]`` → ``"1-3, 7"``."""
    out: list[str] = []
    vals = sorted(values)
    i = 0
    while i < len(vals):
        j = i
        while j + 1 < len(vals) and vals[j + 1] == vals[j] + 1:
            j += 1
        out.append(str(vals[i]) if i == j else f"{vals[i]}-{vals[j]}")
        i = j + 1
    return ", ".join(out)


def fill_missing_months(monthly: np.ndarray) -> np.ndarray:
    """Replace NaN months by the value of the nearest month with data (ties: the earlier month)."""
    m = np.asarray(monthly, dtype=float)
    known = np.flatnonzero(~np.isnan(m))
    if known.size == 0:
        raise ValueError("no monthly value is known")
    idx = np.arange(12)
    nearest = known[np.argmin(np.abs(idx[:, None] - known[None, :]), axis=1)]
    return m[nearest]


@dataclass(frozen=True, eq=False)
class WeatherDataset:
    """A named collection of seasons with metadata (SPEC §4.1)."""

    name: str
    seasons: tuple[WeatherSeason, ...]
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "seasons", tuple(self.seasons))
        labels = [s.label for s in self.seasons]
        if len(set(labels)) != len(labels):
            raise ValueError(f"season labels are not unique: {labels}")

    @property
    def labels(self) -> list[str]:
        return [s.label for s in self.seasons]

    def season(self, label: str | int) -> WeatherSeason:
        for s in self.seasons:
            if s.label == str(label):
                return s
        raise KeyError(f"season {label!r} is not in dataset {self.name!r}; {self.describe_labels()}")

    def describe_labels(self) -> str:
        """What the seasons are called, for messages: observed seasons by their year, synthetic ones 1…N."""
        numbered = sorted(int(s.label) for s in self.seasons if s.label.isdigit())
        others = [s.label for s in self.seasons if not s.label.isdigit()]
        kind = "synthetic seasons, labelled" if all(s.year is None for s in self.seasons) else "seasons, labelled by year"
        text = f"it has {len(self.seasons)} {kind} {_ranges(numbered)}" if numbered else f"it has {len(self.seasons)} seasons"
        if others:
            text += f", and {', '.join(others)}"
        return text

    def select(self, spec: str | int | Iterable[str | int] | None = "all") -> list[WeatherSeason]:
        """Seasons by ``"all"``, a range ``"A-B"`` (of years, or of 1…N labels), a list ``"A,B"`` or a list.

        Labels that are not numbers (e.g. ``gotland_2016``) are only selected by name or by ``"all"``.
        """
        if spec is None or spec == "all":
            return list(self.seasons)
        if isinstance(spec, int):
            return [self.season(spec)]
        if isinstance(spec, str):
            spec = spec.strip()
            if "," in spec:
                return [self.season(x.strip()) for x in spec.split(",") if x.strip()]
            parts = spec.split("-")
            if len(parts) == 2 and all(p.strip().isdigit() for p in parts):
                lo, hi = (int(p) for p in parts)
                if lo > hi:
                    raise KeyError(f"the range {spec!r} is empty (its first season is after its last)")
                numbered = {int(s.label) for s in self.seasons if s.label.isdigit()}
                missing = [x for x in range(lo, hi + 1) if x not in numbered]
                if missing:
                    raise KeyError(f"the range {spec!r} is partly or wholly outside dataset {self.name!r}: "
                                   f"{_ranges(missing)} {'is' if len(missing) == 1 else 'are'} not in it; "
                                   f"{self.describe_labels()}")
                return [s for s in self.seasons if s.label.isdigit() and lo <= int(s.label) <= hi]
            return [self.season(spec)]
        return [self.season(x) for x in spec]

    # ------------------------------------------------------------------ storage
    def save(self, directory: str | Path) -> Path:
        """Write the dataset folder (overwrites its four files; written to temporary names then renamed)."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        seasons = pd.DataFrame(
            {
                "season": [s.label for s in self.seasons],
                "year": pd.array([s.year for s in self.seasons], dtype="Int64"),
                "season_start": [s.season_start for s in self.seasons],
                "heat_index": [s.heat_index for s in self.seasons],
                "n_hours": [s.n_hours for s in self.seasons],
            }
        )
        precip = pd.DataFrame(
            {
                "season": np.concatenate([np.full(s.n_hours, s.label, dtype=object) for s in self.seasons]),
                "hour": np.concatenate([np.arange(s.n_hours, dtype=np.int32) for s in self.seasons]),
                "precipitation_mm": np.concatenate([s.precipitation_mm for s in self.seasons]),
            }
        )
        rows = []
        for s in self.seasons:
            for m in range(12):
                t, k = s.air_temperature_c[m], s.sunshine_factor[m]
                if not (np.isnan(t) and np.isnan(k)):
                    rows.append((s.label, m + 1, t, k))
        monthly = pd.DataFrame(rows, columns=["season", "month", "air_temperature_c", "sunshine_factor"])
        outputs = {
            "seasons.parquet": seasons,
            "precipitation.parquet": precip,
            "monthly.parquet": monthly,
        }
        hashes = {}
        for fname, frame in outputs.items():
            tmp = directory / f".{fname}.tmp"
            frame.to_parquet(tmp, index=False)
            hashes[fname] = file_sha256(tmp)
            tmp.replace(directory / fname)
        tmp = directory / ".metadata.yaml.tmp"
        meta = dict(self.metadata)
        meta["name"] = self.name
        meta[FILES_KEY] = hashes  # load() checks the files against these
        tmp.write_text(yaml.safe_dump(meta, sort_keys=False, allow_unicode=True), encoding="utf-8")
        tmp.replace(directory / "metadata.yaml")
        return directory

    @classmethod
    def load(cls, directory: str | Path) -> WeatherDataset:
        """Read and check a dataset folder written by :meth:`save`."""
        directory = Path(directory)
        if not directory.is_dir():
            raise WeatherDataError(directory, "dataset folder", str(directory), "not a folder")
        for fname in ("seasons.parquet", "precipitation.parquet", "monthly.parquet", "metadata.yaml"):
            if not (directory / fname).is_file():
                raise WeatherDataError(directory / fname, "file", fname, "missing from the weather dataset")
        meta = read_metadata(directory / "metadata.yaml")
        check_files(directory, meta)
        seasons = read_table(directory / "seasons.parquet", ("season", "year", "season_start", "heat_index", "n_hours"))
        precip = read_table(directory / "precipitation.parquet", ("season", "hour", "precipitation_mm"))
        monthly = read_table(directory / "monthly.parquet", ("season", "month", "air_temperature_c", "sunshine_factor"))
        check_monthly_rows(monthly, directory / "monthly.parquet")
        precip["season"] = precip["season"].astype(str)
        monthly["season"] = monthly["season"].astype(str)
        by_season = dict(tuple(precip.groupby("season", sort=False)))
        monthly_by = dict(tuple(monthly.groupby("season", sort=False)))
        out = [_stored_season(row, by_season, monthly_by, directory) for row in seasons.itertuples(index=False)]
        name = str(meta.get("name", directory.name))
        meta.pop(FILES_KEY, None)  # a record of the files, not of the weather: save() writes it anew
        return cls(name=name, seasons=tuple(out), metadata=meta)

    def content_hash(self) -> str:
        """SHA-256 of the seasons' data (for manifests)."""
        h = hashlib.sha256()
        for s in self.seasons:
            h.update(s.label.encode())
            h.update(s.precipitation_mm.tobytes())
            h.update(np.nan_to_num(s.air_temperature_c, nan=-999).tobytes())
            h.update(np.nan_to_num(s.sunshine_factor, nan=-999).tobytes())
            h.update(np.float64(s.heat_index).tobytes())
        return h.hexdigest()


def _stored_season(row: Any, by_season: dict[str, pd.DataFrame], monthly_by: dict[str, pd.DataFrame],
                   directory: Path) -> WeatherSeason:
    """One season of a dataset folder from its ``seasons.parquet`` row and its precipitation and monthly rows."""
    pfile = directory / "precipitation.parquet"
    label = str(row.season)
    if label not in by_season:
        raise WeatherDataError(pfile, f"season {label}", None, "no precipitation rows")
    p = by_season[label].sort_values("hour")
    hours = p["hour"].to_numpy()
    values = p["precipitation_mm"].to_numpy(dtype=float)
    expected = np.arange(int(row.n_hours))
    if hours.size != expected.size or not np.array_equal(hours, expected):
        missing = np.setdiff1d(expected, hours)
        where = int(missing[0]) if missing.size else int(hours[np.argmax(np.diff(hours, prepend=-1) != 1)])
        raise WeatherDataError(pfile, f"season {label}, hour {where}", None, "gap in the hourly series")
    check_precipitation(values, pfile, label)
    temp = np.full(12, np.nan)
    sun = np.full(12, np.nan)
    if label in monthly_by:
        mdf = monthly_by[label]
        temp[mdf["month"].to_numpy() - 1] = mdf["air_temperature_c"].to_numpy(dtype=float)
        sun[mdf["month"].to_numpy() - 1] = mdf["sunshine_factor"].to_numpy(dtype=float)
    check_monthly(temp, sun, directory / "monthly.parquet", label)
    heat = float(row.heat_index)
    check_heat_index(heat, directory / "seasons.parquet", label)
    return WeatherSeason(
        label=label,
        year=None if pd.isna(row.year) else int(row.year),
        season_start=str(row.season_start),
        precipitation_mm=values,
        air_temperature_c=temp,
        sunshine_factor=sun,
        heat_index=heat,
    )
