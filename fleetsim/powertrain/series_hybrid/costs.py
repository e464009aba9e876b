"""Component cost and volume functions of PE2024 Table 6 and the powertrain cost of Eq. 20 (SPEC §12.3).

Powers in kW, battery energy in kWh, volumes in m³, costs in €.
"""

from __future__ import annotations

from fleetsim.powertrain.series_hybrid.model import SeriesHybridConfig, SeriesHybridParameters, default_parameters


def _p(params: SeriesHybridParameters | None) -> SeriesHybridParameters:
    return params or default_parameters()


def ice_volume_m3(rated_kw: float, params: SeriesHybridParameters | None = None) -> float:
    """V_ICE = P_ICE-d / 300 [m³] (Table 6)."""
    return rated_kw / _p(params).ice_volume_kw_per_m3


def ice_cost_eur(rated_kw: float, params: SeriesHybridParameters | None = None) -> float:
    """Cost_ICE = 75 P_ICE-d [€] (Table 6)."""
    return _p(params).ice_cost_eur_per_kw * rated_kw


def machine_volume_m3(rated_kw: float, params: SeriesHybridParameters | None = None) -> float:
    """V_GEN = V_EM = (P/10 + P/13.4) / 1000 [m³] (Table 6; generator + rectifier or EM + inverter)."""
    p = _p(params)
    return (rated_kw / p.machine_volume_kw_per_l_a + rated_kw / p.machine_volume_kw_per_l_b) / 1000.0


def generator_cost_eur(rated_kw: float, params: SeriesHybridParameters | None = None) -> float:
    """Cost_GEN = 15 P_GEN-d + 200 [€] (Table 6)."""
    p = _p(params)
    return p.generator_cost_eur_per_kw * rated_kw + p.generator_cost_fixed_eur


def em_cost_eur(rated_kw: float, params: SeriesHybridParameters | None = None) -> float:
    """Cost_EM = 1.3 (15 P_EM-d + 200) [€] (Table 6)."""
    return _p(params).em_cost_factor * generator_cost_eur(rated_kw, params)


def battery_volume_m3(energy_kwh: float, params: SeriesHybridParameters | None = None) -> float:
    """V_BAT = E_bat / 240 [m³] (Table 6: 240 kWh/m³ = 240 Wh/L)."""
    return energy_kwh / _p(params).battery_volume_kwh_per_m3


def battery_cost_eur(energy_kwh: float, params: SeriesHybridParameters | None = None) -> float:
    """Cost_BAT = 190 E_bat [€] (Table 6)."""
    return _p(params).battery_cost_eur_per_kwh * energy_kwh


def hybrid_volume_m3(config: SeriesHybridConfig, params: SeriesHybridParameters | None = None) -> float:
    """Volume of the hybrid powertrain V_ICE + V_GEN + V_EM + V_BAT [m³] (feasibility rule (b), V ≤ 0.4 m³)."""
    return (
        ice_volume_m3(config.ice_kw, params)
        + machine_volume_m3(config.generator_kw, params)
        + machine_volume_m3(config.em_kw, params)
        + battery_volume_m3(config.battery_kwh, params)
    )


def hybrid_component_cost_eur(config: SeriesHybridConfig, params: SeriesHybridParameters | None = None) -> float:
    """Σ Cost_component of the hybrid: ICE + GEN + EM + BAT [€] (Table 6)."""
    return (
        ice_cost_eur(config.ice_kw, params)
        + generator_cost_eur(config.generator_kw, params)
        + em_cost_eur(config.em_kw, params)
        + battery_cost_eur(config.battery_kwh, params)
    )


def hybrid_j_components_eur(config: SeriesHybridConfig, params: SeriesHybridParameters | None = None) -> float:
    """J_components = Σ Cost_component / 0.30 [€] (PE2024 Eq. 20, without the feasibility penalty P)."""
    return hybrid_component_cost_eur(config, params) / _p(params).powertrain_share_hybrid


def traditional_j_components_eur(params: SeriesHybridParameters | None = None) -> float:
    """Traditional tractor cost: Cost_ICE(80 kW) / 0.17 [€] (PE2024 §3.2.2; 6000 / 0.17 = 35 294 €)."""
    p = _p(params)
    return ice_cost_eur(p.target_ice_rated_kw, p) / p.powertrain_share_traditional


def electric_j_components_eur(battery_kwh: float, params: SeriesHybridParameters | None = None) -> float:
    """All-electric tractor cost: (Cost_EM(80 kW) + Cost_BAT(E)) / 0.50 [€] (PE2024 §3.2.2)."""
    p = _p(params)
    return (em_cost_eur(p.em_rated_kw, p) + battery_cost_eur(battery_kwh, p)) / p.powertrain_share_electric
