"""Deterministic generation of synthetic seasons from the generator's parameters (SPEC §4.2).

Model (docs/generator.md gives the reasons and the validation numbers):

- **Precipitation occurrence** is an alternating renewal process of dry and wet spells. A spell's length is drawn
  from the distribution of the calendar month in which it starts (an empirical quantile table of the observed
  spells, 1-h resolution). A first-order wet/dry Markov chain gives geometric dry spells and under-produces the long
  dry spells that decide workability; spell durations do not.
- **Amounts** of wet hours are drawn independently from the month's empirical quantile table (0.1 mm
  resolution) and rounded up to the 0.1 mm grid, so every wet hour holds ≥ 0.1 mm.
- **Year-to-year and month-to-month variability**: a season-level pair of log-normal factors (occurrence W,
  intensity V, correlated) and a month-level pair (independent per month) multiply, respectively, the
  *rate* of wet spells (dry-spell lengths are divided by W) and the amounts (multiplied by V). Their spreads are
  fitted (:mod:`fleetsim.weather.fit`) so that the spread of season and monthly wet-hour fractions, intensities
  and totals matches the record.
- **Monthly climate**: March…October mean air temperatures and sunshine factors K_l are one multivariate normal
  draw (observed means, standard deviations and a shrunk correlation matrix). The Thornthwaite heat index is
  ``I = a + b J + e`` with J the March…October part of the index, as regressed on the record.

Every season draws from its own ``numpy.random.Generator(SeedSequence(seed).spawn(n)[k])``, so season k is the
same whatever the number of seasons asked for.
"""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.special import ndtr, ndtri

from fleetsim.exceptions import ConfigError
from fleetsim.weather.dataset import NOMINAL_YEAR, WeatherDataset, WeatherSeason
from fleetsim.weather.generator.parameters import (
    AMOUNT_RESOLUTION_MM,
    GENERATOR_NAME,
    MAX_SEASON_HOURS,
    SPELL_RESOLUTION_H,
    GeneratorParameters,
    PrecipitationVariability,
    plain,
)


def month_of_hour(n_hours: int, season_start: str, year: int = NOMINAL_YEAR) -> np.ndarray:
    """Calendar month (1…12) of each hour of a season starting at 00:00 of ``season_start`` in ``year``."""
    month, day = (int(x) for x in season_start.split("-"))
    start = np.datetime64(dt.datetime(year, month, day), "h")
    hours = start + np.arange(n_hours).astype("timedelta64[h]")
    return (hours.astype("datetime64[M]").astype(int) % 12 + 1).astype(np.int8)


def _quantile(u: np.ndarray, probabilities: np.ndarray, table: Sequence[float]) -> np.ndarray:
    """Inverse CDF by linear interpolation of a quantile table."""
    return np.interp(u, probabilities, np.asarray(table, dtype=float))


@dataclass(frozen=True)
class _Tables:
    """Arrays of a parameter set laid out for fast generation (index 0 = January)."""

    probabilities: np.ndarray
    dry: np.ndarray  # (12, n) quantile tables incl. dry_scale
    wet: np.ndarray
    amount: np.ndarray  # incl. amount_scale
    t_mean: np.ndarray
    chol: np.ndarray


def _tables(params: GeneratorParameters) -> _Tables:
    probs = np.asarray(params.probabilities, dtype=float)
    dry = np.empty((12, probs.size))
    wet = np.empty_like(dry)
    amount = np.empty_like(dry)
    for m in range(1, 13):
        mp = params.month(m)
        dry[m - 1] = np.asarray(mp.dry_spell_h) * mp.dry_scale
        wet[m - 1] = mp.wet_spell_h
        amount[m - 1] = np.asarray(mp.amount_mm) * mp.amount_scale
    c = params.climate
    mean = np.concatenate([c.temperature_mean_c, c.sunshine_factor_mean])
    sd = np.asarray(c.sd)
    cov = np.asarray(c.correlation) * np.outer(sd, sd)
    # A symmetric square root (eigen-decomposition) works for semi-definite matrices where Cholesky fails.
    w, v = np.linalg.eigh((cov + cov.T) / 2)
    root = v * np.sqrt(np.clip(w, 0.0, None))
    return _Tables(probs, dry, wet, amount, mean, root)


