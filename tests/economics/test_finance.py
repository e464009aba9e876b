"""Finance (B2022 Eq. 7 and payback; A2024's loan): hand calculations and B2022 Table 4."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetsim.economics import (
    annuity_factor,
    life_cycle_cost,
    loan_interest,
    loan_payment_per_year,
    payback_years,
    present_value_factor,
)


def test_present_value_factor_by_hand():
    # 3 years at 10 %: 1/1.1 + 1/1.21 + 1/1.331 = 2.486852
    assert present_value_factor(0.10, 3) == pytest.approx(1 / 1.1 + 1 / 1.21 + 1 / 1.331, rel=1e-12)
    assert present_value_factor(0.0, 7.5) == 7.5  # the limit at rate 0
    # a fractional last year: the closed form between the whole years (SPEC §18)
    assert present_value_factor(0.08, 2) < present_value_factor(0.08, 2.5) < present_value_factor(0.08, 3)
    assert present_value_factor(0.05, 0) == 0.0
    # it broadcasts
    assert present_value_factor(np.array([0.0, 0.1]), 3).tolist() == pytest.approx([3.0, 2.486852], rel=1e-6)


def test_loan_by_hand():
    # 10,000 at 3 % over 5 years: instalment 10,000 × 0.03 / (1 − 1.03^−5) = 2,183.55; interest 917.73
    assert loan_payment_per_year(10_000, 0.03, 5) == pytest.approx(2183.5457, rel=1e-7)
    assert loan_interest(10_000, 0.03, 5) == pytest.approx(5 * 2183.5457 - 10_000, rel=1e-6)
    assert loan_interest(10_000, 0.0, 5) == pytest.approx(0.0, abs=1e-9)  # no interest at 0 %
    assert annuity_factor(0.03, 5) * present_value_factor(0.03, 5) == pytest.approx(1.0)


def test_life_cycle_cost_eq7_by_hand():
    # C_p 1,000 + 100 a year for 2 years at 8 %: 1,000 + 100/1.08 + 100/1.1664 = 1,178.33
    assert life_cycle_cost(1000, 100, 0.08, 2) == pytest.approx(1000 + 100 / 1.08 + 100 / 1.1664, rel=1e-12)


def test_payback_solves_where_the_life_cycle_costs_meet():
    n = payback_years(1500, 800, 1000, 1000, 0.08)  # 500 more to buy, 200 a year less to run
    assert life_cycle_cost(1500, 800, 0.08, n) == pytest.approx(life_cycle_cost(1000, 1000, 0.08, n), rel=1e-12)
    assert n == pytest.approx(-math.log(1 - 0.08 * 2.5) / math.log(1.08), rel=1e-12)
    assert payback_years(1500, 800, 1000, 1000, 0.0) == pytest.approx(2.5)
    assert payback_years(900, 800, 1000, 1000, 0.08) == 0.0  # cheaper to buy: paid back at once
    assert payback_years(1500, 1000, 1000, 1000, 0.08) == math.inf  # saves nothing
    assert payback_years(5000, 900, 1000, 1000, 0.08) == math.inf  # 100 a year never pays 4,000 back at 8 %


def test_payback_of_b2022_table4_row_crop_medium():
    """B2022 Table 4, row crop medium (R = 0.86): Capex 36,433 € (hybrid) against 35,018 €, Opex 15,747 against
    16,258 €/year, discount rate 8 % (§VI): PBT 3.3 years as printed (one decimal, so ±0.05)."""
    assert payback_years(36_433, 15_747, 35_018, 16_258, 0.08) == pytest.approx(3.3, abs=0.05)


def test_bad_rates_and_years_are_refused():
    with pytest.raises(ValueError, match="rate"):
        present_value_factor(-1.0, 3)
    with pytest.raises(ValueError, match="years"):
        present_value_factor(0.05, -1)
