"""The traditional and all-electric references of PE2024 §3.1.1 and §3.2.2, and CO₂ (SPEC §12.3).

Eq. 1: E_electric = f ρ HV η_PW-t / (3.6·10⁶ η_PW-e) — with HV in MJ/kg the 3.6·10⁶ J/kWh becomes 3.6 MJ/kWh.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from fleetsim.physics.energy import MJ_PER_KWH
from fleetsim.powertrain.series_hybrid.costs import (
    battery_volume_m3,
    electric_j_components_eur,
    ice_volume_m3,
    machine_volume_m3,
    traditional_j_components_eur,
)
from fleetsim.powertrain.series_hybrid.model import SeriesHybridParameters, default_parameters


def electric_energy_kwh(
    fuel_l: float,
    density_kg_per_l: float,
    heating_value_mj_per_kg: float,
    traditional_efficiency: float,
    electric_efficiency: float,
) -> float:
    """Electric energy that does the conventional tractor's work, PE2024 Eq. 1 [kWh] (58.31 L → 172.1 kWh)."""
    return fuel_l * density_kg_per_l * heating_value_mj_per_kg * traditional_efficiency / (
        MJ_PER_KWH * electric_efficiency
    )


def electric_battery_kwh(energy_kwh: float, margin: float) -> float:
    """Battery capacity with a safety margin: E / (1 − margin) [kWh] (172.1 kWh, 20 % → 215 kWh, PE2024 §3.1.1).

    PE2024's 215 kWh is 172.1 / 0.8: the margin is the share of the capacity kept unused (172.1 × 1.2 would
    give 206.5 kWh).
    """
    return energy_kwh / (1.0 - margin)


def diesel_co2_kg(fuel_l: float, params: SeriesHybridParameters | None = None) -> float:
    """CO₂ of burnt diesel, 2.624 kg/L × fuel [kg] (PE2024 §3.2.2)."""
    return (params or default_parameters()).diesel_co2_kg_per_l * fuel_l


def grid_co2_kg(grid_kwh: float, params: SeriesHybridParameters | None = None) -> float:
    """CO₂ of grid electricity, α × energy taken from the grid [kg] (α = 265 g/kWh)."""
    return (params or default_parameters()).alpha_kg_per_kwh * grid_kwh


def grid_energy_kwh(battery_energy_kwh: float, params: SeriesHybridParameters | None = None) -> float:
    """Energy taken from the grid to put ``battery_energy_kwh`` back into the battery, E / η_charge-grid [kWh]."""
    return battery_energy_kwh / (params or default_parameters()).eta_charge_grid


def lifetime_co2_t(fuel_l_per_day: float, grid_kwh_per_day: float, params: SeriesHybridParameters | None = None) -> float:
    """Lifetime CO₂ (days × years) of a daily fuel and grid energy [t]."""
    p = params or default_parameters()
    per_day_kg = diesel_co2_kg(fuel_l_per_day, p) + grid_co2_kg(grid_kwh_per_day, p)
    return per_day_kg * p.days_per_year * p.years / 1000.0


def daily_control_cost_eur(fuel_l_per_day: float, grid_kwh_per_day: float, params: SeriesHybridParameters | None = None) -> float:
    """Daily energy cost fuel × c_fuel + grid × (c_EE + α WC) [€] (the first two terms of PE2024 Eq. 15)."""
    p = params or default_parameters()
    return fuel_l_per_day * p.c_fuel_eur_per_l + grid_kwh_per_day * p.grid_energy_price_eur_per_kwh


@dataclass(frozen=True)
class ReferenceResult:
    """A reference powertrain's figures in the form of SPEC §13.1 ``summary.json``.

    Attributes
    ----------
    name : str
        "traditional" or "electric".
    j_total_eur, j_components_eur, j_control_eur : float
        J_global = J_control × days × years + J_components and its parts [€] (j_control_eur is the lifetime total).
    co2_t_lifetime : float
        Lifetime CO₂ [t].
    fuel_l_per_day, grid_kwh_per_day : float
        Daily diesel [L] and grid energy [kWh].
    volume_m3 : float
        Powertrain volume by Table 6 [m³].
    battery_kwh : float
        Battery capacity [kWh] (0 for the traditional tractor).
    """

    name: str
    j_total_eur: float
    j_components_eur: float
    j_control_eur: float
    co2_t_lifetime: float
    fuel_l_per_day: float
    grid_kwh_per_day: float
    volume_m3: float
    battery_kwh: float

    def as_dict(self) -> dict[str, float | str]:
        """The fields as a plain dict (for JSON)."""
        return asdict(self)


def _lifetime_days(p: SeriesHybridParameters) -> float:
    return p.days_per_year * p.years


def traditional_reference(params: SeriesHybridParameters | None = None) -> ReferenceResult:
    """The conventional 80-kW tractor: 58.31 L/day, ICE cost / 0.17 (PE2024 §3.2.2)."""
    p = params or default_parameters()
    fuel = p.traditional_fuel_l_per_day
    control = daily_control_cost_eur(fuel, 0.0, p) * _lifetime_days(p)
    components = traditional_j_components_eur(p)
    return ReferenceResult(
        name="traditional",
        j_total_eur=control + components,
        j_components_eur=components,
        j_control_eur=control,
        co2_t_lifetime=lifetime_co2_t(fuel, 0.0, p),
        fuel_l_per_day=fuel,
        grid_kwh_per_day=0.0,
        volume_m3=ice_volume_m3(p.target_ice_rated_kw, p),
        battery_kwh=0.0,
    )


def electric_reference(params: SeriesHybridParameters | None = None) -> ReferenceResult:
    """The all-electric tractor of PE2024 §3.1.1: 172.1 kWh/day from the battery, 215 kWh battery.

    Grid energy per day = 172.1 / η_charge-grid; cost = (EM + battery) / 0.50. Technically infeasible
    (0.9 m³ of battery against 0.4 m³ allowed), kept as a reference as in the paper.
    """
    p = params or default_parameters()
    energy = electric_energy_kwh(
        p.traditional_fuel_l_per_day,
        p.diesel_density_kg_per_l,
        p.diesel_heating_value_mj_per_kg,
        p.traditional_powertrain_efficiency,
        p.electric_powertrain_efficiency,
    )
    battery = electric_battery_kwh(energy, p.electric_battery_margin)
    grid = grid_energy_kwh(energy, p)
    control = daily_control_cost_eur(0.0, grid, p) * _lifetime_days(p)
    components = electric_j_components_eur(battery, p)
    return ReferenceResult(
        name="electric",
        j_total_eur=control + components,
        j_components_eur=components,
        j_control_eur=control,
        co2_t_lifetime=lifetime_co2_t(0.0, grid, p),
        fuel_l_per_day=0.0,
        grid_kwh_per_day=grid,
        volume_m3=battery_volume_m3(battery, p) + machine_volume_m3(p.em_rated_kw, p),
        battery_kwh=battery,
    )
