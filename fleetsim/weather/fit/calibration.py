"""Calibration of the generator by simulation (method of moments with common random numbers; docs/generator.md).

With the quantile tables fixed, a fixed-seed simulation is compared with the record and the parameters updated,
for a few rounds: per month ``dry_scale`` and ``amount_scale`` (mean wet-hour fraction and total), the spreads of
:class:`~fleetsim.weather.generator.parameters.PrecipitationVariability` (coefficients of variation of season and
month statistics), and the persistence of amounts inside wet spells.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from fleetsim.weather.fit.statistics import (
    cv,
    season_precipitation_statistics,
    structure,
)
from fleetsim.weather.generator import (
    GeneratorParameters,
    MonthPrecipitation,
    PrecipitationVariability,
    generate,
)

log = logging.getLogger(__name__)


def _simulate(params: GeneratorParameters, n: int, seed: int, n_hours: int, season_start: str) -> np.ndarray:
    """(n, n_hours) precipitation [mm] of ``n`` seasons of :func:`~fleetsim.weather.generator.sampling.generate`."""
    seasons = generate(params, n, seed, n_hours=n_hours, season_start=season_start).seasons
    return np.vstack([s.precipitation_mm for s in seasons])


def _statistics(precip: np.ndarray, months: np.ndarray) -> dict[str, np.ndarray]:
    stats = season_precipitation_statistics(precip, months)
    stats.update(structure(precip))
    return stats


def _targets(stats: Mapping[str, np.ndarray], full_months: Sequence[int]) -> dict[str, float]:
    """The scalar statistics the spreads and persistence are calibrated to."""
    idx = np.asarray(full_months) - 1
    return {
        **{k: float(stats[k]) for k in ("amount_lag1", "amount_lag3", "length_intensity")},
        "season_wet_cv": float(cv(stats["wet_fraction"])),
        "season_intensity_cv": float(cv(stats["intensity_mm"])),
        "season_total_cv": float(cv(stats["total_mm"])),
        "month_wet_cv": float(np.mean(cv(stats["month_wet_fraction"][:, idx]))),
        "month_total_cv": float(np.mean(cv(stats["month_total_mm"][:, idx]))),
    }


def _month_means(stats: Mapping[str, np.ndarray], season_months: Sequence[int]) -> tuple[dict[int, float], dict[int, float]]:
    """Mean wet-hour fraction [-] and mean total [mm] of each month of the season."""
    cols = np.asarray(season_months) - 1
    wet = dict(zip(season_months, stats["month_wet_fraction"][:, cols].mean(axis=0)))
    total = dict(zip(season_months, stats["month_total_mm"][:, cols].mean(axis=0)))
    return wet, total


@dataclass
class _State:
    """What the calibration updates from round to round (the month scales live in the parameters)."""

    s: dict[str, float]  # sd of ln W, ln V per season ("sw", "sv") and per month ("mw", "mv")
    cov: float  # covariance of the season's ln W and ln V
    phi: float
    a2: float
    rho_l: float

    def variability(self) -> PrecipitationVariability:
        s = self.s
        rho = float(np.clip(self.cov / (s["sw"] * s["sv"]), -0.95, 0.95)) if s["sw"] * s["sv"] > 0 else 0.0
        return PrecipitationVariability(
            season_occurrence_sd=s["sw"],
            season_intensity_sd=s["sv"],
            season_correlation=rho,
            month_occurrence_sd=s["mw"],
            month_intensity_sd=s["mv"],
            amount_lag1_correlation=self.phi,
            amount_spell_share=self.a2,
            amount_length_correlation=self.rho_l,
        )


def calibrate(
    params: GeneratorParameters,
    precip: np.ndarray,
    months: np.ndarray,
    n_hours: int,
    n_sim: int,
    iterations: int,
    seed: int,
) -> GeneratorParameters:
    """``params`` with month scales, spreads and persistence calibrated to the observed ``precip`` [mm].

    Parameters
    ----------
    params : parameters with the fitted quantile tables.
    precip : (n_seasons, n_hours) observed precipitation [mm]; months : calendar month of each hour.
    n_sim, iterations, seed : seasons simulated per round, number of rounds, and the seed of every round (common
        random numbers).
    """
    obs = _statistics(precip, months)
    season_months = [int(m) for m in np.unique(months)]
    full_months = [m for m in season_months if (months == m).sum() >= 672]
    target = _targets(obs, full_months)
    obs_wet, obs_total = _month_means(obs, season_months)
    state = _State(s={"sw": 0.1, "sv": 0.1, "mw": 0.1, "mv": 0.1}, cov=0.0, phi=float(target["amount_lag1"]),
                   a2=0.2, rho_l=0.5)
    for it in range(iterations):
        params = replace(params, variability=state.variability())
        sim = _statistics(_simulate(params, n_sim, seed, n_hours, params.season_start), months)
        got = _targets(sim, full_months)
        sim_wet, sim_total = _month_means(sim, season_months)
        log.info("calibration round %d: %s (target %s)", it, got, target)
        new_months = tuple(_rescaled(mp, obs_wet, obs_total, sim_wet, sim_total) for mp in params.months)
        _update(state, target, got)
        params = replace(params, months=new_months)
    return replace(params, variability=state.variability())


def _rescaled(
    mp: MonthPrecipitation,
    obs_wet: Mapping[int, float],
    obs_total: Mapping[int, float],
    sim_wet: Mapping[int, float],
    sim_total: Mapping[int, float],
) -> MonthPrecipitation:
    """Monthly means: the odds of a dry hour ∝ dry-spell length; the intensity ∝ amount scale."""
    w_obs, w_sim = obs_wet[mp.month], sim_wet[mp.month]
    t_obs, t_sim = obs_total[mp.month], sim_total[mp.month]
    w_obs, w_sim = float(np.clip(w_obs, 1e-4, 0.9999)), float(np.clip(w_sim, 1e-4, 0.9999))
    dry_factor = ((1 - w_obs) / w_obs) / ((1 - w_sim) / w_sim)
    amount_factor = (t_obs / w_obs) / (t_sim / w_sim)
    return replace(mp, dry_scale=mp.dry_scale * dry_factor, amount_scale=mp.amount_scale * amount_factor)


def _update(state: _State, target: Mapping[str, float], got: Mapping[str, float]) -> None:
    """One round's update of the spreads and the persistence of amounts (in place)."""
    s = state.s
    # Spreads: in log terms CV² ≈ variance, so add the missing variance to the factor's.
    s["sw"] = float(np.sqrt(max(0.0, s["sw"] ** 2 + target["season_wet_cv"] ** 2 - got["season_wet_cv"] ** 2)))
    s["sv"] = float(
        np.sqrt(max(0.0, s["sv"] ** 2 + target["season_intensity_cv"] ** 2 - got["season_intensity_cv"] ** 2))
    )
    state.cov += (target["season_total_cv"] ** 2 - got["season_total_cv"] ** 2) / 2
    state.cov = float(np.clip(state.cov, -0.95 * s["sw"] * s["sv"], 0.95 * s["sw"] * s["sv"]))
    s["mw"] = float(np.sqrt(max(0.0, s["mw"] ** 2 + target["month_wet_cv"] ** 2 - got["month_wet_cv"] ** 2)))
    # the month intensity factor carries what the monthly total still lacks beyond occurrence
    s["mv"] = float(np.sqrt(max(0.0, s["mv"] ** 2 + target["month_total_cv"] ** 2 - got["month_total_cv"] ** 2)))
    # Persistence of amounts inside wet spells (rounding to 0.1 mm weakens the latent φ).
    state.phi = float(np.clip(state.phi + target["amount_lag1"] - got["amount_lag1"], 0.0, 0.99))
    state.a2 = float(np.clip(state.a2 + target["amount_lag3"] - got["amount_lag3"], 0.0, 0.95))
    state.rho_l = float(
        np.clip(state.rho_l + (target["length_intensity"] - got["length_intensity"]) / max(np.sqrt(state.a2), 0.2),
                -1, 1)
    )
