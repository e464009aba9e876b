"""Statistics of hourly precipitation that the generator's fit estimates and calibrates (docs/generator.md).

Pure functions of arrays: quantile tables of discrete data, spell run lengths, per-season totals and wet-hour
fractions, the persistence of amounts, and a shrunk correlation matrix.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def quantile_table(values: np.ndarray, resolution: float, probabilities: Sequence[float]) -> np.ndarray:
    """Quantiles of the continuous extension of data on a grid of step ``resolution``.

    A value k·r (k ≥ 1) is spread uniformly over ((k−1)·r, k·r]; the extension's CDF is piecewise linear
    through (0, 0) and, for each distinct value, ((k−1)·r, F(k−1)) and (k·r, F(k)). Rounding a sample of the
    extension up to the grid gives back the data's distribution.

    Parameters
    ----------
    values : observations (> 0) on the grid [h or mm].
    resolution : grid step r [h or mm].
    probabilities : increasing probabilities from 0 to 1.
    """
    k = np.rint(np.asarray(values, dtype=float) / resolution).astype(np.int64)
    if k.size == 0 or k.min() < 1:
        raise ValueError("quantile_table needs at least one value, all ≥ one grid step")
    uniq, counts = np.unique(k, return_counts=True)
    f_after = np.cumsum(counts) / k.size
    f_before = f_after - counts / k.size
    xs = np.column_stack([uniq - 1, uniq]).ravel().astype(float)
    fs = np.column_stack([f_before, f_after]).ravel()
    q = np.interp(np.asarray(probabilities, dtype=float), fs, xs) * resolution
    return np.maximum.accumulate(q)


def spells(wet: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run lengths of a wet/dry series: (start hour, length [h], is_wet) of every spell, censored ones included."""
    w = np.asarray(wet, dtype=bool)
    if w.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, bool)
    edges = np.flatnonzero(np.diff(w.astype(np.int8))) + 1
    starts = np.concatenate([[0], edges])
    lengths = np.diff(np.concatenate([starts, [w.size]]))
    return starts, lengths, w[starts]


def season_precipitation_statistics(precip_mm: np.ndarray, months: np.ndarray) -> dict[str, np.ndarray]:
    """Per-season statistics used by the calibration (and reported by the validation).

    Parameters
    ----------
    precip_mm : (n_seasons, n_hours) hourly precipitation [mm].
    months : (n_hours,) calendar month of each hour.

    Returns
    -------
    dict with ``total_mm`` (n_seasons,), ``wet_fraction`` (n_seasons,), ``intensity_mm`` (season total / wet
    hours), and per calendar month 1…12 (columns; NaN where the season has no hour in the month)
    ``month_total_mm`` and ``month_wet_fraction`` (n_seasons, 12).
    """
    p = np.asarray(precip_mm, dtype=float)
    wet = p > 0
    total = p.sum(axis=1)
    n_wet = wet.sum(axis=1)
    month_total = np.full((p.shape[0], 12), np.nan)
    month_wet = np.full((p.shape[0], 12), np.nan)
    for m in np.unique(months):
        sel = months == m
        month_total[:, m - 1] = p[:, sel].sum(axis=1)
        month_wet[:, m - 1] = wet[:, sel].mean(axis=1)
    return {
        "total_mm": total,
        "wet_fraction": n_wet / p.shape[1],
        "intensity_mm": total / np.maximum(n_wet, 1),
        "month_total_mm": month_total,
        "month_wet_fraction": month_wet,
    }


def amount_lag_correlation(precip_mm: np.ndarray, lag: int = 1) -> float:
    """Correlation of ln amounts ``lag`` hours apart inside wet spells (all hours between wet), pooled [-]."""
    a_all, b_all = [], []
    for row in np.atleast_2d(precip_mm):
        wet = row > 0
        n = row.size - lag
        both = np.ones(n, dtype=bool)
        for j in range(lag + 1):
            both &= wet[j : j + n]
        a_all.append(np.log(row[:n][both]))
        b_all.append(np.log(row[lag:][both]))
    a, b = np.concatenate(a_all), np.concatenate(b_all)
    return float(np.corrcoef(a, b)[0, 1]) if a.size > 2 else 0.0


def length_intensity_correlation(precip_mm: np.ndarray) -> float:
    """Correlation of ln wet-spell length [h] and ln mean intensity of the spell [mm/h], pooled [-]."""
    ln_len, ln_int = [], []
    for row in np.atleast_2d(precip_mm):
        starts, lengths, is_wet = spells(row > 0)
        s, n = starts[is_wet], lengths[is_wet]
        sums = np.add.reduceat(row, s) if s.size else np.zeros(0)
        if s.size:
            # reduceat sums up to the next start (the following dry spell adds zero)
            ln_len.append(np.log(n))
            ln_int.append(np.log(sums / n))
    x, y = np.concatenate(ln_len), np.concatenate(ln_int)
    return float(np.corrcoef(x, y)[0, 1]) if x.size > 2 else 0.0


def structure(precip_mm: np.ndarray) -> dict[str, float]:
    """The persistence statistics the calibration matches: lag-1 and lag-3 amount and length-intensity correlations."""
    return {
        "amount_lag1": amount_lag_correlation(precip_mm, 1),
        "amount_lag3": amount_lag_correlation(precip_mm, 3),
        "length_intensity": length_intensity_correlation(precip_mm),
    }


def cv(x: np.ndarray, axis: int = 0) -> np.ndarray:
    """Coefficient of variation along ``axis`` (sample sd, NaN ignored) [-]."""
    return np.nanstd(x, axis=axis, ddof=1) / np.nanmean(x, axis=axis)


def shrunk_correlation(x: np.ndarray) -> tuple[np.ndarray, float]:
    """Correlation matrix of the columns of ``x`` shrunk towards the identity, and the shrinkage intensity λ.

    λ* = Σ_{i≠j} Var(r_ij) / Σ_{i≠j} r_ij² (Schäfer & Strimmer 2005, Stat. Appl. Genet. Mol. Biol. 4(1):32,
    target "D": unit diagonal, zero off-diagonal), clipped to [0, 1].
    """
    x = np.asarray(x, dtype=float)
    n = x.shape[0]
    sd = x.std(axis=0, ddof=1)
    z = (x - x.mean(axis=0)) / np.where(sd > 0, sd, 1.0)
    w = z[:, :, None] * z[:, None, :]
    r = w.sum(axis=0) / (n - 1)
    var_r = n / (n - 1) ** 3 * ((w - w.mean(axis=0)) ** 2).sum(axis=0)
    off = ~np.eye(x.shape[1], dtype=bool)
    denom = float((r[off] ** 2).sum())
    lam = float(np.clip(var_r[off].sum() / denom, 0.0, 1.0)) if denom > 0 else 1.0
    out = (1 - lam) * r
    np.fill_diagonal(out, 1.0)
    return out, lam


def nearest_psd_correlation(c: np.ndarray) -> np.ndarray:
    """``c`` if it is positive semi-definite, else the correlation matrix of its eigenvalues clipped to 1e-8."""
    c = (c + c.T) / 2
    w, v = np.linalg.eigh(c)
    if w.min() >= 0:
        return c
    c = (v * np.clip(w, 1e-8, None)) @ v.T
    d = np.sqrt(np.diag(c))
    c = c / np.outer(d, d)
    np.fill_diagonal(c, 1.0)
    return (c + c.T) / 2
