"""The series-hybrid powertrain as seen by the DP controller (PE2024 §3.1.2, §3.2.1; SPEC §12.1–12.2).

:func:`control_outcomes` evaluates, for every 1-s step of a duty cycle and every control pair
(u1, u2) ∈ {1, 2, 3, 4} × {road, work}, the fuel, the battery's chemical energy, the feasibility and the
quantities the DP's SoC-dependent rules need. Nothing here depends on the SoC: the DP applies the SoC window,
the regeneration rule, the low-SoC electric penalty and the dissipation penalty itself (SPEC §12.2).

DC-bus power balance (all in kW, > 0 means drawn from the battery)::

    battery = EM_electric + hydraulic / η_DCDC − generator_electric

where EM_electric is the traction EM's electric power for the wheels (gearbox R ∈ {72, 167}, η 0.95) and the
PTO (gear 3.6, η 0.98), both driven by the same EM shaft.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from fleetsim.exceptions import ConfigError, DataError
from fleetsim.paths import DATA_DIR
from fleetsim.powertrain.series_hybrid import components as comp
from fleetsim.powertrain.series_hybrid.scaling import (
    ScaledEngine,
    ScaledMachine,
    scale_engine,
    scale_machine,
)

#: u1: 1 all-electric (genset off), 2 ICE at its maximum-efficiency point, 3 ICE at maximum power,
#: 4 ICE follows the electric load at the best-efficiency speed (idles when the load is ≤ 0).
CONTROLS_U1: tuple[int, ...] = (1, 2, 3, 4)
#: u2: gearbox gear — "road" = total ratio 72, "work" = total ratio 167 (efficiency 0.95).
CONTROLS_U2: tuple[str, ...] = ("road", "work")
#: Flattened control index k = 2 * i1 + i2 (i1 = index in CONTROLS_U1, i2 = index in CONTROLS_U2).
CONTROL_PAIRS: tuple[tuple[int, str], ...] = tuple((u1, u2) for u1 in CONTROLS_U1 for u2 in CONTROLS_U2)

DEFAULT_PARAMETERS_PATH: Path = DATA_DIR / "series_hybrid" / "parameters.yaml"


# ------------------------------------------------------------------------------------- parameters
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


# ---------------------------------------------------------------------------------- configuration
@dataclass(frozen=True)
class SeriesHybridConfig:
    """One sizing configuration of the series hybrid (PE2024 §3.2.2).

    Attributes
    ----------
    ice_kw : float
        ICE rated power P_ICE-d [kW].
    generator_kw : float
        Generator (+ rectifier) rated power P_GEN-d [kW].
    battery_kwh : float
        Battery energy capacity E_bat [kWh].
    gear_ratio : float
        G, ICE → generator single gear: generator speed = ICE speed / G [-].
    em_kw : float
        Traction EM (+ inverter) rated power [kW] (80 = the reference EM, SPEC §12.1).

    Raises
    ------
    ConfigError
        A field is not a finite number > 0 (the message names the field and the value).
    """

    ice_kw: float
    generator_kw: float
    battery_kwh: float
    gear_ratio: float
    em_kw: float = 80.0

    def __post_init__(self) -> None:
        for name in ("ice_kw", "generator_kw", "battery_kwh", "gear_ratio", "em_kw"):
            value = getattr(self, name)
            ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
            if not ok or value <= 0.0:
                raise ConfigError("SeriesHybridConfig", name, value, "must be a finite number > 0")


# ------------------------------------------------------------------------------------- duty cycle
@dataclass(frozen=True)
class DutyCycle:
    """A load cycle sampled every ``dt_s`` (PE2024 §2; SPEC §12.4). All arrays have the same length T.

    Attributes
    ----------
    time_s : numpy.ndarray
        Sample start times [s].
    speed_m_s : numpy.ndarray
        Vehicle speed [m/s] (≥ 0); sets the EM speed through the gearbox (and the PTO through the EM).
    traction_kw : numpy.ndarray
        Power at the rear wheels [kW]. Negative = braking: the wheels drive the EM back through the gearbox
        (× 0.95); the EM regenerates up to its torque limit (Eq. 9) and the friction brakes take the rest.
        Whether the regenerated power may charge the battery (SoC < 0.85) is the DP's choice between the
        ``*_no_regen`` and the regular arrays of :class:`ControlOutcomes`.
    pto_kw : numpy.ndarray
        Power at the PTO shaft [kW] (≥ 0), driven by the traction EM through the PTO gear (3.6, η 0.98).
    hydraulic_kw : numpy.ndarray
        Power into the electric hydraulic pumps [kW] (≥ 0), drawn from the bus through the DC-DC (η 0.95).
    operation : numpy.ndarray of str
        Operation label of each sample ("rest", "atomizer", …).
    dt_s : float
        Step length [s].

    Raises
    ------
    DataError
        Arrays of different lengths, non-finite values, negative speed, PTO or hydraulic power, dt ≤ 0.
    """

    time_s: NDArray[np.float64]
    speed_m_s: NDArray[np.float64]
    traction_kw: NDArray[np.float64]
    pto_kw: NDArray[np.float64]
    hydraulic_kw: NDArray[np.float64]
    operation: NDArray[np.str_]
    dt_s: float = 1.0
    source: str = field(default="<generated>", compare=False)

    def __post_init__(self) -> None:
        n = None
        for name in ("time_s", "speed_m_s", "traction_kw", "pto_kw", "hydraulic_kw"):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.ndim != 1:
                raise DataError(self.source, f"column '{name}'", arr.shape, "must be one-dimensional")
            if n is None:
                n = arr.size
            if arr.size != n:
                raise DataError(self.source, f"column '{name}'", arr.size, f"length differs from time_s ({n})")
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise DataError(self.source, f"column '{name}', row {bad[0]}", arr[bad[0]], "must be finite")
            if name in ("speed_m_s", "pto_kw", "hydraulic_kw"):
                neg = np.flatnonzero(arr < 0.0)
                if neg.size:
                    raise DataError(self.source, f"column '{name}', row {neg[0]}", arr[neg[0]], "must be >= 0")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        op = np.asarray(self.operation).astype(str)
        if op.shape != (n,):
            raise DataError(self.source, "column 'operation'", op.shape, f"length differs from time_s ({n})")
        op.setflags(write=False)
        object.__setattr__(self, "operation", op)
        if not (isinstance(self.dt_s, (int, float)) and math.isfinite(self.dt_s) and self.dt_s > 0.0):
            raise DataError(self.source, "dt_s", self.dt_s, "must be a finite number > 0")

    def __len__(self) -> int:
        return int(self.time_s.size)

    @property
    def duration_s(self) -> float:
        """Cycle length T · dt [s]."""
        return len(self) * float(self.dt_s)

    @property
    def total_kw(self) -> NDArray[np.float64]:
        """System power traction + PTO + hydraulic [kW] (Table 4's "power system")."""
        return self.traction_kw + self.pto_kw + self.hydraulic_kw


# -------------------------------------------------------------------------------------- outcomes
@dataclass(frozen=True)
class ControlOutcomes:
    """Per-step outcomes of every control pair; arrays of shape (T, 4, 2) = time × u1 × u2.

    Axis 1 follows :data:`CONTROLS_U1` (1, 2, 3, 4), axis 2 :data:`CONTROLS_U2` (road, work). Nothing depends
    on the SoC. At infeasible points the numbers are finite but meaningless: use ``feasible``.

    Two variants of the battery quantities exist because PE2024 allows regenerative charging only below
    SoC 0.85: the plain arrays let the regenerated power charge the battery; the ``*_no_regen`` arrays send it
    to the friction brakes. Fuel, ICE power and dissipation are the same in both.

    Attributes
    ----------
    fuel_g : ndarray (T, 4, 2)
        Fuel burnt in the step [g]: static Eq. 5 plus the transient Eq. 6 term computed as if the previous
        step had used the same control (0 for u1 = 2, 3, whose ICE power is constant). For the exact term
        across a control change use :meth:`transition_fuel_g`. The ICE start fuel is not included.
    fuel_static_g : ndarray (T, 4, 2)
        Static fuel (Eq. 5) of the step [g] (idle fuel included for u1 = 4 at zero load).
    battery_chem_kwh : ndarray (T, 4, 2)
        Energy leaving the battery's chemical store in the step [kWh] (> 0 discharge, < 0 charge), C-rate
        efficiency Eq. 11 included; ΔSoC = −battery_chem_kwh / E_bat (Eq. 10). Regeneration allowed.
    battery_chem_no_regen_kwh : ndarray (T, 4, 2)
        The same with the regenerated power sent to the brakes (SoC ≥ 0.85) [kWh].
    regen_kwh : ndarray (T, 4, 2)
        Part of the charge due to regenerative braking = battery_chem_no_regen_kwh − battery_chem_kwh [kWh] (≥ 0).
    feasible : ndarray (T, 4, 2) of bool
        EM speed ≤ ω_max and torque ≤ Eq. 9 limit; generator likewise at the genset's speed and torque;
        u1 = 4 only if the ICE can supply the load at 70 % speed (P_ICE ≤ P_e); battery discharge ≤ 5C at the
        terminals. False = infinite cost. Regeneration allowed.
    feasible_no_regen : ndarray (T, 4, 2) of bool
        The same with regeneration disallowed (the discharge may then exceed 5C where it did not).
    dissipated_kw : ndarray (T, 4, 2)
        Generator power that must be dissipated because the battery charge power would exceed 2C [kW]
        (> 0 only for u1 = 2, 3; the DP adds penalty 100 when > 0). Regenerated power over the limit goes to the
        brakes first and is not counted here.
    ice_on : ndarray (T, 4, 2) of bool
        ICE running (u1 = 2, 3, 4, idling included); the DP adds the start fuel on an off → on change.
    ice_kw : ndarray (T, 4, 2)
        ICE brake power [kW] (0 when off or idling).
    generator_kw : ndarray (T, 4, 2)
        Generator electric power into the bus [kW] (≥ 0).
    battery_kw : ndarray (T, 4, 2)
        Battery terminal (bus) power [kW] (> 0 discharge), regeneration allowed, after the 2C limit.
    battery_no_regen_kw : ndarray (T, 4, 2)
        The same without regeneration [kW].
    em_electric_kw : ndarray (T, 4, 2)
        Traction EM electric power [kW] (< 0 regenerating; broadcast along u1).
    hydraulic_bus_kw : ndarray (T, 4, 2)
        Bus power of the hydraulic pumps through the DC-DC [kW] (broadcast along u1 and u2).
    dt_s : float
        Step length [s].
    ice_rated_kw, battery_kwh : float
        The configuration's P_ICE-d [kW] and E_bat [kWh].
    transient_fuel_coefficient : float
        The 0.2 of Eq. 6 [-].
    diesel_density_kg_per_l : float
        ρ [kg/L], to convert grams to litres (see :attr:`fuel_l`).
    """

    fuel_g: NDArray[np.float64]
    fuel_static_g: NDArray[np.float64]
    battery_chem_kwh: NDArray[np.float64]
    battery_chem_no_regen_kwh: NDArray[np.float64]
    regen_kwh: NDArray[np.float64]
    feasible: NDArray[np.bool_]
    feasible_no_regen: NDArray[np.bool_]
    dissipated_kw: NDArray[np.float64]
    ice_on: NDArray[np.bool_]
    ice_kw: NDArray[np.float64]
    generator_kw: NDArray[np.float64]
    battery_kw: NDArray[np.float64]
    battery_no_regen_kw: NDArray[np.float64]
    em_electric_kw: NDArray[np.float64]
    hydraulic_bus_kw: NDArray[np.float64]
    dt_s: float
    ice_rated_kw: float
    battery_kwh: float
    transient_fuel_coefficient: float
    diesel_density_kg_per_l: float

    @property
    def shape(self) -> tuple[int, int, int]:
        """(T, 4, 2)."""
        return self.fuel_g.shape  # type: ignore[return-value]

    @property
    def fuel_l(self) -> NDArray[np.float64]:
        """``fuel_g`` in litres [L] (g / (1000 ρ))."""
        return self.fuel_g / (1000.0 * self.diesel_density_kg_per_l)

    def transition_fuel_g(self, start_fuel_g: float = 0.0) -> NDArray[np.float64]:
        """Exact fuel of every step for every (previous, current) flat control pair [g], shape (T, 8, 8).

        ``out[t, j, k]`` = static fuel of control k at step t × (1 + 0.2 |P_ICE[t−1, j] − P_ICE[t, k]| / P_ICE-d)
        (Eq. 6) + ``start_fuel_g`` if the ICE is off under j and on under k. Flat index k = 2 i1 + i2
        (:data:`CONTROL_PAIRS`). At t = 0 the "previous" ICE power is that of control j at step 0.

        Parameters
        ----------
        start_fuel_g : float
            Fuel of one ICE start [g] (:func:`ice_start_fuel_g`).
        """
        t_steps = self.fuel_g.shape[0]
        static = self.fuel_static_g.reshape(t_steps, 8)
        ice = self.ice_kw.reshape(t_steps, 8)
        previous = np.vstack([ice[:1], ice[:-1]])
        delta = np.abs(previous[:, :, None] - ice[:, None, :])
        out = static[:, None, :] * (1.0 + self.transient_fuel_coefficient * delta / self.ice_rated_kw)
        on = self.ice_on.reshape(t_steps, 8)
        starts = (~on[:, :, None]) & on[:, None, :]
        return out + start_fuel_g * starts


# ------------------------------------------------------------------------------------- the model
@dataclass(frozen=True)
class Genset:
    """The configuration's scaled components (Eq. 17–19) and genset operating points of u1 = 2 and 3."""

    engine: ScaledEngine
    generator: ScaledMachine
    traction_em: ScaledMachine
    best_speed_ratio: float
    best_power_ratio: float


def build_genset(config: SeriesHybridConfig, params: SeriesHybridParameters) -> Genset:
    """Scale the ICE, the generator and the traction EM of a configuration (PE2024 Eq. 17–19)."""
    return Genset(
        engine=scale_engine(config.ice_kw, params.ice_ref_rated_kw, params.ice_ref_rated_speed_rpm),
        generator=scale_machine(
            config.generator_kw, params.em_ref_rated_kw, params.em_ref_max_speed_rpm, params.em_ref_max_torque_nm
        ),
        traction_em=scale_machine(
            config.em_kw, params.em_ref_rated_kw, params.em_ref_max_speed_rpm, params.em_ref_max_torque_nm
        ),
        best_speed_ratio=params.ice_best_speed_ratio,
        best_power_ratio=comp.ice_best_power_ratio(),
    )


def ice_start_fuel_g(config: SeriesHybridConfig, params: SeriesHybridParameters | None = None) -> float:
    """Fuel of one ICE start [g]: 0.1 mL per kW of rated power × 0.85 kg/L (SPEC §12.2 assumption).

    PE2024 scales the values of Varani et al. (2022) linearly with the rated power but does not print them.
    """
    p = params or default_parameters()
    return config.ice_kw * p.start_fuel_g_per_kw


def _genset_electric_kw(
    ice_kw: NDArray[np.float64] | float, generator_speed_rad_s: float, genset: Genset, gear_efficiency: float
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Generator electric output [kW] and feasibility for an ICE brake power at a genset speed (Eq. 8, 9, 13)."""
    mech_kw = np.asarray(ice_kw, dtype=float) * gear_efficiency
    electric, feasible = comp.em_electric_power_kw(
        -mech_kw, generator_speed_rad_s, genset.generator.max_speed_rad_s, genset.generator.max_torque_nm
    )
    return -electric, feasible


def control_outcomes(
    config: SeriesHybridConfig, cycle: DutyCycle, params: SeriesHybridParameters | None = None
) -> ControlOutcomes:
    """Outcomes of the 8 control pairs at every step of a duty cycle (PE2024 Eq. 2–13; SPEC §12.1–12.2).

    Parameters
    ----------
    config : SeriesHybridConfig
        Component sizes.
    cycle : DutyCycle
        The load cycle (T steps of ``cycle.dt_s``).
    params : SeriesHybridParameters, optional
        Model parameters; the bundled file when omitted.

    Returns
    -------
    ControlOutcomes
        Arrays of shape (T, 4, 2); see the class for their meaning.

    Notes
    -----
    - EM speed = v / r × R(u2); EM shaft power = traction ⊕ 0.95 + PTO ⊕ 0.98 (⊕: divide when the load draws,
      multiply when it drives back). Braking beyond the EM torque limit goes to the friction brakes.
    - u1 = 2: ICE at n = 0.70 n_d and P = p* P_e(0.70 n_d), p* ≈ 0.754 the maximum of μ_p (η ≈ 0.375).
      u1 = 3: ICE at n_d and P_ICE-d. u1 = 4: n = 0.70 n_d, the generator supplies the positive bus load
      (EM motoring + hydraulics); regenerated power charges the battery; idle (P = 0) when that load is 0.
    - Generator: speed = ICE speed / G, torque = P_ICE × 0.98 / speed, efficiency Eq. 8 on |T_r|.
    - Battery terminal power clipped at −2C (charge); the generator surplus over it is ``dissipated_kw``.
    """
    p = params or default_parameters()
    genset = build_genset(config, p)
    dt_s = float(cycle.dt_s)
    t_steps = len(cycle)
    e_bat = config.battery_kwh

    # --- traction EM (per gear) ---------------------------------------------------------------------
    ratios = np.array([p.gearbox_ratio_road, p.gearbox_ratio_work])
    wheel = comp.wheel_speed_rad_s(cycle.speed_m_s, p.rear_wheel_radius_m)
    em_speed = comp.gear_input_speed_rad_s(wheel[:, None], ratios[None, :])  # (T, 2)
    shaft_kw = comp.drive_side_power_kw(cycle.traction_kw, p.gearbox_efficiency) + comp.drive_side_power_kw(
        cycle.pto_kw, p.pto_gear_efficiency
    )
    em = genset.traction_em
    em_max_kw = comp.em_max_shaft_power_kw(em_speed, em.max_speed_rad_s, em.max_torque_nm)
    # regeneration limited by the EM torque: the friction brakes take the rest (never infeasible)
    em_shaft = np.where(shaft_kw[:, None] < 0.0, np.maximum(shaft_kw[:, None], -em_max_kw), shaft_kw[:, None])
    em_elec, em_ok = comp.em_electric_power_kw(
        em_shaft, em_speed, genset.traction_em.max_speed_rad_s, genset.traction_em.max_torque_nm
    )  # (T, 2)
    hyd_bus = comp.hydraulic_bus_power_kw(cycle.hydraulic_kw, p.dcdc_efficiency)  # (T,)
    regen_bus = np.maximum(-em_elec, 0.0)
    positive_load = np.maximum(em_elec, 0.0) + hyd_bus[:, None]  # (T, 2)

    # --- genset per u1 ---------------------------------------------------------------------------------
    eng = genset.engine
    r_best = genset.best_speed_ratio
    g_eff = p.ice_generator_gear_efficiency
    speed_best = r_best * eng.rated_speed_rad_s / config.gear_ratio  # generator speed, u1 = 2 and 4
    speed_max = eng.rated_speed_rad_s / config.gear_ratio  # u1 = 3
    pe_best = float(comp.ice_max_power_kw(r_best, eng.rated_kw))
    ice2 = genset.best_power_ratio * pe_best
    ice3 = float(comp.ice_max_power_kw(1.0, eng.rated_kw))
    gen2, ok2 = _genset_electric_kw(ice2, speed_best, genset, g_eff)
    gen3, ok3 = _genset_electric_kw(ice3, speed_max, genset, g_eff)

    # u1 = 4: invert the genset curve P_elec(P_ICE) at the best-efficiency speed on a fine grid.
    gen_cap_mech = float(
        comp.em_max_shaft_power_kw(speed_best, genset.generator.max_speed_rad_s, genset.generator.max_torque_nm)
    )
    ice_grid = np.linspace(0.0, min(gen_cap_mech / g_eff, pe_best), 4001)
    elec_grid, _ = _genset_electric_kw(ice_grid, speed_best, genset, g_eff)
    elec_grid = np.maximum.accumulate(elec_grid)  # monotone on the feasible region; guard interp
    gen4_speed_ok = speed_best <= genset.generator.max_speed_rad_s
    ice4 = np.interp(positive_load, elec_grid, ice_grid)  # (T, 2)
    ok4 = (positive_load <= elec_grid[-1]) & gen4_speed_ok
    gen4 = np.minimum(positive_load, elec_grid[-1])
    idle4 = positive_load <= 0.0
    ice4 = np.where(idle4, 0.0, ice4)
    gen4 = np.where(idle4, 0.0, gen4)

    shape = (t_steps, 4, 2)
    ice_kw = np.empty(shape)
    ice_kw[:, 0, :] = 0.0
    ice_kw[:, 1, :] = ice2
    ice_kw[:, 2, :] = ice3
    ice_kw[:, 3, :] = ice4
    gen_kw = np.empty(shape)
    gen_kw[:, 0, :] = 0.0
    gen_kw[:, 1, :] = gen2
    gen_kw[:, 2, :] = gen3
    gen_kw[:, 3, :] = gen4

    # --- fuel (Eq. 2-6): u1 = 2, 3 are fixed operating points, u1 = 4 varies per step ---------------------
    def static_fuel_g(power_kw: Any, speed_ratio: float) -> NDArray[np.float64]:
        eta = comp.ice_efficiency(power_kw, speed_ratio, eng.rated_kw, p.ice_nominal_efficiency)
        return comp.ice_fuel_flow_static_g_per_s(power_kw, eta, p.diesel_heating_value_mj_per_kg) * dt_s

    idle_g = p.ice_idle_fuel_l_per_h_per_kw * eng.rated_kw * p.diesel_density_kg_per_l * 1000.0 / 3600.0 * dt_s
    fuel_static = np.empty(shape)
    fuel_static[:, 0, :] = 0.0
    fuel_static[:, 1, :] = static_fuel_g(ice2, r_best)
    fuel_static[:, 2, :] = static_fuel_g(ice3, 1.0)
    fuel_static[:, 3, :] = np.where(idle4, idle_g, static_fuel_g(ice4, r_best))
    fuel = fuel_static.copy()
    # same-control transient (Eq. 6): only u1 = 4 changes its ICE power from step to step
    previous4 = np.concatenate([ice4[:1], ice4[:-1]], axis=0)
    fuel[:, 3, :] *= comp.ice_transient_fuel_factor(previous4, ice4, eng.rated_kw, p.ice_transient_fuel_coefficient)

    # --- DC bus and battery (Eq. 10-11) ---------------------------------------------------------------
    load = positive_load[:, None, :]
    regen = regen_bus[:, None, :]
    charge_limit = p.battery_max_charge_c_rate * e_bat
    discharge_limit = p.battery_max_discharge_c_rate * e_bat
    battery_no_regen = np.maximum(load - gen_kw, -charge_limit)
    battery = np.maximum(load - gen_kw - regen, -charge_limit)
    dissipated = np.maximum(gen_kw - load - charge_limit, 0.0)
    chem = comp.battery_chemical_power_kw(battery, e_bat) * dt_s / comp.SECONDS_PER_HOUR
    chem_no_regen = comp.battery_chemical_power_kw(battery_no_regen, e_bat) * dt_s / comp.SECONDS_PER_HOUR

    # --- feasibility ----------------------------------------------------------------------------------
    genset_ok = np.empty(shape, dtype=bool)
    genset_ok[:, 0, :] = True
    genset_ok[:, 1, :] = bool(ok2)
    genset_ok[:, 2, :] = bool(ok3)
    genset_ok[:, 3, :] = ok4
    base_ok = genset_ok & em_ok[:, None, :]
    feasible = base_ok & (battery <= discharge_limit)
    feasible_no_regen = base_ok & (battery_no_regen <= discharge_limit)

    ice_on = np.ones(shape, dtype=bool)
    ice_on[:, 0, :] = False
    return ControlOutcomes(
        fuel_g=fuel,
        fuel_static_g=fuel_static,
        battery_chem_kwh=chem,
        battery_chem_no_regen_kwh=chem_no_regen,
        regen_kwh=np.maximum(chem_no_regen - chem, 0.0),
        feasible=feasible,
        feasible_no_regen=feasible_no_regen,
        dissipated_kw=dissipated,
        ice_on=ice_on,
        ice_kw=ice_kw,
        generator_kw=gen_kw,
        battery_kw=battery,
        battery_no_regen_kw=battery_no_regen,
        em_electric_kw=np.broadcast_to(em_elec[:, None, :], shape),
        hydraulic_bus_kw=np.broadcast_to(hyd_bus[:, None, None], shape),
        dt_s=dt_s,
        ice_rated_kw=eng.rated_kw,
        battery_kwh=e_bat,
        transient_fuel_coefficient=p.ice_transient_fuel_coefficient,
        diesel_density_kg_per_l=p.diesel_density_kg_per_l,
    )
