"""Every operation of a farm matched to a vehicle (SPEC §5): implement width, field power and work rate."""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache

import numpy as np

from fleetsim.config.schema import FarmSpec, VehicleSpec
from fleetsim.exceptions import ConfigError
from fleetsim.physics.fieldwork import FieldOperation, ImplementSpec, field_operation, soil_texture_factor
from fleetsim.refdata.implements import implements_file, load_implements
from fleetsim.refdata.physics_defaults import soil_texture_factors

_OPS_CACHE: dict[tuple, dict[str, FieldOperation]] = {}
_OPS_CACHE_MAX = 4096


def farm_implements(farm: FarmSpec) -> dict[str, ImplementSpec]:
    """The farm's implement set, operation → implement (``farm.implements``, read once per file and process).

    The mapping is shared between callers: do not modify it.
    """
    return _implements(str(implements_file(farm.implements)))


@lru_cache(maxsize=64)
def _implements(path: str) -> dict[str, ImplementSpec]:
    return load_implements(path)


def field_operations(
    farm: FarmSpec, vehicle: VehicleSpec, draft_factors: Mapping[str, float] | None = None
) -> dict[str, FieldOperation]:
    """Every operation of the farm matched to the vehicle (SPEC §5); cached on the specs' JSON.

    ``draft_factors`` multiplies each operation's implement draft on top of the farm's ``draft_correction`` (the
    Monte Carlo draft spread of SPEC §5: one factor per operation and scenario-year).

    Raises
    ------
    ConfigError : the implement set has no implement for one of the farm's operations.
    PhysicsError : an implement cannot be matched to the vehicle (a ``fixed`` width needing more than P_V).
    """
    factors = tuple(sorted((draft_factors or {}).items()))
    key = (farm.model_dump_json(), vehicle.power_kw, vehicle.mass_kg, factors)
    if key not in _OPS_CACHE:
        if len(_OPS_CACHE) > _OPS_CACHE_MAX:
            _OPS_CACHE.clear()
        _OPS_CACHE[key] = _field_operations(farm, vehicle, dict(factors))
    return _OPS_CACHE[key]


def draft_spread_factors(farm: FarmSpec, rng: np.random.Generator) -> dict[str, float]:
    """One draft factor per operation, uniform within the implement's ASAE range ±r % (SPEC §5)."""
    implements = farm_implements(farm)
    return {op: float(1.0 + rng.uniform(-1.0, 1.0) * (implements[op].draft_range_pct or 0.0) / 100.0)
            for op in sorted(farm.operations())}


def _field_operations(farm: FarmSpec, vehicle: VehicleSpec, draft_factors: dict[str, float]) -> dict[str, FieldOperation]:
    implements = farm_implements(farm)
    field, road = farm.field_constants, farm.road
    out: dict[str, FieldOperation] = {}
    for op in sorted(farm.operations()):
        if op not in implements:
            raise ConfigError(farm.name, "implements", farm.implements, f"has no implement for operation {op!r} (has {sorted(implements)})")
        out[op] = field_operation(
            implements[op],
            vehicle_power_kw=vehicle.power_kw,
            mass_kg=vehicle.mass_kg,
            width_rule=farm.width_rule,
            soil_factor=soil_texture_factor(farm.soil, soil_texture_factors()),
            draft_correction=farm.draft_correction * draft_factors.get(op, 1.0),
            speed_kmh=field.field_speed_kmh,
            field_efficiency=field.field_efficiency,
            rolling_resistance=field.rolling_resistance,
            bn=field.motion_resistance_bn,
            slip=field.slip,
            gradient_deg=field.field_gradient_deg,
            drag_coefficient=road.drag_coefficient,
            frontal_area_m2=road.frontal_area_m2,
            air_density_kg_m3=road.air_density_kg_m3,
        )
    return out
