"""Energy stores and energy supply: battery and diesel energy at the wheels, charging, the pump (SPEC §7–§8).

L2020 Eq. 1, 2, 14, 15 and §2.8. Conventions:

- *wheel energy* [kWh] is what field work and road transport draw (P_field × t, E_road);
- *battery energy* [kWh] is on the rated-energy scale, ΔSoC × E_R: a battery-electric vehicle draws
  wheel / (η_battery η_motor η_transmission) of it, so a full window E_R (θ_max − θ_min) gives
  E_R (θ_max − θ_min) η_battery η_motor η_transmission at the wheels (SPEC §7);
- recharging restores the battery energy drawn (the "energy into the battery", charging time proportional to
  it, SPEC §16) at P_C η_charger (Eq. 15); the grid delivers energy into the battery / η_charger;
- diesel: the whole tank is usable, E = V ρ H (130 L → 1315 kWh); wheel energy = E η_engine η_transmission.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from fleetsim.exceptions import PhysicsError
from fleetsim.physics.constants import (
    BATTERY_EFFICIENCY,
    CHARGER_EFFICIENCY,
    DIESEL_DENSITY_KG_PER_L,
    DIESEL_ENGINE_EFFICIENCY,
    DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG,
    DIESEL_TANK_L,
    MOTOR_EFFICIENCY,
    PUMP_FLOW_L_PER_MIN,
    SOC_MAX,
    SOC_MIN,
    TRANSMISSION_EFFICIENCY,
    VEHICLE_POWER_KW,
)

ArrayLike = npt.ArrayLike
FloatOrArray = float | np.ndarray

MJ_PER_KWH = 3.6
MIN_PER_H = 60.0


def _out(x: np.ndarray | float) -> FloatOrArray:
    arr = np.asarray(x, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


# --------------------------------------------------------------------------------------------------------------
# Vehicle power (Eq. 1)
# --------------------------------------------------------------------------------------------------------------


def rated_power_kw(
    vehicle_power_kw: ArrayLike = VEHICLE_POWER_KW, transmission_efficiency: float = TRANSMISSION_EFFICIENCY
) -> FloatOrArray:
    """Rated power P_R = P_V / η_transmission [kW] (L2020 Eq. 1, SPEC §7): 50 kW → 58.8 kW.

    (L2020 §2.3 prints 58.5 kW; 50 / 0.85 = 58.82 kW.)

    Parameters
    ----------
    vehicle_power_kw : P_V at the wheels [kW]
    transmission_efficiency : η_transmission [decimal]
    """
    return _out(np.asarray(vehicle_power_kw, dtype=float) / transmission_efficiency)


# --------------------------------------------------------------------------------------------------------------
# Battery-electric (Eq. 2)
# --------------------------------------------------------------------------------------------------------------


def battery_wheel_energy_kwh(
    rated_kwh: ArrayLike,
    soc_min: float = SOC_MIN,
    soc_max: float = SOC_MAX,
    battery_efficiency: float = BATTERY_EFFICIENCY,
    motor_efficiency: float = MOTOR_EFFICIENCY,
    transmission_efficiency: float = TRANSMISSION_EFFICIENCY,
) -> FloatOrArray:
    """Wheel energy of a full battery window, E_R (θ_max − θ_min) η_b η_m η_t [kWh] (L2020 Eq. 2, SPEC §7).

    50 kWh → 50 × 0.8 × 0.97 × 0.95 × 0.85 = 31.33 kWh.

    Parameters
    ----------
    rated_kwh : rated battery energy E_R [kWh]
    soc_min, soc_max : SoC window θ_min, θ_max [decimal]
    battery_efficiency, motor_efficiency, transmission_efficiency : η_b, η_m, η_t [decimal]
    """
    window_kwh = np.asarray(rated_kwh, dtype=float) * (soc_max - soc_min)
    return wheel_energy_from_battery_kwh(window_kwh, battery_efficiency, motor_efficiency, transmission_efficiency)


def battery_chain_efficiency(
    battery_efficiency: float = BATTERY_EFFICIENCY,
    motor_efficiency: float = MOTOR_EFFICIENCY,
    transmission_efficiency: float = TRANSMISSION_EFFICIENCY,
) -> float:
    """Battery energy to wheel energy, η_b η_m η_t [-] (L2020 Eq. 2, SPEC §7): 0.97 × 0.95 × 0.85 = 0.783.

    Parameters
    ----------
    battery_efficiency, motor_efficiency, transmission_efficiency : η_b, η_m, η_t [decimal]
    """
    return battery_efficiency * motor_efficiency * transmission_efficiency


def wheel_energy_from_battery_kwh(
    battery_kwh: ArrayLike,
    battery_efficiency: float = BATTERY_EFFICIENCY,
    motor_efficiency: float = MOTOR_EFFICIENCY,
    transmission_efficiency: float = TRANSMISSION_EFFICIENCY,
) -> FloatOrArray:
    """Wheel energy delivered by drawing ``battery_kwh`` (ΔSoC × E_R) from the battery [kWh] (SPEC §7).

    Parameters
    ----------
    battery_kwh : battery energy drawn, on the rated-energy scale [kWh]
    battery_efficiency, motor_efficiency, transmission_efficiency : η_b, η_m, η_t [decimal]
    """
    eta = battery_chain_efficiency(battery_efficiency, motor_efficiency, transmission_efficiency)
    return _out(np.asarray(battery_kwh, dtype=float) * eta)


def battery_energy_for_wheel_kwh(
    wheel_kwh: ArrayLike,
    battery_efficiency: float = BATTERY_EFFICIENCY,
    motor_efficiency: float = MOTOR_EFFICIENCY,
    transmission_efficiency: float = TRANSMISSION_EFFICIENCY,
) -> FloatOrArray:
    """Battery energy (ΔSoC × E_R) drawn to deliver ``wheel_kwh`` at the wheels [kWh] (SPEC §7).

    The inverse of :func:`wheel_energy_from_battery_kwh`: wheel / (η_b η_m η_t).

    Parameters
    ----------
    wheel_kwh : energy at the wheels [kWh]
    battery_efficiency, motor_efficiency, transmission_efficiency : η_b, η_m, η_t [decimal]
    """
    eta = battery_chain_efficiency(battery_efficiency, motor_efficiency, transmission_efficiency)
    return _out(np.asarray(wheel_kwh, dtype=float) / eta)


# --------------------------------------------------------------------------------------------------------------
# Diesel (L2020 §2.8)
# --------------------------------------------------------------------------------------------------------------


def diesel_energy_per_litre_kwh(
    density_kg_per_l: float = DIESEL_DENSITY_KG_PER_L,
    net_calorific_value_mj_per_kg: float = DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG,
) -> float:
    """Energy content of one litre of diesel, ρ H / 3.6 [kWh/L] (SPEC §7): 10.12 kWh/L.

    Parameters
    ----------
    density_kg_per_l : diesel density [kg/L]
    net_calorific_value_mj_per_kg : net calorific value H [MJ/kg]
    """
    return density_kg_per_l * net_calorific_value_mj_per_kg / MJ_PER_KWH


def diesel_chain_efficiency(
    engine_efficiency: float = DIESEL_ENGINE_EFFICIENCY,
    transmission_efficiency: float = TRANSMISSION_EFFICIENCY,
) -> float:
    """Fuel energy to wheel energy, η_engine η_transmission [-] (L2020 §2.8, SPEC §7): 0.30 × 0.85 = 0.255.

    Parameters
    ----------
    engine_efficiency : η_engine (constant) [decimal]
    transmission_efficiency : η_transmission [decimal]
    """
    return engine_efficiency * transmission_efficiency


def diesel_tank_energy_kwh(
    tank_l: ArrayLike = DIESEL_TANK_L,
    density_kg_per_l: float = DIESEL_DENSITY_KG_PER_L,
    net_calorific_value_mj_per_kg: float = DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG,
) -> FloatOrArray:
    """Energy in a diesel tank, E_R = V ρ H [kWh], all of it usable (L2020 §2.8, SPEC §7): 130 L → 1315 kWh.

    Parameters
    ----------
    tank_l : tank volume V [L]
    density_kg_per_l : diesel density ρ [kg/L]
    net_calorific_value_mj_per_kg : net calorific value H [MJ/kg]
    """
    return _out(np.asarray(tank_l, dtype=float) * diesel_energy_per_litre_kwh(density_kg_per_l,
                                                                             net_calorific_value_mj_per_kg))


def diesel_wheel_energy_kwh(
    tank_l: ArrayLike = DIESEL_TANK_L,
    density_kg_per_l: float = DIESEL_DENSITY_KG_PER_L,
    net_calorific_value_mj_per_kg: float = DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG,
    engine_efficiency: float = DIESEL_ENGINE_EFFICIENCY,
    transmission_efficiency: float = TRANSMISSION_EFFICIENCY,
) -> FloatOrArray:
    """Wheel energy of a full diesel tank, E_R η_engine η_transmission [kWh] (SPEC §7): 1315 → 335.4 kWh.

    Parameters
    ----------
    tank_l : diesel volume [L]
    density_kg_per_l : diesel density [kg/L]
    net_calorific_value_mj_per_kg : net calorific value [MJ/kg]
    engine_efficiency : η_engine (constant) [decimal]
    transmission_efficiency : η_transmission [decimal]
    """
    tank_kwh = np.asarray(diesel_tank_energy_kwh(tank_l, density_kg_per_l, net_calorific_value_mj_per_kg))
    return _out(tank_kwh * engine_efficiency * transmission_efficiency)


def diesel_litres_for_wheel_kwh(
    wheel_kwh: ArrayLike,
    density_kg_per_l: float = DIESEL_DENSITY_KG_PER_L,
    net_calorific_value_mj_per_kg: float = DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG,
    engine_efficiency: float = DIESEL_ENGINE_EFFICIENCY,
    transmission_efficiency: float = TRANSMISSION_EFFICIENCY,
) -> FloatOrArray:
    """Diesel burnt to deliver ``wheel_kwh`` at the wheels [L] (SPEC §7): wheel / (η_e η_t) / (ρ H / 3.6).

    Parameters
    ----------
    wheel_kwh : energy at the wheels [kWh]
    density_kg_per_l, net_calorific_value_mj_per_kg, engine_efficiency, transmission_efficiency :
        as :func:`diesel_wheel_energy_kwh`
    """
    per_litre_kwh = diesel_energy_per_litre_kwh(density_kg_per_l, net_calorific_value_mj_per_kg)
    chain = diesel_chain_efficiency(engine_efficiency, transmission_efficiency)
    return _out(np.asarray(wheel_kwh, dtype=float) / chain / per_litre_kwh)


def pump_power_kw(
    flow_l_per_min: ArrayLike = PUMP_FLOW_L_PER_MIN,
    density_kg_per_l: float = DIESEL_DENSITY_KG_PER_L,
    net_calorific_value_mj_per_kg: float = DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG,
) -> FloatOrArray:
    """Energy flow of a diesel pump [kW] (L2020 §2.8, SPEC §8): 50 L/min → 30.3 MW.

    Parameters
    ----------
    flow_l_per_min : pump flow [L/min]
    density_kg_per_l : diesel density [kg/L]
    net_calorific_value_mj_per_kg : net calorific value [MJ/kg]
    """
    litres_per_h = np.asarray(flow_l_per_min, dtype=float) * MIN_PER_H
    return _out(litres_per_h * diesel_energy_per_litre_kwh(density_kg_per_l, net_calorific_value_mj_per_kg))


def refuel_time_h(litres: ArrayLike, flow_l_per_min: float = PUMP_FLOW_L_PER_MIN) -> FloatOrArray:
    """Time to pump ``litres`` of diesel [h] (SPEC §8): 130 L at 50 L/min → 2.6 min.

    Parameters
    ----------
    litres : diesel to pump [L]
    flow_l_per_min : pump flow [L/min]
    """
    return _out(np.asarray(litres, dtype=float) / flow_l_per_min / MIN_PER_H)


# --------------------------------------------------------------------------------------------------------------
# Charging (Eq. 15) and the field run limit (Eq. 14)
# --------------------------------------------------------------------------------------------------------------


def charge_time_h(
    energy_into_battery_kwh: ArrayLike, charger_power_kw: ArrayLike, charger_efficiency: float = CHARGER_EFFICIENCY
) -> FloatOrArray:
    """Linear (CC/CV-approximated) charging time E / (P_C η_charger) [h] (L2020 Eq. 15, SPEC §8, §16).

    Parameters
    ----------
    energy_into_battery_kwh : battery energy to restore (ΔSoC × E_R) [kWh]
    charger_power_kw : charger power P_C [kW], > 0
    charger_efficiency : η_charger [decimal]
    """
    p = np.asarray(charger_power_kw, dtype=float)
    if np.any(p <= 0):
        raise PhysicsError(f"charger power {np.min(p)} kW: must be > 0")
    return _out(np.asarray(energy_into_battery_kwh, dtype=float) / (p * charger_efficiency))


def grid_energy_kwh(energy_into_battery_kwh: ArrayLike, charger_efficiency: float = CHARGER_EFFICIENCY) -> FloatOrArray:
    """Grid energy for a charge, energy into the battery / η_charger [kWh] (SPEC §8).

    Parameters
    ----------
    energy_into_battery_kwh : battery energy restored [kWh]
    charger_efficiency : η_charger [decimal]
    """
    return _out(np.asarray(energy_into_battery_kwh, dtype=float) / charger_efficiency)


def field_run_time_h(
    wheel_energy_now_kwh: ArrayLike, road_wheel_energy_one_way_kwh: ArrayLike, field_power_kw: ArrayLike
) -> FloatOrArray:
    """Longest field run on the energy left, max(0, (E_wheel,now − 2 E_road) / P_field) [h] (L2020 Eq. 14, SPEC §7).

    E_wheel,now is the wheel energy the store holds when the vehicle leaves the farm; both trips are reserved
    (the DES takes the minimum with the time to finish the field-task).

    Parameters
    ----------
    wheel_energy_now_kwh : wheel energy available on leaving the farm [kWh]
    road_wheel_energy_one_way_kwh : E_road(n), one-way trip wheel energy [kWh]
    field_power_kw : P_field [kW], > 0

    Raises
    ------
    PhysicsError
        when a field power is not positive.
    """
    if (isinstance(wheel_energy_now_kwh, float) and isinstance(road_wheel_energy_one_way_kwh, float)
            and isinstance(field_power_kw, float)):
        # scalars, as the DES asks once per field run: the same IEEE operations without numpy's ~100× call overhead
        if field_power_kw <= 0:
            raise PhysicsError(f"field power {field_power_kw} kW: must be > 0")
        spare_kwh = wheel_energy_now_kwh - 2.0 * road_wheel_energy_one_way_kwh
        # `<=` (not `>`) so that a NaN energy stays NaN, as np.maximum keeps it, instead of becoming a 0-h run
        return (0.0 if spare_kwh <= 0.0 else spare_kwh) / field_power_kw
    p = np.asarray(field_power_kw, dtype=float)
    if np.any(p <= 0):
        raise PhysicsError(f"field power {np.min(p)} kW: must be > 0")
    spare = np.asarray(wheel_energy_now_kwh, dtype=float) - 2.0 * np.asarray(road_wheel_energy_one_way_kwh,
                                                                             dtype=float)
    return _out(np.maximum(spare, 0.0) / p)
