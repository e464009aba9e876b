"""Field operations of a farm and a vehicle on the model floor (fleetsim.inputs.fieldwork, SPEC §5)."""

from __future__ import annotations

import numpy as np
import pytest

from fleetsim.config.load import load_farm, validate
from fleetsim.config.schema import VehicleSpec
from fleetsim.exceptions import ConfigError, PhysicsError
from fleetsim.inputs.fieldwork import draft_spread_factors, farm_implements, field_operations
from fleetsim.paths import FARMS_DIR
from fleetsim.physics.fieldwork import field_operation, soil_texture_factor
from fleetsim.refdata.implements import LAGNELOV_MODEL_IMPLEMENTS, load_implements
from fleetsim.refdata.physics_defaults import soil_texture_factors

FARM = load_farm(FARMS_DIR / "uppsala_200ha.yaml")
VEHICLE = validate(VehicleSpec, {}, "test")  # 50 kW, 3200 kg: the study's vehicle


def test_farm_implements_reads_the_named_set_once() -> None:
    implements = farm_implements(FARM)
    assert implements == load_implements(LAGNELOV_MODEL_IMPLEMENTS)
    assert farm_implements(FARM) is implements  # cached per file


def test_field_operations_match_the_physics_with_the_farm_constants() -> None:
    ops = field_operations(FARM, VEHICLE)
    assert sorted(ops) == sorted(FARM.operations())
    fc, road = FARM.field_constants, FARM.road
    for name, op in ops.items():
        want = field_operation(
            farm_implements(FARM)[name], vehicle_power_kw=50.0, mass_kg=3200.0, width_rule=FARM.width_rule,
            soil_factor=soil_texture_factor(FARM.soil, soil_texture_factors()), draft_correction=FARM.draft_correction,
            speed_kmh=fc.field_speed_kmh, field_efficiency=fc.field_efficiency, rolling_resistance=fc.rolling_resistance,
            bn=fc.motion_resistance_bn, slip=fc.slip, gradient_deg=fc.field_gradient_deg,
            drag_coefficient=road.drag_coefficient, frontal_area_m2=road.frontal_area_m2,
            air_density_kg_m3=road.air_density_kg_m3,
        )
        assert op == want
    # SPEC §5: a power-limited implement uses all of P_V
    assert ops["harrow"].field_power_kw == pytest.approx(50.0, rel=1e-9)
    assert field_operations(FARM, VEHICLE) is ops  # cached on the specs


def test_draft_factors_scale_the_implement_power() -> None:
    base = field_operations(FARM, VEHICLE)["plough"]
    heavy = field_operations(FARM, VEHICLE, {"plough": 1.2})["plough"]
    fixed = FARM.model_copy(update={"implements": "lagnelov2020_table_a2.csv", "width_rule": "fixed"})
    a, b = field_operations(fixed, VEHICLE)["roll"], field_operations(fixed, VEHICLE, {"roll": 0.5})["roll"]
    assert heavy.width_m < base.width_m  # power-limited: a heavier draft makes a narrower plough
    assert b.width_m == a.width_m and b.implement_power_kw == pytest.approx(0.5 * a.implement_power_kw, rel=1e-12)


def test_draft_spread_factors_lie_within_the_asae_range() -> None:
    rng = np.random.default_rng(5)
    implements = farm_implements(FARM)
    for _ in range(20):
        factors = draft_spread_factors(FARM, rng)
        assert sorted(factors) == sorted(FARM.operations())
        for op, f in factors.items():
            r = (implements[op].draft_range_pct or 0.0) / 100.0
            assert 1.0 - r <= f <= 1.0 + r
    a = draft_spread_factors(FARM, np.random.default_rng(9))
    assert a == draft_spread_factors(FARM, np.random.default_rng(9))


def test_missing_implement_names_the_farm_and_the_operation(tmp_path) -> None:
    path = tmp_path / "set.csv"
    path.write_text(LAGNELOV_MODEL_IMPLEMENTS.read_text(encoding="utf-8").replace("\nplough,", "\n#plough,", 1)
                    .replace("#plough", "ploughx"), encoding="utf-8")
    farm = FARM.model_copy(update={"implements": str(path)})
    with pytest.raises(ConfigError, match="no implement for operation 'plough'"):
        field_operations(farm, VEHICLE)


def test_a_vehicle_too_weak_for_a_fixed_width_is_a_physics_error() -> None:
    farm = FARM.model_copy(update={"implements": "lagnelov2020_table_a2.csv", "width_rule": "fixed"})
    weak = VEHICLE.model_copy(update={"power_kw": 30.0})
    with pytest.raises(PhysicsError, match="exceeds the vehicle power limit"):
        field_operations(farm, weak)
