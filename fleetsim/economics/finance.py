"""Money over time: annuities, loans, present values, life-cycle cost and payback (B2022 §VI Eq. 7; A2024 §III-A).

Pure functions on numbers and numpy arrays (they broadcast); rates are fractions per year (0.08 = 8 %), times in
years, money in the price book's currency. A rate of exactly 0 is the limit of each formula.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def _check(rate: ArrayLike, years: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r = np.asarray(rate, dtype=float)
    n = np.asarray(years, dtype=float)
    if np.any(r <= -1.0):
        raise ValueError(f"a rate must be above -1 (−100 %), got {rate}")
    if np.any(n < 0.0):
        raise ValueError(f"a number of years must be ≥ 0, got {years}")
    return r, n


def present_value_factor(rate: ArrayLike, years: ArrayLike) -> np.ndarray:
    """Σ_{t=1…n} (1 + d)^−t with a fractional last year: (1 − (1 + d)^−n) / d, n at rate 0 [years].

    The present value of 1 a year paid at the end of each of ``years`` years (SPEC §18: B2022 Eq. 7's sum from
    t = 1, in closed form so that a service life of 10,000 h / annual hours need not be whole years)."""
    r, n = _check(rate, years)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(r == 0.0, n, (1.0 - (1.0 + r) ** -n) / np.where(r == 0.0, 1.0, r))
    return out


def annuity_factor(rate: ArrayLike, years: ArrayLike) -> np.ndarray:
    """The yearly payment that repays 1 over ``years`` at ``rate``: d / (1 − (1 + d)^−n), 1/n at rate 0 [1/year]."""
    return 1.0 / present_value_factor(rate, years)


def loan_payment_per_year(principal: ArrayLike, rate: ArrayLike, years: ArrayLike) -> np.ndarray:
    """Annual instalment of a loan of ``principal`` at ``rate`` over ``years`` (end-of-year payments)."""
    return np.asarray(principal, dtype=float) * annuity_factor(rate, years)


def loan_interest(principal: ArrayLike, rate: ArrayLike, years: ArrayLike) -> np.ndarray:
    """The interest paid over a loan's life: n × instalment − principal — A2024's financing cost c_finance (its
    "5-year loan at 3 %" on the price including tax, SPEC §18)."""
    return loan_payment_per_year(principal, rate, years) * np.asarray(years, dtype=float) - np.asarray(
        principal, dtype=float)


def life_cycle_cost(purchase: ArrayLike, annual_cost: ArrayLike, rate: ArrayLike, years: ArrayLike) -> np.ndarray:
    """B2022 Eq. 7: LCC = C_p + Σ_{t=1…n} C_t / (1 + d)^t with the same cost C_t every year (the closed form of
    :func:`present_value_factor`)."""
    return np.asarray(purchase, dtype=float) + np.asarray(annual_cost, dtype=float) * present_value_factor(rate, years)


def payback_years(purchase_new: ArrayLike, annual_new: ArrayLike, purchase_old: ArrayLike, annual_old: ArrayLike,
                  rate: ArrayLike) -> np.ndarray:
    """The service life n at which the two options' life-cycle costs (Eq. 7) meet: the payback time of the one
    that costs more to buy and less to run [years].

    Solves C_p,new + A_new f(n) = C_p,old + A_old f(n) with f(n) = (1 − (1 + d)^−n) / d: f(n) = ΔC_p / ΔA,
    n = −ln(1 − d ΔC_p / ΔA) / ln(1 + d). 0 when the new option is no dearer to buy; inf when it never pays back
    (it saves nothing a year, or its saving's present value never reaches the extra price)."""
    extra = np.asarray(purchase_new, dtype=float) - np.asarray(purchase_old, dtype=float)
    saving = np.asarray(annual_old, dtype=float) - np.asarray(annual_new, dtype=float)
    d = np.asarray(rate, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = extra / saving
        left = 1.0 - d * f
        n = np.where(d == 0.0, f, -np.log(np.where(left > 0.0, left, 1.0)) / np.log1p(np.where(d == 0.0, 1.0, d)))
        n = np.where((saving <= 0.0) | ((d != 0.0) & (left <= 0.0)), np.inf, n)
    return np.where(extra <= 0.0, 0.0, n)