def generate_season(
    params: GeneratorParameters,
    rng: np.random.Generator,
    label: str,
    *,
    n_hours: int = 6380,
    season_start: str = "03-16",
    _tables_cache: _Tables | None = None,
) -> WeatherSeason:
    """One synthetic season from ``rng`` (see the module docstring for the model).

    Parameters
    ----------
    params : fitted generator parameters.
    rng : the season's own generator; its draws are consumed in a fixed order.
    label : the season's label.
    n_hours : length of the hourly series [h] (≤ 8760).
    season_start : "MM-DD" of hour 0 (months are laid on the non-leap nominal year).
    """
    tab = _tables_cache or _tables(params)
    months = month_of_hour(n_hours, season_start)
    # The draws are consumed in this order (variability, climate, spells, amounts): changing it changes every season.
    occurrence, intensity = _variability_factors(params.variability, rng)
    z_clim = rng.standard_normal(tab.chol.shape[0])
    z_heat = rng.standard_normal()
    temp_c, sun, heat_index = _climate(params, tab, z_clim, float(z_heat))
    wet, wet_spell_u = _spells(params, tab, months, occurrence, rng, n_hours)
    precip = _amounts(tab, months, wet, wet_spell_u, intensity, params.variability, rng)
    return WeatherSeason(
        label=label,
        year=None,
        season_start=season_start,
        precipitation_mm=precip,
        air_temperature_c=temp_c,
        sunshine_factor=sun,
        heat_index=heat_index,
    )


