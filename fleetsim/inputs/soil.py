"""A season's soil (SPEC §4.3–§4.4): the water balance of a weather season and one workability series per criterion.

The balance of one season is :func:`fleetsim.weather.stats.season_water_balance` (the physics of
:func:`fleetsim.physics.soil.soil_water_balance` on the season's hourly arrays); this module adds the farm's soil
settings and its workability criteria.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from fleetsim.config.schema import FarmSpec, SoilModelSpec
from fleetsim.physics.soil_parameters import SoilParameters
from fleetsim.physics.workability import Workability, threshold_mm
from fleetsim.refdata.soils import get_soil
from fleetsim.weather.dataset import WeatherSeason
from fleetsim.weather.stats import season_water_balance

#: Spring for the spring workable fractions: the first 61 days (SPEC §13.1, L2020 Table 2).
SPRING_HOURS = 61 * 24

#: The criteria of tillage and ploughing, always computed (SPEC §4.4).
TILLAGE_CRITERION = "0.85*FC"
PLOUGHING_CRITERION = "1.10*FC"


@dataclass(frozen=True)
class SeasonSoil:
    """Workability per criterion for one season (keyed by the criterion as written, e.g. '0.85*FC')."""

    workability: dict[str, Workability]
    tillage: Workability
    ploughing: Workability
    n_hours: int


def season_workability(
    season: WeatherSeason,
    soil: SoilParameters | str,
    criteria: Mapping[str, str | float],
    **balance_kw: Any,
) -> dict[str, Workability]:
    """Run the season's soil water balance once and derive one :class:`Workability` per criterion (SPEC §4.4).

    Parameters
    ----------
    season : the weather season.
    soil : the soil or its name.
    criteria : ``{name: criterion}``, e.g. ``{"tillage": "0.85*FC", "ploughing": "1.10*FC"}``.
    **balance_kw : passed to :func:`fleetsim.physics.soil.soil_water_balance` (``substeps_per_hour``, …).

    Returns
    -------
    ``{name: Workability}`` in the order of ``criteria``.
    """
    soil = get_soil(soil)
    thresholds = {name: threshold_mm(c, soil, field=f"workability.{name}") for name, c in criteria.items()}
    balance = season_water_balance(season, soil, **balance_kw)
    moisture = balance.moisture_start_of_hour_mm
    return {name: Workability.from_moisture(moisture, value) for name, value in thresholds.items()}


def season_soil(farm: FarmSpec, season: WeatherSeason) -> SeasonSoil:
    """The soil balance and workability of one season for a farm (cached on the farm's soil settings)."""
    criteria = {farm.workability.default, *map(str, farm.workability.by_operation.values())}
    criteria |= {TILLAGE_CRITERION, PLOUGHING_CRITERION}
    return _season_soil(farm.soil, farm.soil_model, tuple(sorted(map(str, criteria))), season)


_SOIL_CACHE: dict[tuple, SeasonSoil] = {}
_SOIL_CACHE_MAX = 256


def _season_soil(soil_name: str, soil_model: SoilModelSpec, criteria: tuple[str, ...], season: WeatherSeason) -> SeasonSoil:
    key = (soil_name, soil_model, criteria, season.label, season.heat_index,
           hash(season.precipitation_mm.tobytes()), season.air_temperature_c.tobytes(), season.sunshine_factor.tobytes())
    hit = _SOIL_CACHE.get(key)
    if hit is not None:
        return hit
    soil = get_soil(soil_name)
    if soil_model.k_sat_factor != 1.0:
        soil = replace(soil, k_sat_mm_per_d=soil.k_sat_mm_per_d * soil_model.k_sat_factor)
    balance = season_water_balance(
        season,
        soil,
        substeps_per_hour=soil_model.substeps_per_hour,
        initial_moisture_mm=None if soil_model.initial_moisture == "field_capacity" else float(soil_model.initial_moisture),
        negative_temperature_et=soil_model.negative_temperature_et,
    )
    moisture = balance.moisture_start_of_hour_mm
    work = {c: Workability.from_moisture(moisture, threshold_mm(_criterion(c), soil, field="workability")) for c in criteria}
    out = SeasonSoil(workability=work, tillage=work[TILLAGE_CRITERION], ploughing=work[PLOUGHING_CRITERION],
                     n_hours=season.n_hours)
    if len(_SOIL_CACHE) >= _SOIL_CACHE_MAX:
        _SOIL_CACHE.pop(next(iter(_SOIL_CACHE)))
    _SOIL_CACHE[key] = out
    return out


def _criterion(c: str) -> str | float:
    """A criterion as written in the farm: a number of mm as a float, anything else as the string."""
    try:
        return float(c)
    except ValueError:
        return c
