"""The study's vehicle, road and field constants ``data/physics_defaults.yaml`` (SPEC §5–§8).

The file is the one source of the parameter set: the schema's defaults (:mod:`fleetsim.config.schema`) and the
keyword defaults of the physics functions (checked against it by the tests) come from it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

from fleetsim.exceptions import DataError
from fleetsim.paths import DATA_DIR

#: Default file of the vehicle, road and field constants (SPEC §5–§8).
PHYSICS_DEFAULTS_PATH: Path = DATA_DIR / "physics_defaults.yaml"


def load_physics_defaults(path: str | Path = PHYSICS_DEFAULTS_PATH) -> dict[str, Any]:
    """Read the vehicle, road and field constants (``data/physics_defaults.yaml``, SPEC §5–§8).

    Raises
    ------
    DataError
        when the file is not a mapping, or a constant is not a finite non-negative number.
    """
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise DataError(path, "file", str(path), f"cannot read the physics defaults: {exc}") from exc
    if not isinstance(data, dict):
        raise DataError(path, "top level", type(data).__name__, "must be a mapping of constant name → value")
    for key, value in data.items():
        values = value.items() if isinstance(value, dict) else [(None, value)]
        for sub, v in values:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                location = f"key '{key}'" + (f" → '{sub}'" if sub is not None else "")
                raise DataError(path, location, v, "must be a finite number ≥ 0")
    return data


@lru_cache(maxsize=1)
def soil_texture_factors() -> Mapping[str, float]:
    """The ASAE soil texture factors f_i of the bundled defaults, soil name → f_i [-] (SPEC §5), read once."""
    return MappingProxyType(dict(load_physics_defaults()["soil_texture_factor"]))


#: physics_defaults.yaml key → keyword of :func:`fleetsim.physics.fieldwork.field_operation`.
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
    """The keywords of :func:`~fleetsim.physics.fieldwork.field_operation` from the physics defaults
    (see :data:`FIELD_CONSTANT_KEYS`); the bundled file when ``defaults`` is None."""
    d = defaults if defaults is not None else load_physics_defaults()
    return {kw: float(d[key]) for key, kw in FIELD_CONSTANT_KEYS.items()}


def road_constants(defaults: Mapping[str, Any] | None = None) -> dict[str, float]:
    """Keywords of :func:`~fleetsim.physics.road.trip_wheel_energy_kwh` / :func:`~fleetsim.physics.road.road_trip`
    from the physics defaults (the bundled file when ``defaults`` is None).

    ``accel_time_min`` becomes ``accel_time_h``; ``road_gradient_deg`` must be 0 (the road model has none).
    """
    d = defaults if defaults is not None else load_physics_defaults()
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