def _variability_factors(var: PrecipitationVariability, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Occurrence and intensity factors W, V per calendar month (index 0 = January) [-]: season × month log-normals.

    A fixed number of draws, so the stream layout never depends on the season length.
    """
    z_season = rng.standard_normal(2)
    z_month = rng.standard_normal((2, 12))
    rho = var.season_correlation
    ln_w = var.season_occurrence_sd * z_season[0] + var.month_occurrence_sd * z_month[0]
    ln_v = var.season_intensity_sd * (rho * z_season[0] + math.sqrt(max(0.0, 1 - rho * rho)) * z_season[1])
    ln_v = ln_v + var.month_intensity_sd * z_month[1]
    return np.exp(ln_w), np.exp(ln_v)


def _spells(
    params: GeneratorParameters,
    tab: _Tables,
    months: np.ndarray,
    occurrence: np.ndarray,
    rng: np.random.Generator,
    n_hours: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The wet-hour mask and the uniforms of the wet spells' lengths (see :func:`_lay_spells`).

    A spell starts at a distinct hour, so a month never needs more draws than it has hours (744): each month has
    its own pre-drawn queue of dry and wet lengths.
    """
    u_first = rng.random()
    u_dry = rng.random((12, 744))
    u_wet = rng.random((12, 744))
    dry_len = np.empty((12, 744), dtype=np.int64)
    wet_len = np.empty((12, 744), dtype=np.int64)
    for m in range(12):
        x_dry = _quantile(u_dry[m], tab.probabilities, tab.dry[m]) / occurrence[m]
        dry_len[m] = np.maximum(1, np.ceil(x_dry / SPELL_RESOLUTION_H - 1e-9)).astype(np.int64)
        x_wet = _quantile(u_wet[m], tab.probabilities, tab.wet[m])
        wet_len[m] = np.maximum(1, np.ceil(x_wet / SPELL_RESOLUTION_H - 1e-9)).astype(np.int64)
    return _lay_spells(months, u_first < params.initial_wet_probability, dry_len, wet_len, u_wet, n_hours)


def _amounts(
    tab: _Tables,
    months: np.ndarray,
    wet: np.ndarray,
    wet_spell_u: np.ndarray,
    intensity: np.ndarray,
    var: PrecipitationVariability,
    rng: np.random.Generator,
) -> np.ndarray:
    """Hourly amounts [mm] of the wet hours, on the observations' 0.1 mm grid.

    One normal innovation per hour (used only where the hour is wet), an AR(1) of normal scores inside each wet
    spell, then the month's quantile function.
    """
    n_hours = wet.size
    eps = rng.standard_normal(n_hours)
    eta = rng.standard_normal(n_hours)
    u_amount = ndtr(_amount_scores(wet, eps, eta, wet_spell_u, var))
    precip = np.zeros(n_hours)
    for m in np.unique(months[wet]):
        sel = wet & (months == m)
        x = _quantile(u_amount[sel], tab.probabilities, tab.amount[m - 1]) * intensity[m - 1]
        precip[sel] = x
    # Round up to the 0.1 mm grid of the observations; a wet hour holds at least 0.1 mm.
    steps = np.maximum(1, np.ceil(precip[wet] / AMOUNT_RESOLUTION_MM - 1e-9))
    precip[wet] = np.round(steps * AMOUNT_RESOLUTION_MM, 1)
    np.minimum(precip, 100.0, out=precip)  # the dataset's accepted range (SPEC §4.1)
    return precip


def _lay_spells(
    months: np.ndarray,
    start_wet: bool,
    dry_len: np.ndarray,
    wet_len: np.ndarray,
    u_wet: np.ndarray,
    n_hours: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Alternate dry and wet spells, each drawn from the queue of the month where it starts.

    Returns the wet-hour mask and, per wet spell in order, the uniform its length was drawn from.
    """
    month_idx = (months.astype(np.int64) - 1).tolist()
    dry_q = dry_len.tolist()
    wet_q = wet_len.tolist()
    used_dry = [0] * 12
    used_wet = [0] * 12
    starts: list[int] = []
    ends: list[int] = []
    spell_u: list[float] = []
    u_q = u_wet.tolist()
    t = 0
    is_wet = bool(start_wet)
    while t < n_hours:
        m = month_idx[t]
        if is_wet:
            length = wet_q[m][used_wet[m]]
            spell_u.append(u_q[m][used_wet[m]])
            used_wet[m] += 1
            starts.append(t)
            ends.append(min(t + length, n_hours))
        else:
            length = dry_q[m][used_dry[m]]
            used_dry[m] += 1
        t += length
        is_wet = not is_wet
    mask = np.zeros(n_hours + 1, dtype=np.int64)
    np.add.at(mask, np.asarray(starts, dtype=np.int64), 1)
    np.add.at(mask, np.asarray(ends, dtype=np.int64), -1)
    return np.cumsum(mask[:-1]) > 0, np.asarray(spell_u, dtype=float)


def _amount_scores(
    wet: np.ndarray, eps: np.ndarray, eta: np.ndarray, spell_u: np.ndarray, var: PrecipitationVariability
) -> np.ndarray:
    """Normal scores of the wet hours' amounts, N(0, 1) marginals: z = a S + √(1−a²) y.

    y is an AR(1) along the spell, y_t = φ y_(t−1) + √(1−φ²) ε_t (y = ε at the spell's first hour); S, common to
    the spell, is ρ_L Φ⁻¹(u_L) + √(1−ρ_L²) η with u_L the uniform of the spell's length and η the innovation
    at its first hour. Vectorised over spells: one step per position inside a spell (spells last hours).
    """
    idx = np.flatnonzero(wet)
    z = np.zeros(wet.size)
    if idx.size == 0:
        return z
    e = eps[idx]
    new_spell = np.ones(idx.size, dtype=bool)
    new_spell[1:] = np.diff(idx) != 1
    first = np.flatnonzero(new_spell)
    run = np.diff(np.append(first, idx.size))
    pos = np.arange(idx.size) - np.repeat(first, run)
    y = e.copy()
    phi = var.amount_lag1_correlation
    c = math.sqrt(max(0.0, 1.0 - phi * phi))
    for j in range(1, int(pos.max()) + 1):
        at = np.flatnonzero(pos == j)
        y[at] = phi * y[at - 1] + c * e[at]
    rho = var.amount_length_correlation
    u_len = np.clip(spell_u[: first.size], 1e-12, 1 - 1e-12)
    common = rho * ndtri(u_len) + math.sqrt(max(0.0, 1.0 - rho * rho)) * eta[idx[first]]
    a2 = var.amount_spell_share
    z[idx] = math.sqrt(a2) * np.repeat(common, run) + math.sqrt(max(0.0, 1.0 - a2)) * y
    return z


def _climate(
    params: GeneratorParameters, tab: _Tables, z: np.ndarray, z_heat: float
) -> tuple[np.ndarray, np.ndarray, float]:
    """Monthly temperatures [°C] and K_l [-] (index 0 = January; NaN outside the model's months) and the heat
    index [-] of one draw: z ~ N(0, I) of the months' joint normal, z_heat of the heat-index residual."""
    c = params.climate
    k = len(c.months)
    x = tab.t_mean + tab.chol @ z
    temp = np.full(12, np.nan)
    sun = np.full(12, np.nan)
    idx = np.asarray(c.months) - 1
    temp[idx] = np.round(x[:k], 2)
    lo, hi = c.sunshine_factor_bounds
    sun[idx] = np.round(np.clip(x[k:], lo, hi), 4)
    hm = params.heat_index
    t = temp[idx]
    j = float(np.sum((t[t > 0] / 5.0) ** hm.exponent))
    heat = hm.intercept + hm.slope * j + hm.residual_sd * z_heat
    # The index of the months given is a floor: the other months can only add to it.
    return temp, sun, float(max(heat, j, 1e-6))


def generate(
    params: GeneratorParameters,
    n_seasons: int,
    seed: int,
    *,
    n_hours: int = 6380,
    season_start: str = "03-16",
    name: str = "synthetic",
) -> WeatherDataset:
    """Generate ``n_seasons`` synthetic seasons, deterministically for ``seed``.

    Season k (label ``str(k + 1)``) draws only from ``Generator(PCG64(SeedSequence(seed).spawn(n_seasons)[k]))``,
    which does not depend on ``n_seasons``.

    Parameters
    ----------
    params : fitted parameters (:func:`~fleetsim.weather.generator.parameter_file.load_parameters` or
        :func:`fleetsim.weather.fit.fit`).
    n_seasons : number of seasons (≥ 1).
    seed : the experiment's seed (non-negative integer).
    n_hours : hours per season [h] (1…8760; 6380 = 16 March … 5 December).
    season_start : "MM-DD" of hour 0.
    name : dataset name.

    Raises
    ------
    ConfigError : n_seasons, seed, n_hours or season_start invalid.
    """
    if isinstance(n_seasons, bool) or not isinstance(n_seasons, (int, np.integer)) or n_seasons < 1:
        raise ConfigError("generate", "n_seasons", n_seasons, "a whole number ≥ 1")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigError("generate", "seed", seed, "a non-negative whole number")
    if isinstance(n_hours, bool) or not isinstance(n_hours, (int, np.integer)) or not 1 <= n_hours <= MAX_SEASON_HOURS:
        raise ConfigError("generate", "n_hours", n_hours, f"a whole number 1…{MAX_SEASON_HOURS}")
    try:
        mm, dd = (int(x) for x in str(season_start).split("-"))
        dt.date(NOMINAL_YEAR, mm, dd)
    except ValueError as exc:
        raise ConfigError("generate", "season_start", season_start, "a date 'MM-DD'") from exc
    tab = _tables(params)
    children = np.random.SeedSequence(int(seed)).spawn(int(n_seasons))
    seasons = tuple(
        generate_season(
            params,
            np.random.Generator(np.random.PCG64(child)),
            str(k + 1),
            n_hours=int(n_hours),
            season_start=season_start,
            _tables_cache=tab,
        )
        for k, child in enumerate(children)
    )
    return WeatherDataset(name=name, seasons=seasons, metadata=synthetic_metadata(params, seed, n_seasons, n_hours))


def synthetic_metadata(params: GeneratorParameters, seed: int, n_seasons: int, n_hours: int) -> dict[str, Any]:
    """Provenance of a synthetic dataset (SPEC §4.1)."""
    ff = plain(dict(params.fitted_from))
    return {
        "kind": "synthetic",
        "generator": GENERATOR_NAME,
        "generator_version": params.generator_version,
        "seed": int(seed),
        "n_seasons": int(n_seasons),
        "n_hours": int(n_hours),
        "fitted_from": ff,
        "stations": plain(ff.get("stations", {})),
        "licence": ff.get(
            "licence", "derived from SMHI open data (CC BY 4.0); the synthetic series themselves carry no record"
        ),
        "units": {
            "precipitation_mm": "mm per hour",
            "air_temperature_c": "°C, monthly mean",
            "sunshine_factor": "K_l = mean daily sunshine hours / 12 h",
            "heat_index": "Thornthwaite annual heat index I",
        },
        "time_zone": ff.get("time_zone", "local standard time as in the fitted record (not stated by the source)"),
        "calendar": f"synthetic seasons have no year; months are laid on the non-leap year {NOMINAL_YEAR}",
    }
