"""SMHI rows to what a season needs: hourly precipitation on one time axis, monthly temperatures and K_l.

Hours are counted from 1970-01-01 00:00 UTC; an hourly sum stamped ``t`` (UTC) is the amount of the hour
``[t − 1 h, t)``; a daily amount (parameter 5) is spread evenly over the hours of its period.
"""

from __future__ import annotations

import calendar
import datetime as dt
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from zoneinfo import ZoneInfo

import numpy as np
import pandas as pd

from fleetsim.exceptions import WeatherDataError
from fleetsim.weather.smhi.read import SECONDS_PER_HOUR, SmhiSeries, epoch_ns

#: Length of the sunshine-factor reference day [h]: K_l = mean daily sunshine hours / 12 h (SPEC §4.1).
SUNSHINE_REFERENCE_DAY_H = 12.0


def _hours_since_epoch(times: pd.Series) -> np.ndarray:
    """Whole hours since 1970-01-01 00:00 UTC of tz-aware stamps (floored)."""
    return np.floor_divide(epoch_ns(times), 3_600_000_000_000)


def season_start_hour(year: int, season_start: str, tz: ZoneInfo) -> int:
    month, day = (int(x) for x in season_start.split("-"))
    local = dt.datetime(year, month, day, tzinfo=tz)
    return int(local.timestamp() // SECONDS_PER_HOUR)


def format_hour(hour: int) -> str:
    start = dt.datetime(1970, 1, 1) + dt.timedelta(hours=int(hour))
    return f"{start:%Y-%m-%d %H:%M} UTC"


def format_hour_interval(hour: int) -> str:
    """The hour starting ``hour`` h after the epoch as 'YYYY-MM-DD HH:00–HH:00 UTC'."""
    start = dt.datetime(1970, 1, 1) + dt.timedelta(hours=int(hour))
    return f"hour {start:%Y-%m-%d %H:%M}–{start + dt.timedelta(hours=1):%H:%M} UTC"


@dataclass
class Hourly:
    """Hourly values keyed by the start of their hour (hours since the epoch), with where each came from."""

    hour: np.ndarray
    value: np.ndarray
    file_idx: np.ndarray
    line: np.ndarray
    files: list[Path]


def hourly_precipitation(series: Sequence[SmhiSeries], drop_quality: frozenset[str]) -> Hourly:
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
    out = Hourly(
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
            format_hour_interval(out.hour[k + 1]),
            f"this hour is already given by {files[a].name} line {out.line[k]}: precipitation files must not overlap",
        )
    return out


def season_precipitation(
    hourly: Hourly, label: str, h0: int, n_hours: int, fill: str | None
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
            format_hour_interval(h0 + first),
            f"gap: {missing.size} hour(s) of precipitation missing in season {label}, the first at season hour "
            f"{first} (fill them with fill='zero' / --fill zero, or drop fewer quality codes)",
        )
    values[missing] = 0.0
    return values, int(missing.size)


def monthly_temperature(series: Sequence[SmhiSeries], drop_quality: frozenset[str]) -> dict[tuple[int, int], tuple[float, Path, int]]:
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


def monthly_sunshine_factor(series: Sequence[SmhiSeries], drop_quality: frozenset[str]) -> dict[tuple[int, int], tuple[float, int]]:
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
