"""The economics layer (issue 13, step 10): pure, vectorised cost and emission functions with units in their names
and the paper's equation in the docstring — finance (B2022 Eq. 7; annuities, loans, payback), the cost of
ownership of A2024 §III (Eq. 30–38) with B2022's Capex, and CO₂ (B2022 §IV-E). Prices come from the price books
(``data/prices/*.yaml``, :mod:`fleetsim.config.prices`); docs/economics.md has every formula and choice."""

from fleetsim.economics.emissions import co2_kg
from fleetsim.economics.finance import (
    annuity_factor,
    life_cycle_cost,
    loan_interest,
    loan_payment_per_year,
    payback_years,
    present_value_factor,
)
from fleetsim.economics.ownership import (
    battery_replacement_cost,
    battery_replacements,
    capex_b2022,
    cost_per_useful_work,
    energy_cost,
    housing_cost,
    infrastructure_cost,
    insurance_cost,
    lubricant_cost,
    piecewise_per_kw,
    price_path,
    purchase_price,
    repair_factor_hybrid,
    repair_maintenance_cost,
    resale_value,
)

__all__ = [
    "annuity_factor",
    "battery_replacement_cost",
    "battery_replacements",
    "capex_b2022",
    "co2_kg",
    "cost_per_useful_work",
    "energy_cost",
    "housing_cost",
    "infrastructure_cost",
    "insurance_cost",
    "life_cycle_cost",
    "loan_interest",
    "loan_payment_per_year",
    "lubricant_cost",
    "payback_years",
    "piecewise_per_kw",
    "present_value_factor",
    "price_path",
    "purchase_price",
    "repair_factor_hybrid",
    "repair_maintenance_cost",
    "resale_value",
]
