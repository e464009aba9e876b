"""The outcomes of every control of the series hybrid at every step of a duty cycle (PE2024 Eq. 2–13; SPEC §12.1–12.2).

:func:`control_outcomes` evaluates, for every 1-s step of a duty cycle and every control pair
(u1, u2) ∈ {1, 2, 3, 4} × {road, work}, the fuel, the battery's chemical energy, the feasibility and the
quantities the DP's SoC-dependent rules need, in four steps: the traction EM per gear (:func:`_traction`),
the genset operating point per mode u1 (:func:`_genset_modes`), the fuel (:func:`_fuel_g`) and the DC bus with
the battery (:func:`_bus_and_battery`). Nothing here depends on the SoC.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fleetsim.powertrain.series_hybrid import components as comp
from fleetsim.powertrain.series_hybrid.model_types import ControlOutcomes, DutyCycle, SeriesHybridConfig
from fleetsim.refdata.series_hybrid import SeriesHybridParameters, default_parameters
from fleetsim.powertrain.series_hybrid.scaling import (
    ScaledEngine,
    ScaledMachine,
    scale_engine,
    scale_machine,
)

#: Points of the grid on which u1 = 4 inverts the genset curve P_elec(P_ICE) [-].
_GENSET_CURVE_POINTS = 4001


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


@dataclass(frozen=True)
class _Traction:
    """The traction side of the bus per gear: EM electric power (T, 2) [kW] (< 0 regenerating), its
    feasibility (T, 2), the hydraulic bus power (T,) [kW], the regenerated bus power (T, 2) [kW] and the
    positive bus load EM motoring + hydraulics (T, 2) [kW]."""

    em_electric_kw: NDArray[np.float64]
    em_ok: NDArray[np.bool_]
    hydraulic_bus_kw: NDArray[np.float64]
    regen_bus_kw: NDArray[np.float64]
    positive_load_kw: NDArray[np.float64]


def _traction(cycle: DutyCycle, genset: Genset, p: SeriesHybridParameters) -> _Traction:
    """The traction EM per gear (Eq. 8–9): EM speed = v / r × R(u2), EM shaft power = traction ⊕ 0.95 + PTO ⊕ 0.98
    (⊕: divide when the load draws, multiply when it drives back); braking beyond the EM torque limit goes to the
    friction brakes."""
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
    return _Traction(em_elec, em_ok, hyd_bus, regen_bus, positive_load)


@dataclass(frozen=True)
class _GensetModes:
    """ICE brake power [kW], generator output [kW] and feasibility of u1 = 2, 3 (fixed points) and 4 ((T, 2)
    arrays; ``idle4`` where u1 = 4 idles at zero load)."""

    ice2_kw: Any
    ice3_kw: float
    ice4_kw: NDArray[np.float64]
    gen2_kw: NDArray[np.float64]
    gen3_kw: NDArray[np.float64]
    gen4_kw: NDArray[np.float64]
    ok2: NDArray[np.bool_]
    ok3: NDArray[np.bool_]
    ok4: NDArray[np.bool_]
    idle4: NDArray[np.bool_]


def _genset_modes(
    config: SeriesHybridConfig, genset: Genset, p: SeriesHybridParameters, positive_load_kw: NDArray[np.float64]
) -> _GensetModes:
    """The genset per u1 (Eq. 2–4, 8, 13).

    u1 = 2: ICE at n = 0.70 n_d and P = p* P_e(0.70 n_d), p* ≈ 0.754 the maximum of μ_p (η ≈ 0.375). u1 = 3: ICE
    at n_d and P_ICE-d. u1 = 4: n = 0.70 n_d, the generator supplies the positive bus load, found by inverting the
    genset curve P_elec(P_ICE) on a fine grid; idle (P = 0) when that load is 0. Generator: speed = ICE speed / G,
    torque = P_ICE × 0.98 / speed.
    """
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
    gen_cap_mech = float(
        comp.em_max_shaft_power_kw(speed_best, genset.generator.max_speed_rad_s, genset.generator.max_torque_nm)
    )
    ice_grid = np.linspace(0.0, min(gen_cap_mech / g_eff, pe_best), _GENSET_CURVE_POINTS)
    elec_grid, _ = _genset_electric_kw(ice_grid, speed_best, genset, g_eff)
    elec_grid = np.maximum.accumulate(elec_grid)  # monotone on the feasible region; guard interp
    gen4_speed_ok = speed_best <= genset.generator.max_speed_rad_s
    ice4 = np.interp(positive_load_kw, elec_grid, ice_grid)  # (T, 2)
    ok4 = (positive_load_kw <= elec_grid[-1]) & gen4_speed_ok
    gen4 = np.minimum(positive_load_kw, elec_grid[-1])
    idle4 = positive_load_kw <= 0.0
    ice4 = np.where(idle4, 0.0, ice4)
    gen4 = np.where(idle4, 0.0, gen4)
    return _GensetModes(ice2, ice3, ice4, gen2, gen3, gen4, ok2, ok3, ok4, idle4)


def _per_mode(shape: tuple[int, int, int], values: tuple[Any, Any, Any, Any], dtype: Any = float) -> np.ndarray:
    """A (T, 4, 2) array whose u1 slice i holds ``values[i]`` (broadcast)."""
    out = np.empty(shape, dtype=dtype)
    for i, value in enumerate(values):
        out[:, i, :] = value
    return out


def _fuel_g(
    modes: _GensetModes, genset: Genset, p: SeriesHybridParameters, dt_s: float, shape: tuple[int, int, int]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Static fuel (Eq. 5, idle fuel for u1 = 4 at zero load) and fuel with the same-control transient (Eq. 6)
    of every step [g]; u1 = 2, 3 are fixed operating points, only u1 = 4 changes its ICE power."""
    eng = genset.engine
    r_best = genset.best_speed_ratio

    def static_fuel_g(power_kw: Any, speed_ratio: float) -> NDArray[np.float64]:
        eta = comp.ice_efficiency(power_kw, speed_ratio, eng.rated_kw, p.ice_nominal_efficiency)
        return comp.ice_fuel_flow_static_g_per_s(power_kw, eta, p.diesel_heating_value_mj_per_kg) * dt_s

    idle_g = p.ice_idle_fuel_l_per_h_per_kw * eng.rated_kw * p.diesel_density_kg_per_l * 1000.0 / 3600.0 * dt_s
    fuel_static = np.empty(shape)
    fuel_static[:, 0, :] = 0.0
    fuel_static[:, 1, :] = static_fuel_g(modes.ice2_kw, r_best)
    fuel_static[:, 2, :] = static_fuel_g(modes.ice3_kw, 1.0)
    fuel_static[:, 3, :] = np.where(modes.idle4, idle_g, static_fuel_g(modes.ice4_kw, r_best))
    fuel = fuel_static.copy()
    ice4 = modes.ice4_kw
    previous4 = np.concatenate([ice4[:1], ice4[:-1]], axis=0)
    fuel[:, 3, :] *= comp.ice_transient_fuel_factor(previous4, ice4, eng.rated_kw, p.ice_transient_fuel_coefficient)
    return fuel_static, fuel


