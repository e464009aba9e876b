"""The cost of owning a tractor: purchase, infrastructure, energy and the other costs of Ali et al. (2024) §III
(A2024 Eq. 30–38), with B2022's Capex composition (§VI-A).

Pure functions on numbers and numpy arrays (they broadcast); money in the price book's currency, powers in kW,
energies in kWh, times in hours or years as their names say. SPEC §18 settles where the papers are ambiguous; the
choices are in docs/economics.md.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def _a(x: ArrayLike) -> np.ndarray:
    return np.asarray(x, dtype=float)


def purchase_price(engine_kw: ArrayLike, motor_kw: ArrayLike, battery_kwh: ArrayLike, *, engine_per_kw: float,
                   motor_per_kw: float, battery_per_kwh: float, glider_per_kw: float, sales_tax: float) -> np.ndarray:
    """A2024 Eq. 30 without its financing term: C_0 = (1 + c_tax)(c_dmotor P_d,nom + c_emotor P_e,nom + c_bat E_bat
    + c_glider P_nom) with P_nom = P_d,nom + P_e,nom (SPEC §18: the engine priced on its own power, the motor on its
    own, the glider on the total)."""
    engine, motor = _a(engine_kw), _a(motor_kw)
    parts = engine_per_kw * engine + motor_per_kw * motor + battery_per_kwh * _a(battery_kwh)
    return (1.0 + sales_tax) * (parts + glider_per_kw * (engine + motor))


def capex_b2022(engine_kw: ArrayLike, battery_kwh: ArrayLike, motor_rated_kw: ArrayLike, converter_peak_kw: ArrayLike,
                *, engine_per_kw: float, battery_per_kwh: float, motor_per_kw: float,
                converter_per_kw: float) -> np.ndarray:
    """B2022 §VI-A Capex of the compared elements (SPEC §18): engine €/kW × kW + battery €/kWh × kWh + electric
    machine €/kW × its rated kW + power electronics €/kW × their peak kW (a conventional tractor: the engine only)."""
    return (engine_per_kw * _a(engine_kw) + battery_per_kwh * _a(battery_kwh) + motor_per_kw * _a(motor_rated_kw)
            + converter_per_kw * _a(converter_peak_kw))


def piecewise_per_kw(power_kw: ArrayLike, points_kw: ArrayLike, per_kw: ArrayLike) -> np.ndarray:
    """A cost per kW that is piecewise-linear in the power through ``(points_kw, per_kw)``, constant beyond the
    ends (A2024 Fig. 10's charger and grid-upgrade curves, SPEC §18)."""
    return np.interp(_a(power_kw), _a(points_kw), _a(per_kw))


def infrastructure_cost(charger_kw: ArrayLike, charger_points_kw: ArrayLike, charger_per_kw: ArrayLike,
                        upgrade_points_kw: ArrayLike, upgrade_per_kw: ArrayLike) -> np.ndarray:
    """A2024 Eq. 31: C_infra(P_ch) = c_ch(P_ch) P_ch + c_infra,upg(P_ch) P_ch (0 for no charger)."""
    p = _a(charger_kw)
    return (piecewise_per_kw(p, charger_points_kw, charger_per_kw) + piecewise_per_kw(p, upgrade_points_kw,
                                                                                       upgrade_per_kw)) * p


def energy_cost(price_per_unit_by_year: ArrayLike, units_per_year: ArrayLike) -> np.ndarray:
    """A2024 Eq. 32–33: Σ_{k=1…n_life} c_k × (fuel L or grid kWh a year), the same use every year; the last axis
    of ``price_per_unit_by_year`` is the year (a flat real price: one value repeated n_life times)."""
    return _a(price_per_unit_by_year).sum(axis=-1) * _a(units_per_year)


def price_path(price: ArrayLike, years: int, growth_per_year: float = 0.0) -> np.ndarray:
    """A yearly price path for :func:`energy_cost`: ``price`` × (1 + g)^(k − 1) for k = 1 … ``years`` (SPEC §18: flat
    real prices by default; scenarios B and C of A2024 as g = +3 % and +6 % a year on fuel)."""
    k = np.arange(int(years), dtype=float)
    return _a(price)[..., None] * (1.0 + growth_per_year) ** k


def housing_cost(purchase: ArrayLike, life_years: ArrayLike, rate_per_year: float) -> np.ndarray:
    """A2024 Table IV: C_house = n_life × rate × C_0 (rate 0.2 % a year)."""
    return _a(life_years) * rate_per_year * _a(purchase)


def insurance_cost(purchase: ArrayLike, life_years: ArrayLike, rate_per_year: float) -> np.ndarray:
    """A2024 Table IV: C_insurance = n_life × rate × C_0 (rate 0.25 % a year)."""
    return _a(life_years) * rate_per_year * _a(purchase)


def lubricant_cost(diesel_energy_cost: ArrayLike, fraction: float) -> np.ndarray:
    """A2024 §III-D: c_lub = k_lub × C_energy of the diesel (k_lub = 0.1)."""
    return fraction * _a(diesel_energy_cost)


def repair_maintenance_cost(purchase: ArrayLike, life_years: ArrayLike, hours_per_year: ArrayLike, *, k1: float,
                            k2: float, factor: ArrayLike = 1.0) -> np.ndarray:
    """A2024 Eq. 35–36 (ASAE D496 / ASABE D497 repair-and-maintenance form): C_M&R = factor × C_0 k_1 (n_life
    T_year / 1000)^k_2 over the life; ``factor`` 1 for a diesel, k_e for an electric tractor (Eq. 36) and, for a
    hybrid, linear in γ_e between them (SPEC §18)."""
    return _a(factor) * _a(purchase) * k1 * (_a(life_years) * _a(hours_per_year) / 1000.0) ** k2


def repair_factor_hybrid(gamma_e: ArrayLike, k_electric: float) -> np.ndarray:
    """SPEC §18: the hybrid's M&R factor, linear in the electrification γ_e between 1 (diesel) and k_e (electric)."""
    g = _a(gamma_e)
    return 1.0 + (k_electric - 1.0) * g


def battery_replacements(cycles: ArrayLike, cycles_per_battery: float) -> np.ndarray:
    """How many times a battery is replaced when it sees ``cycles`` full cycles and lasts ``cycles_per_battery``:
    floor(n / n*) — A2024 Eq. 37's one replacement from n ≥ n* on, continued for lives of several batteries."""
    if cycles_per_battery <= 0:
        raise ValueError(f"cycles per battery must be > 0, got {cycles_per_battery}")
    return np.floor(_a(cycles) / cycles_per_battery)


def battery_replacement_cost(cycles: ArrayLike, cycles_per_battery: float, battery_kwh: ArrayLike,
                             battery_per_kwh: float, midlife_factor: float) -> np.ndarray:
    """A2024 Eq. 37: k_midlife c_bat E_bat per replacement (:func:`battery_replacements`; 0 below n*)."""
    return battery_replacements(cycles, cycles_per_battery) * midlife_factor * battery_per_kwh * _a(battery_kwh)


def resale_value(purchase: ArrayLike, life_years: ArrayLike, hours_per_year: ArrayLike, c1: float, c2: float,
                 c3: float) -> np.ndarray:
    """A2024 Eq. 38: C_resale = −C_0 (C_rs,1 − C_rs,2 √n_life − C_rs,3 √T_year)² — negative: revenue."""
    return -_a(purchase) * (c1 - c2 * np.sqrt(_a(life_years)) - c3 * np.sqrt(_a(hours_per_year))) ** 2


def cost_per_useful_work(price_per_unit: ArrayLike, mj_per_unit: ArrayLike, efficiency: ArrayLike) -> np.ndarray:
    """Energy cost per GJ of useful work: price / (MJ per unit × efficiency) × 1000 (B2022 Table 2: diesel 0.9 €/L
    at 0.83 kg/L × 43.1 MJ/kg and 0.4 → 63 €/GJ; electricity 0.16 €/kWh at 3.6 MJ/kWh and 0.85 → 52 €/GJ)."""
    return _a(price_per_unit) / (_a(mj_per_unit) * _a(efficiency)) * 1000.0
