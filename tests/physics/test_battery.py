"""Battery ageing of the authors' 2023 model (fleetsim.physics.battery; system_5122, system_5516)."""

from __future__ import annotations

import pytest

from fleetsim.config.model import authors_constants
from fleetsim.physics.battery import ageing_coefficient_set, capacity_factor, coefficients_for


def test_coefficient_set_by_charger_to_battery_ratio():
    # start_function.m C_rate: P_C / E_R < 0.5 → 1, < 2 → 2, else 3
    limits = authors_constants()["ageing_c_rate_limits"]
    assert tuple(limits) == (0.5, 2.0)
    assert ageing_coefficient_set(10, 50, limits) == 1
    assert ageing_coefficient_set(25, 50, limits) == 2  # 0.5 is the second set
    assert ageing_coefficient_set(50, 50, limits) == 2
    assert ageing_coefficient_set(100, 50, limits) == 3  # 2.0 is the third
    assert ageing_coefficient_set(100, 25, limits) == 3


def test_capacity_factor_is_the_cubic_capped_at_one():
    table = authors_constants()["ageing_coefficients"]
    k = coefficients_for(table, 50, 50, authors_constants()["ageing_c_rate_limits"])
    assert k == (-3.37e-12, 2.77e-8, -9.6e-5, 0.9655)
    assert capacity_factor(0, k) == pytest.approx(0.9655)
    c = 1000.0
    assert capacity_factor(c, k) == pytest.approx(-3.37e-12 * c**3 + 2.77e-8 * c**2 - 9.6e-5 * c + 0.9655, rel=1e-12)
    assert capacity_factor(0, (0.0, 0.0, 0.0, 1.2)) == 1.0  # the Saturation block's upper limit
    # it falls with use on the study's range of cycles
    assert capacity_factor(500, k) > capacity_factor(1500, k) > capacity_factor(3000, k)
