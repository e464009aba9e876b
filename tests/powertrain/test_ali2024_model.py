"""A2024 §II as pure functions (issue 13, part 3): Eq. 3-5, 11-16 and 26-28 by hand."""

from __future__ import annotations

import numpy as np
import pytest

from fleetsim.powertrain.ali2024.model import (
    KW_PER_HP,
    battery_kwh,
    charger_kw,
    emission_factor_g_per_hph,
    fuel_l,
    grid_kwh,
    motor_split_kw,
    normalised_nox,
    nox_g,
    reference_soc,
    rescaled_load,
    svfc_l_per_kwh,
)


def test_eq3_motor_split():
    e, d = motor_split_kw(52.2, np.array([0.0, 0.5, 1.0]))
    assert e.tolist() == pytest.approx([0.0, 26.1, 52.2]) and d.tolist() == pytest.approx([52.2, 26.1, 0.0])
    with pytest.raises(ValueError, match="γ_e"):
        motor_split_kw(52.2, 1.2)


def test_eq4_and_eq5_sizing_by_hand():
    # the base case of A2024 §IV: 70 hp (52.2 kW), 8 h a day; an all-electric tractor at α* = 0.5
    e_bat = float(battery_kwh(0.5, 52.2, 8.0))
    assert e_bat == pytest.approx(0.5 * 52.2 * 8 / (0.85 * 0.90 * 0.80))
    assert float(charger_kw(e_bat)) == pytest.approx(0.80 * e_bat / (0.90 * 12))


def test_eq13_rescales_the_mean_load():
    cycle = np.array([0.2, 0.4, 0.6])
    out = rescaled_load(cycle, 0.6)
    assert out.mean() == pytest.approx(0.6) and out.tolist() == pytest.approx([0.3, 0.6, 0.9])
    with pytest.raises(ValueError, match="mean load"):
        rescaled_load(np.zeros(3), 0.5)


def test_eq11_12_14_fuel_and_energy_by_hand():
    theta = (3.91, 2.64, 0.203, 738.0, 173.0)  # a D497.4-form parameter set, as an example for the arithmetic
    s = float(svfc_l_per_kwh(0.5, theta))
    assert s == pytest.approx(3.91 + 2.64 * 0.5 - 0.203 * np.sqrt(738 * 0.5 + 173))
    assert fuel_l(np.full(3600, 20.0), np.full(3600, 0.5), theta, 1 / 3600) == pytest.approx(s * 20.0)
    assert grid_kwh(np.full(3600, 10.0), np.full(3600, 0.2), 1 / 3600) == pytest.approx(10.2 / 0.90)


def test_eq15_16_nox_by_hand():
    ef = emission_factor_g_per_hph(4.0, 0.001, np.array([0.0, 1000.0]), 0.95)
    assert ef.tolist() == pytest.approx([3.8, 4.75])
    # 1 h at 74.57 kW = 100 hp at 3.8 g/hp·h: 380 g
    assert nox_g(np.full(3600, 100 * KW_PER_HP), np.full(3600, 3.8), 1 / 3600) == pytest.approx(380.0)


def test_eq26_28_mpc_normalisations():
    q = reference_soc(0.98, 0.98, 0.2, 8 * 3600, np.array([0, 3600, 8 * 3600]))
    assert q.tolist() == pytest.approx([0.98, 0.98 - 0.78 / 8, 0.2])
    p = np.array([10.0, 20.0, 30.0])
    assert normalised_nox(p, 40.0) == pytest.approx(1.5)  # a sum, as printed
    assert normalised_nox(p, 40.0, "mean") == pytest.approx(0.5)
    with pytest.raises(ValueError, match="normalisation"):
        normalised_nox(p, 40.0, "max")
