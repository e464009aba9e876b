"""Fitting the synthetic weather generator to observed seasons (SPEC §4.2; docs/generator.md).

The fit has three parts:

1. **Tables** (direct estimates): per calendar month, empirical quantile tables of dry-spell lengths, wet-spell
   lengths (month of the spell's first hour) and wet-hour amounts (month of the hour). The data are discrete
   (1 h, 0.1 mm); the tables are quantiles of their continuous extension (a value k·r spread uniformly over
   ((k−1)·r, k·r]), so that rounding a sample up to the grid gives back the observed discrete distribution.
   Spells cut by the season's start or end are censored and left out. A month with fewer than
   ``min_month_hours`` hours in the season (December's five days) is pooled with its neighbour inside the season.
2. **Calibration by simulation** (method of moments with common random numbers): with the tables fixed, a fixed
   -seed simulation of ``calibration_seasons`` seasons is compared with the record and updated, for a few
   iterations, (a) per month ``dry_scale`` and ``amount_scale`` so the mean wet-hour fraction and mean total of
   each month match, and (b) the five spreads of :class:`PrecipitationVariability` so that the coefficients of
   variation of the season wet-hour fraction, season intensity (mm per wet hour), season total, monthly wet-hour
   fraction and monthly total match.
3. **Monthly climate**: the mean and sd of each month's temperature (all seasons) and sunshine factor (only the
   seasons whose K_l was measured: the study fills 1989–2007 with the 2008–2018 mean, and such duplicated rows
   are left out), a correlation matrix whose K_l rows and columns are shrunk towards the identity (Schäfer &
   Strimmer 2005, target "D") because 11 years are few for 16 variables, and an OLS regression of the heat index on the March…October part of it.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from fleetsim.exceptions import DataError
from fleetsim.weather.dataset import WeatherDataset
from fleetsim.weather.fit.calibration import calibrate
from fleetsim.weather.fit.statistics import (
    nearest_psd_correlation,
    quantile_table,
    shrunk_correlation,
    spells,
)
from fleetsim.weather.generator import (
    AMOUNT_RESOLUTION_MM,
    SPELL_RESOLUTION_H,
    GeneratorParameters,
    HeatIndexModel,
    MonthlyClimate,
    MonthPrecipitation,
    PrecipitationVariability,
    month_of_hour,
)

log = logging.getLogger(__name__)


#: Probability grid of the quantile tables: 5 % steps in the body, finer in the upper tail, where the long dry
#: spells and heavy hours are.
DEFAULT_PROBABILITIES: tuple[float, ...] = (
    *(round(0.05 * i, 2) for i in range(18)),
    0.9, 0.92, 0.94, 0.96, 0.97, 0.98, 0.985, 0.99, 0.995, 0.998, 0.999, 1.0,
)  # fmt: skip

_MONTH_ABBR = ("jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec")


# ---------------------------------------------------------------------------------------------- input handling
def _month_columns(frame: pd.DataFrame, what: str) -> dict[int, str]:
    cols: dict[int, str] = {}
    for c in frame.columns:
        key = str(c).strip().lower()
        if key[:3] in _MONTH_ABBR and (len(key) == 3 or key[3:] in ("_c", "_kl", "")):
            cols[_MONTH_ABBR.index(key[:3]) + 1] = c
    if not cols:
        raise DataError(what, "columns", list(frame.columns), "no month columns (mar, apr, … or mar_c, …)")
    return dict(sorted(cols.items()))


def _indexed_by_season(frame: pd.DataFrame) -> pd.DataFrame:
    if "season" in frame.columns:
        frame = frame.set_index("season")
    frame = frame.copy()
    frame.index = frame.index.map(str)
    return frame


def _filled_rows(frame: pd.DataFrame) -> list[str]:
    """Labels of rows that repeat another row exactly (the study's K_l fill for 1989–2007)."""
    rounded = frame.round(9)
    dup = rounded.duplicated(keep=False)
    return [str(i) for i in frame.index[dup.to_numpy()]]


# ---------------------------------------------------------------------------------------------- the fit
def fit(
    precipitation_by_season: Mapping[str, np.ndarray],
    temperature: pd.DataFrame,
    sunshine: pd.DataFrame,
    *,
    season_start: str = "03-16",
    sunshine_seasons: Iterable[str] | None = None,
    probabilities: Sequence[float] = DEFAULT_PROBABILITIES,
    min_month_hours: int = 360,
    calibration_seasons: int = 2000,
    calibration_iterations: int = 6,
    calibration_seed: int = 1,
    fitted_from: Mapping[str, Any] | None = None,
) -> GeneratorParameters:
    """Fit the generator's parameters to observed seasons.

    Parameters
    ----------
    precipitation_by_season : label → hourly precipitation [mm] from the season start (all of equal length).
    temperature : one row per season (index or column ``season`` = the labels), monthly mean temperatures
        [°C] in columns ``mar_c`` … ``oct_c`` (or ``mar`` …), and ``heat_index`` [-].
    sunshine : one row per season, monthly K_l [-] in columns ``mar`` … ``oct``.
    season_start : "MM-DD" of hour 0.
    sunshine_seasons : the seasons whose K_l was measured; None: every row that does not repeat another row
        exactly (the study fills 1989–2007 with one constant row).
    probabilities : probability grid of the quantile tables.
    min_month_hours : a month with fewer hours in the season is pooled with its neighbour [h].
    calibration_seasons, calibration_iterations, calibration_seed : size, number of rounds and seed of the
        calibration simulation (common random numbers: the same seed every round).
    fitted_from : provenance recorded in the parameters (description, files with SHA-256, stations, licence).

    Raises
    ------
    DataError : inputs missing, of unequal length, or not matching between the tables.
    """
    labels = [str(k) for k in precipitation_by_season]
    precip = _precipitation_matrix(precipitation_by_season)
    n_hours = precip.shape[1]
    months = month_of_hour(n_hours, season_start)
    probs = np.asarray(probabilities, dtype=float)

    tables = _fit_tables(precip, months, probs, min_month_hours)
    p0 = float(np.clip((precip[:, 0] > 0).mean(), 0.01, 0.99))
    climate, heat = _fit_climate(temperature, sunshine, labels, sunshine_seasons)

    params = GeneratorParameters(
        season_start=season_start,
        probabilities=tuple(float(p) for p in probs),
        initial_wet_probability=p0,
        months=tables,
        variability=PrecipitationVariability(),
        climate=climate,
        heat_index=heat,
        fitted_from=dict(fitted_from or {}),
    )
    return calibrate(params, precip, months, n_hours, calibration_seasons, calibration_iterations, calibration_seed)


def _precipitation_matrix(precipitation_by_season: Mapping[str, np.ndarray]) -> np.ndarray:
    """(n_seasons, n_hours) precipitation [mm], checked: three or more seasons, all as long, no gap, none < 0."""
    labels = [str(k) for k in precipitation_by_season]
    if len(labels) < 3:
        raise DataError("precipitation", "seasons", labels, "at least three seasons are needed to fit")
    lengths = {len(np.asarray(v)) for v in precipitation_by_season.values()}
    if len(lengths) != 1:
        raise DataError("precipitation", "seasons", sorted(lengths), "all seasons must have the same length")
    precip = np.vstack([np.asarray(precipitation_by_season[k], dtype=float) for k in precipitation_by_season])
    if np.isnan(precip).any() or (precip < 0).any():
        raise DataError("precipitation", "values", None, "negative or missing values cannot be fitted")
    return precip


def _fit_tables(
    precip: np.ndarray, months: np.ndarray, probs: np.ndarray, min_month_hours: int
) -> tuple[MonthPrecipitation, ...]:
    season_months = [int(m) for m in np.unique(months)]
    hours_in = {m: int((months == m).sum()) for m in season_months}
    # Pool short months with the neighbour inside the season that has the most hours.
    pool_of = {}
    for m in season_months:
        if hours_in[m] >= min_month_hours:
            pool_of[m] = m
        else:
            neighbours = [x for x in (m - 1, m + 1) if x in hours_in and hours_in[x] >= min_month_hours]
            pool_of[m] = max(neighbours, key=lambda x: hours_in[x]) if neighbours else m
    dry_by: dict[int, list[np.ndarray]] = {m: [] for m in season_months}
    wet_by: dict[int, list[np.ndarray]] = {m: [] for m in season_months}
    for row in precip:
        starts, lengths, is_wet = spells(row > 0)
        keep = np.ones(starts.size, dtype=bool)
        keep[0] = keep[-1] = False  # censored by the season's start and end
        start_month = months[starts]
        for m in season_months:
            sel = keep & np.isin(start_month, [x for x in season_months if pool_of[x] == m])
            dry_by[m].append(lengths[sel & ~is_wet])
            wet_by[m].append(lengths[sel & is_wet])
    out = []
    for m in season_months:
        if pool_of[m] != m:
            continue
        pooled_hours = np.isin(months, [x for x in season_months if pool_of[x] == m])
        amounts = precip[:, pooled_hours]
        amounts = amounts[amounts > 0]
        dry = np.concatenate(dry_by[m])
        wet = np.concatenate(wet_by[m])
        if dry.size < 10 or wet.size < 10 or amounts.size < 10:
            raise DataError("precipitation", f"month {m}", int(min(dry.size, wet.size)), "too few spells to fit")
        out.append(
            MonthPrecipitation(
                month=m,
                dry_spell_h=tuple(quantile_table(dry, SPELL_RESOLUTION_H, probs)),
                wet_spell_h=tuple(quantile_table(wet, SPELL_RESOLUTION_H, probs)),
                amount_mm=tuple(quantile_table(amounts, AMOUNT_RESOLUTION_MM, probs)),
            )
        )
    by_month = {mp.month: mp for mp in out}
    # A pooled month gets its owner's tables but its own calibration scales (its own mean wet fraction/total).
    out += [replace(by_month[pool_of[m]], month=m) for m in season_months if pool_of[m] != m]
    return tuple(sorted(out, key=lambda mp: mp.month))


def _fit_climate(
    temperature: pd.DataFrame,
    sunshine: pd.DataFrame,
    labels: Sequence[str],
    sunshine_seasons: Iterable[str] | None,
) -> tuple[MonthlyClimate, HeatIndexModel]:
    temp = _indexed_by_season(temperature)
    sun = _indexed_by_season(sunshine)
    missing = [x for x in labels if x not in temp.index]
    if missing:
        raise DataError("temperature", "season", missing, "no temperature row for these precipitation seasons")
    if "heat_index" not in temp.columns:
        raise DataError("temperature", "columns", list(temp.columns), "a heat_index column is required")
    tcols = _month_columns(temp.drop(columns=["heat_index"]), "temperature")
    scols = _month_columns(sun, "sunshine")
    if list(tcols) != list(scols):
        raise DataError("sunshine", "columns", list(scols), f"the months of the temperature table {list(tcols)}")
    cmonths = list(tcols)
    t = temp.loc[labels, list(tcols.values())].to_numpy(dtype=float)
    heat_obs = temp.loc[labels, "heat_index"].to_numpy(dtype=float)
    sun_in = sun.loc[[x for x in labels if x in sun.index], list(scols.values())].astype(float)
    if sunshine_seasons is None:
        filled = set(_filled_rows(sun_in))
        measured = [x for x in sun_in.index if x not in filled]
    else:
        measured = [str(x) for x in sunshine_seasons]
    if len(measured) < 3:
        raise DataError("sunshine", "seasons", measured, "at least three seasons of measured K_l are needed")
    log.info("sunshine factor spread from %d measured seasons: %s", len(measured), measured)
    k = sun_in.loc[measured].to_numpy(dtype=float)
    t_meas = temp.loc[measured, list(tcols.values())].to_numpy(dtype=float)

    # T–T block: the sample correlation of all seasons (30 seasons for 8 months is well determined, and
    # shrinking it would shrink the spread of the heat index, a sum over months). Blocks with K_l: the measured
    # seasons only (11 for 16 variables), shrunk.
    r_tt = np.corrcoef(t, rowvar=False)
    r_joint, _lam_k = shrunk_correlation(np.hstack([t_meas, k]))
    n = len(cmonths)
    corr = r_joint.copy()
    corr[:n, :n] = r_tt
    corr = nearest_psd_correlation(corr)
    sd = np.concatenate([t.std(axis=0, ddof=1), k.std(axis=0, ddof=1)])
    climate = MonthlyClimate(
        months=tuple(cmonths),
        temperature_mean_c=tuple(float(x) for x in t.mean(axis=0)),
        sunshine_factor_mean=tuple(float(x) for x in k.mean(axis=0)),
        sd=tuple(float(x) for x in sd),
        correlation=tuple(tuple(float(x) for x in row) for row in corr),
    )
    return climate, _fit_heat_index(t, heat_obs)


def _fit_heat_index(t: np.ndarray, heat_obs: np.ndarray) -> HeatIndexModel:
    """OLS of the heat index on J = Σ (T_m / 5)^1.514 of the months given (rows: seasons; T [°C])."""
    exponent = HeatIndexModel.__dataclass_fields__["exponent"].default
    j = np.array([np.sum((row[row > 0] / 5.0) ** exponent) for row in t])
    slope, intercept = np.polyfit(j, heat_obs, 1)
    resid = heat_obs - (intercept + slope * j)
    return HeatIndexModel(
        intercept=float(intercept),
        slope=float(slope),
        residual_sd=float(np.sqrt((resid**2).sum() / max(len(j) - 2, 1))),
        exponent=float(exponent),
    )


def fit_dataset(dataset: WeatherDataset, **kwargs: Any) -> GeneratorParameters:
    """Fit to the seasons of an observed :class:`WeatherDataset` (all seasons; select beforehand if needed).

    Temperatures and sunshine factors are taken for the months every season has; keyword arguments go to
    :func:`fit`.
    """
    seasons = list(dataset.seasons)
    if not seasons:
        raise DataError(dataset.name, "seasons", 0, "the dataset has no season to fit")
    starts = {s.season_start for s in seasons}
    if len(starts) != 1:
        raise DataError(dataset.name, "season_start", sorted(starts), "all seasons must start on the same date")
    temp = np.vstack([s.air_temperature_c for s in seasons])
    sun = np.vstack([s.sunshine_factor for s in seasons])
    cmonths = [m for m in range(12) if not np.isnan(temp[:, m]).any() and not np.isnan(sun[:, m]).any()]
    labels = [s.label for s in seasons]
    tframe = pd.DataFrame(temp[:, cmonths], index=labels, columns=[f"{_MONTH_ABBR[m]}_c" for m in cmonths])
    tframe["heat_index"] = [s.heat_index for s in seasons]
    sframe = pd.DataFrame(sun[:, cmonths], index=labels, columns=[_MONTH_ABBR[m] for m in cmonths])
    kwargs.setdefault("season_start", starts.pop())
    kwargs.setdefault("fitted_from", {"description": f"weather dataset {dataset.name!r}", **dataset.metadata})
    return fit({s.label: s.precipitation_mm for s in seasons}, tframe, sframe, **kwargs)
