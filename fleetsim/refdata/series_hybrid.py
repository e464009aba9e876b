"""The series-hybrid parameter set of PE2024 (Tables 3, 5, 6, 7) and its reader (``data/series_hybrid/parameters.yaml``).

One frozen record, :class:`SeriesHybridParameters`, whose field names are the YAML keys with their units;
:func:`default_parameters` is the bundled file, read once per process. :func:`soc_grid_steps` is the rule of the
DP's SoC grid step (SPEC §12.2), here so that the schema (``SeriesHybridSpec``) and the DP
(:func:`fleetsim.powertrain.series_hybrid.dp.soc_grid`) check it in one place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import yaml

from fleetsim.exceptions import DataError
from fleetsim.paths import DATA_DIR

DEFAULT_PARAMETERS_PATH: Path = DATA_DIR / "series_hybrid" / "parameters.yaml"


@dataclass(frozen=True)
class SeriesHybridParameters:
    """Every number of ``data/series_hybrid/parameters.yaml`` (PE2024 Tables 3, 5, 6, 7); units in the names.

    The field names are the YAML keys (see the file for each value's source). Short aliases used by the DP
    and the sizing code are properties: ``c_fuel_eur_per_l``, ``c_ee_eur_per_kwh``, ``alpha_kg_per_kwh``,
    ``wc_eur_per_t``, ``eta_charge_grid``, ``beta1_eur``, ``beta2_eur``, ``days``, ``start_fuel_g_per_kw``.
    """

    target_ice_rated_kw: float
    target_ice_volume_m3: float
    target_transmission_volume_m3: float
    rear_wheel_radius_m: float
    ice_nominal_efficiency: float
    ice_ref_rated_kw: float
    ice_ref_rated_speed_rpm: float
    ice_best_speed_ratio: float
    ice_transient_fuel_coefficient: float
    ice_start_fuel_ml_per_kw: float
    ice_idle_fuel_l_per_h_per_kw: float
    diesel_density_kg_per_l: float
    diesel_heating_value_mj_per_kg: float
    diesel_co2_kg_per_l: float
    em_ref_rated_kw: float
    em_ref_max_speed_rpm: float
    em_ref_max_torque_nm: float
    em_rated_kw: float
    battery_max_charge_c_rate: float
    battery_max_discharge_c_rate: float
    battery_energy_density_wh_per_l: float
    gearbox_ratio_road: float
    gearbox_ratio_work: float
    gearbox_efficiency: float
    pto_gear_ratio: float
    pto_gear_efficiency: float
    ice_generator_gear_efficiency: float
    dcdc_efficiency: float
    fuel_cost_eur_per_l: float
    electricity_cost_eur_per_kwh: float
    grid_emission_factor_g_per_kwh: float
    white_certificate_cost_eur_per_t: float
    grid_charge_efficiency: float
    drivability_beta1_eur: float
    drivability_beta2_eur: float
    days_per_year: float
    years: float
    volume_allowed_m3: float
    soc_initial: float
    soc_grid_step: float
    soc_min: float
    soc_max: float
    soc_regen_max: float
    soc_electric_min: float
    penalty_dissipation_eur: float
    penalty_electric_low_soc_eur: float
    ice_volume_kw_per_m3: float
    ice_cost_eur_per_kw: float
    machine_volume_kw_per_l_a: float
    machine_volume_kw_per_l_b: float
    generator_cost_eur_per_kw: float
    generator_cost_fixed_eur: float
    em_cost_factor: float
    battery_volume_kwh_per_m3: float
    battery_cost_eur_per_kwh: float
    powertrain_share_hybrid: float
    powertrain_share_traditional: float
    powertrain_share_electric: float
    traditional_fuel_l_per_day: float
    traditional_powertrain_efficiency: float
    electric_powertrain_efficiency: float
    electric_battery_margin: float
    sizing_ice_kw: tuple[float, ...]
    sizing_generator_kw: tuple[float, ...]
    sizing_battery_kwh: tuple[float, ...]
    sizing_gear_ratio: tuple[float, ...]
    sizing_max_power_mismatch: float
    sizing_min_battery_c_rate_for_em: float
    cycle_rest_start_s: float
    cycle_rest_after_operation_s: float
    cycle_heavy_atomizer_cycles: float
    cycle_heavy_weeder_cycles: float
    cycle_correlation_time_s: float
    cycle_peak_half_width_s: float
    cycle_peak_headroom: float
    cycle_speed_cv: float
    cycle_min_speed_ratio: float
    cycle_load_speed_correlation: float
    cycle_transport_accel_share: float
    cycle_transport_decel_share: float
    cycle_transport_brake_ratio: float
    source: str = field(default="<defaults>", compare=False)

    # Short names used in PE2024's cost function (Eq. 15) and by the DP / sizing code.
    @property
    def c_fuel_eur_per_l(self) -> float:
        """c_fuel, agro-diesel cost [€/L]."""
        return self.fuel_cost_eur_per_l

    @property
    def c_ee_eur_per_kwh(self) -> float:
        """c_EE, grid electricity cost [€/kWh]."""
        return self.electricity_cost_eur_per_kwh

    @property
    def alpha_kg_per_kwh(self) -> float:
        """α, grid emission factor [kg CO₂/kWh]."""
        return self.grid_emission_factor_g_per_kwh / 1000.0

    @property
    def wc_eur_per_t(self) -> float:
        """WC, white-certificate cost [€/t CO₂]."""
        return self.white_certificate_cost_eur_per_t

    @property
    def wc_eur_per_kg(self) -> float:
        """WC per kg [€/kg CO₂] (so that α · WC is in €/kWh)."""
        return self.white_certificate_cost_eur_per_t / 1000.0

    @property
    def eta_charge_grid(self) -> float:
        """η_charge-grid [-]."""
        return self.grid_charge_efficiency

    @property
    def beta1_eur(self) -> float:
        """β1, drivability coefficient of Δu1² [€]."""
        return self.drivability_beta1_eur

    @property
    def beta2_eur(self) -> float:
        """β2, drivability coefficient of Δu2² [€]."""
        return self.drivability_beta2_eur

    @property
    def days(self) -> float:
        """Working days per year [d]."""
        return self.days_per_year

    @property
    def grid_energy_price_eur_per_kwh(self) -> float:
        """c_EE + α WC, the price of one kWh taken from the grid, emissions included [€/kWh] (Eq. 15)."""
        return self.electricity_cost_eur_per_kwh + self.alpha_kg_per_kwh * self.wc_eur_per_kg

    @property
    def start_fuel_g_per_kw(self) -> float:
        """ICE start fuel per kW of rated power [g/kW] (mL/kW × kg/L = g/kW)."""
        return self.ice_start_fuel_ml_per_kw * self.diesel_density_kg_per_l


_TUPLE_FIELDS = {"sizing_ice_kw", "sizing_generator_kw", "sizing_battery_kwh", "sizing_gear_ratio"}


def load_parameters(path: Path | str = DEFAULT_PARAMETERS_PATH) -> SeriesHybridParameters:
    """Read the series-hybrid parameters (PE2024 Tables 3, 5, 6, 7) from YAML.

    Parameters
    ----------
    path : pathlib.Path or str
        The YAML file; every key of :class:`SeriesHybridParameters` is required, no others are allowed.

    Returns
    -------
    SeriesHybridParameters

    Raises
    ------
    DataError
        The file is missing, not a mapping, lacks a key, has an unknown key or a non-numeric value.
    """
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise DataError(path, "file", None, f"cannot be read: {exc}") from exc
    if not isinstance(raw, dict):
        raise DataError(path, "top level", type(raw).__name__, "must be a mapping of key: value")
    names = [f.name for f in fields(SeriesHybridParameters) if f.name != "source"]
    unknown = sorted(set(raw) - set(names))
    if unknown:
        raise DataError(path, f"key '{unknown[0]}'", raw[unknown[0]], "unknown key")
    values: dict[str, Any] = {}
    for name in names:
        if name not in raw:
            raise DataError(path, f"key '{name}'", None, "missing")
        value = raw[name]
        if name in _TUPLE_FIELDS:
            if not isinstance(value, list) or not value:
                raise DataError(path, f"key '{name}'", value, "must be a non-empty list of numbers")
            values[name] = tuple(_number(path, name, v) for v in value)
        else:
            values[name] = _number(path, name, value)
    return SeriesHybridParameters(**values, source=str(path))


def _number(path: Path, name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise DataError(path, f"key '{name}'", value, "must be a finite number")
    return float(value)


_DEFAULT_PARAMETERS: SeriesHybridParameters | None = None


def default_parameters() -> SeriesHybridParameters:
    """The bundled parameters (``data/series_hybrid/parameters.yaml``), read once and cached."""
    global _DEFAULT_PARAMETERS
    if _DEFAULT_PARAMETERS is None:
        _DEFAULT_PARAMETERS = load_parameters()
    return _DEFAULT_PARAMETERS


def soc_grid_steps(soc_step: float, soc_min: float, soc_max: float) -> int:
    """The number of steps of the uniform SoC grid from ``soc_min`` to ``soc_max`` with step ``soc_step`` [-].

    Raises
    ------
    ValueError
        If the step is outside [0.001, 0.1] or does not divide the window (0.85 for the defaults).
    """
    span = soc_max - soc_min
    if not (0.001 - 1e-12 <= soc_step <= 0.1 + 1e-12):
        raise ValueError(f"soc_step {soc_step!r} outside [0.001, 0.1]")
    n = span / soc_step
    if abs(n - round(n)) > 1e-6:
        raise ValueError(f"soc_step {soc_step!r} does not divide the SoC window {span:g}")
    return round(n)
