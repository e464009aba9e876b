"""Statistics of a weather dataset: precipitation and soil workability per season (SPEC §4.1, §4.2, §4.4).

These are the figures the synthetic generator is validated on (SPEC §4.2) and that ``fleetsim weather stats``
prints: season totals, wet-hour fraction, the longest dry spell, and the fraction of hours workable for tillage
and for ploughing over the season and over spring.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from fleetsim.physics.soil import SoilWaterBalance, soil_water_balance
from fleetsim.physics.soil_parameters import SoilParameters
from fleetsim.physics.workability import threshold_mm, workable_mask
from fleetsim.refdata.soils import get_soil
from fleetsim.weather.dataset import WeatherDataset, WeatherSeason

#: Columns of :func:`dataset_statistics`, in order.
COLUMNS: tuple[str, ...] = (
    "season",
    "precipitation_total_mm",
    "wet_hour_fraction",
    "longest_dry_spell_h",
    "workable_fraction_tillage",
    "workable_fraction_ploughing",
    "workable_fraction_tillage_spring",
    "workable_fraction_ploughing_spring",
)

HOURS_PER_DAY = 24


def wet_hour_fraction(precipitation_mm: np.ndarray) -> float:
    """Fraction of hours with precipitation > 0 [-].

    Parameters
    ----------
    precipitation_mm : precipitation in each hour [mm].
    """
    p = np.asarray(precipitation_mm, dtype=float)
    return float(np.mean(p > 0)) if p.size else float("nan")


def longest_dry_spell_h(precipitation_mm: np.ndarray) -> int:
    """Length of the longest run of consecutive hours with zero precipitation [h].

    Parameters
    ----------
    precipitation_mm : precipitation in each hour [mm].
    """
    dry = np.asarray(precipitation_mm, dtype=float) <= 0
    if not dry.any():
        return 0
    # run lengths from the positions where dryness switches on and off
    edges = np.diff(np.concatenate(([0], dry.astype(np.int8), [0])))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    return int(np.max(ends - starts))


def season_water_balance(season: WeatherSeason, soil: SoilParameters, **kw: Any) -> SoilWaterBalance:
    """:func:`fleetsim.physics.soil.soil_water_balance` of one weather season (monthly T_a and K_l spread over its hours).

    Months without monthly data take the nearest month's value (``WeatherSeason.hourly_monthly``): the
    study's tables cover March…October, so November and December use October's. ``kw`` as
    :func:`~fleetsim.physics.soil.soil_water_balance` (``substeps_per_hour``, ``initial_moisture_mm``, …).
    """
    return soil_water_balance(
        season.precipitation_mm,
        season.hourly_monthly(season.air_temperature_c),
        season.hourly_monthly(season.sunshine_factor),
        season.heat_index,
        soil,
        **kw,
    )


def _season_row(
    season: WeatherSeason, soil: SoilParameters, tillage_mm: float, ploughing_mm: float, spring_h: int
) -> dict[str, object]:
    p = season.precipitation_mm
    moisture_mm = season_water_balance(season, soil).moisture_mm
    tillage = workable_mask(moisture_mm[:-1], tillage_mm)
    ploughing = workable_mask(moisture_mm[:-1], ploughing_mm)
    spring = slice(0, min(spring_h, p.size))
    row = {
        "season": season.label,
        "precipitation_total_mm": float(p.sum()),
        "wet_hour_fraction": wet_hour_fraction(p),
        "longest_dry_spell_h": longest_dry_spell_h(p),
        "workable_fraction_tillage": float(tillage.mean()),
        "workable_fraction_ploughing": float(ploughing.mean()),
        "workable_fraction_tillage_spring": float(tillage[spring].mean()),
        "workable_fraction_ploughing_spring": float(ploughing[spring].mean()),
    }
    return row


def dataset_statistics(
    dataset: WeatherDataset,
    soil: str = "clay loam",
    tillage: str | float = "0.85*FC",
    ploughing: str | float = "1.10*FC",
    spring_days: int = 61,
) -> pd.DataFrame:
    """Per-season statistics and a final ``all`` row.

    Parameters
    ----------
    dataset : the weather dataset.
    soil : soil name (``data/soils.csv``) for the water balance (SPEC §4.3).
    tillage, ploughing : workability criteria (SPEC §4.4), e.g. ``"0.85*FC"`` or a moisture in mm.
    spring_days : length of spring from the season start [d] (SPEC §13.1: the first 61 days).

    Returns
    -------
    DataFrame with the columns :data:`COLUMNS`. ``precipitation_total_mm`` [mm per season], ``wet_hour_fraction``
    [-], ``longest_dry_spell_h`` [h], ``workable_fraction_*`` [-] (hours whose start moisture is at or below the
    threshold). The ``all`` row: ``precipitation_total_mm`` the mean season total, fractions
    pooled over all hours (hour-weighted means), ``longest_dry_spell_h`` the longest of any season (spells are not
    joined across seasons).
    """
    soil_params = get_soil(soil)
    tillage_mm = threshold_mm(tillage, soil_params, field="tillage")
    ploughing_mm = threshold_mm(ploughing, soil_params, field="ploughing")
    spring_h = int(spring_days) * HOURS_PER_DAY
    rows = []
    for season in dataset.seasons:
        rows.append(_season_row(season, soil_params, tillage_mm, ploughing_mm, spring_h))
    frame = pd.DataFrame(rows, columns=list(COLUMNS))
    if rows:
        n = np.array([s.n_hours for s in dataset.seasons], dtype=float)
        spring_n = np.minimum(n, spring_h)

        def pooled(column: str, weights: np.ndarray) -> float:
            return float(np.sum(frame[column].to_numpy(dtype=float) * weights) / np.sum(weights))

        all_row = {
            "season": "all",
            "precipitation_total_mm": float(frame["precipitation_total_mm"].mean()),
            "wet_hour_fraction": pooled("wet_hour_fraction", n),
            "longest_dry_spell_h": int(frame["longest_dry_spell_h"].max()),
            "workable_fraction_tillage": pooled("workable_fraction_tillage", n),
            "workable_fraction_ploughing": pooled("workable_fraction_ploughing", n),
            "workable_fraction_tillage_spring": pooled("workable_fraction_tillage_spring", spring_n),
            "workable_fraction_ploughing_spring": pooled("workable_fraction_ploughing_spring", spring_n),
        }
        frame = pd.concat([frame, pd.DataFrame([all_row], columns=list(COLUMNS))], ignore_index=True)
    return frame