def _bus_and_battery(
    traction: _Traction, gen_kw: np.ndarray, e_bat_kwh: float, p: SeriesHybridParameters, dt_s: float
) -> dict[str, np.ndarray]:
    """DC bus and battery (Eq. 10–11): terminal power clipped at −2C (charge), with and without regeneration, the
    generator surplus over the limit (``dissipated``), and the chemical energy of the step [kWh]."""
    load = traction.positive_load_kw[:, None, :]
    regen = traction.regen_bus_kw[:, None, :]
    charge_limit = p.battery_max_charge_c_rate * e_bat_kwh
    battery_no_regen = np.maximum(load - gen_kw, -charge_limit)
    battery = np.maximum(load - gen_kw - regen, -charge_limit)
    return {
        "battery": battery,
        "battery_no_regen": battery_no_regen,
        "dissipated": np.maximum(gen_kw - load - charge_limit, 0.0),
        "chem": comp.battery_chemical_power_kw(battery, e_bat_kwh) * dt_s / comp.SECONDS_PER_HOUR,
        "chem_no_regen": comp.battery_chemical_power_kw(battery_no_regen, e_bat_kwh) * dt_s / comp.SECONDS_PER_HOUR,
    }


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
        Arrays of shape (T, 4, 2); see the class for their meaning. Feasible: EM and generator within their
        speed and torque limits, u1 = 4 only where the ICE can carry the load, discharge ≤ 5C.
    """
    p = params or default_parameters()
    genset = build_genset(config, p)
    dt_s = float(cycle.dt_s)
    shape = (len(cycle), 4, 2)
    e_bat = config.battery_kwh
    traction = _traction(cycle, genset, p)
    modes = _genset_modes(config, genset, p, traction.positive_load_kw)
    ice_kw = _per_mode(shape, (0.0, modes.ice2_kw, modes.ice3_kw, modes.ice4_kw))
    gen_kw = _per_mode(shape, (0.0, modes.gen2_kw, modes.gen3_kw, modes.gen4_kw))
    fuel_static, fuel = _fuel_g(modes, genset, p, dt_s, shape)
    bus = _bus_and_battery(traction, gen_kw, e_bat, p, dt_s)
    genset_ok = _per_mode(shape, (True, bool(modes.ok2), bool(modes.ok3), modes.ok4), dtype=bool)
    base_ok = genset_ok & traction.em_ok[:, None, :]
    discharge_limit = p.battery_max_discharge_c_rate * e_bat
    ice_on = np.ones(shape, dtype=bool)
    ice_on[:, 0, :] = False
    return ControlOutcomes(
        fuel_g=fuel,
        fuel_static_g=fuel_static,
        battery_chem_kwh=bus["chem"],
        battery_chem_no_regen_kwh=bus["chem_no_regen"],
        regen_kwh=np.maximum(bus["chem_no_regen"] - bus["chem"], 0.0),
        feasible=base_ok & (bus["battery"] <= discharge_limit),
        feasible_no_regen=base_ok & (bus["battery_no_regen"] <= discharge_limit),
        dissipated_kw=bus["dissipated"],
        ice_on=ice_on,
        ice_kw=ice_kw,
        generator_kw=gen_kw,
        battery_kw=bus["battery"],
        battery_no_regen_kw=bus["battery_no_regen"],
        em_electric_kw=np.broadcast_to(traction.em_electric_kw[:, None, :], shape),
        hydraulic_bus_kw=np.broadcast_to(traction.hydraulic_bus_kw[:, None, None], shape),
        dt_s=dt_s,
        ice_rated_kw=genset.engine.rated_kw,
        battery_kwh=e_bat,
        transient_fuel_coefficient=p.ice_transient_fuel_coefficient,
        diesel_density_kg_per_l=p.diesel_density_kg_per_l,
    )
