"""The generator's validation criteria (SPEC §4.2): a synthetic sample against the observed seasons.

Used by tests/validation/test_synthetic_weather.py (300 seasons from ten seeds) and printed, for information, by
tools/fit_uppsala_weather.py for the bundled 30 seasons.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from fleetsim.weather.fit.statistics import season_precipitation_statistics, spells
from fleetsim.weather.generator import month_of_hour

#: Criteria of SPEC §4.2 for the generator's distribution (300 or more synthetic seasons) against the 30 observed
#: ones, allowing for the sampling noise of 30 seasons (docs/generator.md explains them):
#: - each monthly mean total and mean wet-hour fraction, and the season wet-hour fraction, inside the 95 %
#:   confidence interval of the observed mean (Student t with n − 1 degrees of freedom);
#: - two-sample Kolmogorov–Smirnov tests of the dry spells ≥ 24 h and of the season totals at p ≥ 0.05;
#: - the workable fractions (tillage, ploughing; season and spring): the mean inside the observed mean's 95 %
#:   interval and a two-sample KS test at p ≥ 0.05.
CONFIDENCE = 0.95
DRY_SPELL_MIN_H = 24
KS_MIN_P = 0.05
SPRING_HOURS = 61 * 24
THRESHOLDS = {"tillage": "0.85*FC", "ploughing": "1.10*FC"}
#: Months compared: those with at least this many hours in the season (December's 5 days are reported only).
MIN_MONTH_HOURS = 360


def mean_interval(observed: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The ``confidence`` interval of the mean of ``observed`` (Student t, n − 1 degrees of freedom)."""
    from scipy import stats

    x = np.asarray(observed, dtype=float)
    half = stats.t.ppf(0.5 + confidence / 2, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size)
    return float(x.mean() - half), float(x.mean() + half)


def _inside(name: str, syn: np.ndarray, obs: np.ndarray) -> dict[str, Any]:
    lo, hi = mean_interval(obs)
    a = float(np.mean(syn))
    return {"criterion": name, "synthetic": a, "observed": float(np.mean(obs)), "low": lo, "high": hi,
            "passed": lo <= a <= hi}


def _ks(name: str, syn: np.ndarray, obs: np.ndarray) -> dict[str, Any]:
    from scipy import stats

    p = float(stats.ks_2samp(syn, obs).pvalue)
    return {"criterion": name, "synthetic": float(np.median(syn)), "observed": float(np.median(obs)), "p": p,
            "passed": p >= KS_MIN_P}


def long_dry_spells(precip_mm: np.ndarray, min_hours: int = DRY_SPELL_MIN_H) -> np.ndarray:
    """Lengths [h] of the uncensored dry spells of at least ``min_hours`` in each row, pooled."""
    out = []
    for row in np.atleast_2d(precip_mm):
        starts, lengths, is_wet = spells(row > 0)
        keep = np.ones(starts.size, dtype=bool)
        keep[[0, -1]] = False
        out.append(lengths[keep & ~is_wet & (lengths >= min_hours)])
    return np.concatenate(out) if out else np.zeros(0, np.int64)


def workable_fractions(seasons: Sequence[Any], soil: str = "clay loam") -> dict[str, np.ndarray]:
    """Fraction of hours workable per season, whole season and the first 61 days, per threshold of SPEC §4.4.

    Returns ``{"tillage": (n,), "ploughing": (n,), "tillage_spring": (n,), "ploughing_spring": (n,)}``.
    """
    from fleetsim.physics.workability import threshold_mm, workable_mask
    from fleetsim.refdata.soils import get_soil
    from fleetsim.weather.stats import season_water_balance

    s = get_soil(soil)
    thr = {k: threshold_mm(v, s) for k, v in THRESHOLDS.items()}
    out: dict[str, list[float]] = {k: [] for k in (*thr, *(f"{k}_spring" for k in thr))}
    for season in seasons:
        m = season_water_balance(season, s).moisture_mm[:-1]
        for k, t in thr.items():
            mask = workable_mask(m, t)
            out[k].append(float(np.mean(mask)))
            out[f"{k}_spring"].append(float(np.mean(mask[:SPRING_HOURS])))
    return {k: np.asarray(v) for k, v in out.items()}


def compare_with_observed(
    synthetic: Sequence[Any], observed: Sequence[Any], *, workability: bool = True
) -> dict[str, dict[str, Any]]:
    """The SPEC §4.2 criteria of a synthetic sample against the record: name → {criterion, synthetic, observed,
    passed, and the interval (low, high) or the KS p}. Meant for 300 or more synthetic seasons (the generator's
    distribution); on 30 synthetic seasons it reports how one draw compares (tools/fit_uppsala_weather.py)."""
    ps = np.vstack([s.precipitation_mm for s in synthetic])
    po = np.vstack([s.precipitation_mm for s in observed])
    months = month_of_hour(po.shape[1], observed[0].season_start)
    ss = season_precipitation_statistics(ps, months)
    so = season_precipitation_statistics(po, months)
    res: dict[str, dict[str, Any]] = {}
    full = [int(m) for m in np.unique(months) if (months == m).sum() >= MIN_MONTH_HOURS]
    for m in full:
        res[f"monthly_total_{m:02d}"] = _inside("mean in the observed 95 % CI", ss["month_total_mm"][:, m - 1],
                                                so["month_total_mm"][:, m - 1])
        res[f"monthly_wet_fraction_{m:02d}"] = _inside("mean in the observed 95 % CI",
                                                       ss["month_wet_fraction"][:, m - 1],
                                                       so["month_wet_fraction"][:, m - 1])
    res["wet_fraction"] = _inside("mean in the observed 95 % CI", ss["wet_fraction"], so["wet_fraction"])
    res["dry_spells_ks"] = _ks("KS p ≥ 0.05", long_dry_spells(ps), long_dry_spells(po))
    res["season_totals_ks"] = _ks("KS p ≥ 0.05", ss["total_mm"], so["total_mm"])
    if workability:
        ws, wo = workable_fractions(synthetic), workable_fractions(observed)
        for k in (*THRESHOLDS, *(f"{t}_spring" for t in THRESHOLDS)):
            res[f"workable_{k}"] = _inside("mean in the observed 95 % CI", ws[k], wo[k])
            res[f"workable_{k}_ks"] = _ks("KS p ≥ 0.05", ws[k], wo[k])
    return res


def format_report(report: Mapping[str, Mapping[str, Any]]) -> str:
    """:func:`compare_with_observed`'s result as a text table."""
    lines = [f"{'criterion':32s} {'synthetic':>10s} {'observed':>10s}  {'interval / p':>18s}"]
    for name, r in report.items():
        where = f"[{r['low']:.4g}, {r['high']:.4g}]" if "low" in r else f"p {r['p']:.3f}"
        lines.append(f"{name:32s} {r['synthetic']:10.4g} {r['observed']:10.4g}  {where:>18s} "
                     f"{'ok' if r['passed'] else 'outside'}")
    return "\n".join(lines)
