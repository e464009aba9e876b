"""Plausibility of imported seasons: a record in the wrong unit, and seasons shorter than the study's calendar.

An import refuses an implausible record unless told to accept it (``--accept-implausible``); a short season is
warned of. Both return one line per season, for the command line to print.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Iterable

from fleetsim.weather.dataset import WeatherSeason

#: Plausibility of a precipitation record (an import checks it; ``--accept-implausible`` overrides): a season's total
#: scaled to a year, and the mean amount of its wet hours. Farmland stations get 400–2000 mm a year and wet hours
#: average 0.5–2 mm (Uppsala: 880 mm/year scaled, 0.8 mm/h); ten times that is the sign of data in 0.1 mm.
PLAUSIBLE_ANNUAL_TOTAL_MM = 3000.0
PLAUSIBLE_WET_HOUR_MEAN_MM = 5.0
#: The study's calendar ends on 1 November (L2020 Table 2: 5520 h from 16 March); a shorter season is warned of.
CALENDAR_END = "11-01"


def implausible_seasons(seasons: Iterable[WeatherSeason]) -> list[str]:
    """One line per season whose precipitation is implausible (see the limits above), naming season and value."""
    out = []
    for s in seasons:
        p = s.precipitation_mm
        total = float(p.sum())
        annual = total * 8760.0 / max(p.size, 1)
        wet = p[p > 0]
        mean_wet = float(wet.mean()) if wet.size else 0.0
        if annual > PLAUSIBLE_ANNUAL_TOTAL_MM:
            out.append(f"season {s.label}: {total:.0f} mm in {p.size} h ({annual:.0f} mm a year scaled), above "
                       f"{PLAUSIBLE_ANNUAL_TOTAL_MM:.0f} mm a year")
        elif mean_wet > PLAUSIBLE_WET_HOUR_MEAN_MM:
            out.append(f"season {s.label}: wet hours average {mean_wet:.2f} mm, above {PLAUSIBLE_WET_HOUR_MEAN_MM:g} mm")
    return out


def short_seasons(seasons: Iterable[WeatherSeason], until: str = CALENDAR_END) -> list[str]:
    """One line per season that ends before ``until`` ("MM-DD") of its year: later field work would be left undone."""
    out = []
    for s in seasons:
        need = s.hour_of_date(until)
        if s.n_hours < need:
            end = s.start + dt.timedelta(hours=s.n_hours)
            out.append(f"season {s.label}: {s.n_hours} h, to {end:%d %B}; the study's calendar runs to 1 November "
                       f"({need} h): later field work will be left undone")
    return out
