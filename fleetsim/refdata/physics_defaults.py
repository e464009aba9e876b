"""The study's vehicle, road and field constants as one dict of named values (SPEC §5–§8).

The values live once, in :mod:`fleetsim.physics.constants` (each with its unit and its source). This module gives
them under the keys the schema (:mod:`fleetsim.config.schema`), the report and the model floor have always used
(``mass_kg``, ``rolling_resistance_field``, …; units in the key names), and as the keywords of
:func:`~fleetsim.physics.fieldwork.field_operation` and :func:`~fleetsim.physics.road.road_trip`. There is no
file to read: ``data/physics_defaults.yaml`` was a second copy of the same numbers and is gone.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from types import MappingProxyType
from typing import Any

from fleetsim.physics import constants as c

#: key → constant, in the order of the parameter set (vehicle, field, road, battery, charging, diesel).
_PHYSICS_DEFAULTS: Mapping[str, Any] = MappingProxyType({
    # vehicle (SPEC §5, §7)
    "mass_kg": c.MASS_KG,
    "g_m_s2": c.G_M_S2,
    "vehicle_power_kw": c.VEHICLE_POWER_KW,
    "transmission_efficiency": c.TRANSMISSION_EFFICIENCY,
    "drag_coefficient": c.DRAG_COEFFICIENT,
    "frontal_area_m2": c.FRONTAL_AREA_M2,
    "air_density_kg_m3": c.AIR_DENSITY_KG_M3,
    # field work (SPEC §5, L2020 Eq. 9–13)
    "field_speed_kmh": c.FIELD_SPEED_KMH,
    "field_efficiency": c.FIELD_EFFICIENCY,
    "rolling_resistance_field": c.ROLLING_RESISTANCE_FIELD,
    "motion_resistance_bn": c.MOTION_RESISTANCE_BN,
    "slip": c.SLIP,
    "field_gradient_deg": c.FIELD_GRADIENT_DEG,
    "tool_spacing_m": c.TOOL_SPACING_M,
    "draft_correction": c.DRAFT_CORRECTION,
    "soil_texture_factor": c.SOIL_TEXTURE_FACTOR,
    # road transport (SPEC §6, L2020 Eq. 4–8)
    "road_cruise_speed_kmh": c.ROAD_CRUISE_SPEED_KMH,
    "accel_time_min": c.ACCEL_TIME_MIN,
    "rolling_resistance_road": c.ROLLING_RESISTANCE_ROAD,
    "road_gradient_deg": c.ROAD_GRADIENT_DEG,
    # battery-electric store (SPEC §7, L2020 Eq. 2)
    "soc_min": c.SOC_MIN,
    "soc_max": c.SOC_MAX,
    "battery_efficiency": c.BATTERY_EFFICIENCY,
    "motor_efficiency": c.MOTOR_EFFICIENCY,
    # conductive charging (SPEC §8, L2020 Eq. 15)
    "charger_efficiency": c.CHARGER_EFFICIENCY,
    # diesel store and pump (SPEC §7–§8, L2020 §2.8)
    "diesel_tank_l": c.DIESEL_TANK_L,
    "diesel_density_kg_per_l": c.DIESEL_DENSITY_KG_PER_L,
    "diesel_net_calorific_value_mj_per_kg": c.DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG,
    "diesel_engine_efficiency": c.DIESEL_ENGINE_EFFICIENCY,
    "pump_flow_l_per_min": c.PUMP_FLOW_L_PER_MIN,
})


def load_physics_defaults() -> dict[str, Any]:
    """The vehicle, road and field constants by key (SPEC §5–§8), from :mod:`fleetsim.physics.constants`.

    A new dict at every call (callers may change their copy); ``soil_texture_factor`` is a plain dict of soil
    name → f_i. Whole numbers are ints (``mass_kg`` 3200), the rest floats, as in the parameter set.
    """
    d = dict(_PHYSICS_DEFAULTS)
    d["soil_texture_factor"] = dict(c.SOIL_TEXTURE_FACTOR)
    return d


@lru_cache(maxsize=1)
def soil_texture_factors() -> Mapping[str, float]:
    """The ASAE soil texture factors f_i of the study, soil name → f_i [-] (SPEC §5), read-only."""
    return MappingProxyType(dict(c.SOIL_TEXTURE_FACTOR))


#: physics-defaults key → keyword of :func:`fleetsim.physics.fieldwork.field_operation`.
FIELD_CONSTANT_KEYS: dict[str, str] = {
    "field_speed_kmh": "speed_kmh",
    "field_efficiency": "field_efficiency",
    "rolling_resistance_field": "rolling_resistance",
    "motion_resistance_bn": "bn",
    "slip": "slip",
    "field_gradient_deg": "gradient_deg",
    "drag_coefficient": "drag_coefficient",
    "frontal_area_m2": "frontal_area_m2",
    "air_density_kg_m3": "air_density_kg_m3",
    "g_m_s2": "g_m_s2",
}


def field_constants(defaults: Mapping[str, Any] | None = None) -> dict[str, float]:
    """The keywords of :func:`~fleetsim.physics.fieldwork.field_operation` from a physics-defaults dict
    (see :data:`FIELD_CONSTANT_KEYS`); the study's when ``defaults`` is None."""
    d = defaults if defaults is not None else _PHYSICS_DEFAULTS
    return {kw: float(d[key]) for key, kw in FIELD_CONSTANT_KEYS.items()}


def road_constants(defaults: Mapping[str, Any] | None = None) -> dict[str, float]:
    """Keywords of :func:`~fleetsim.physics.road.trip_wheel_energy_kwh` / :func:`~fleetsim.physics.road.road_trip`
    from a physics-defaults dict (the study's when ``defaults`` is None).

    ``accel_time_min`` becomes ``accel_time_h``; ``road_gradient_deg`` must be 0 (the road model has none).
    """
    d = defaults if defaults is not None else _PHYSICS_DEFAULTS
    if float(d.get("road_gradient_deg", 0.0)) != 0.0:
        raise ValueError("road_gradient_deg: the road model has no gradient; only 0 is supported")
    return {
        "cruise_speed_kmh": float(d["road_cruise_speed_kmh"]),
        "accel_time_h": float(d["accel_time_min"]) / 60.0,
        "rolling_resistance": float(d["rolling_resistance_road"]),
        "drag_coefficient": float(d["drag_coefficient"]),
        "frontal_area_m2": float(d["frontal_area_m2"]),
        "air_density_kg_m3": float(d["air_density_kg_m3"]),
        "g_m_s2": float(d["g_m_s2"]),
    }
