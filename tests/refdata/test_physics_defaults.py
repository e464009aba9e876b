"""The physics defaults by key (SPEC §5–§8), built from fleetsim.physics.constants, and their keyword tables."""

from __future__ import annotations

import inspect

import pytest

from fleetsim.paths import DATA_DIR
from fleetsim.physics import constants
from fleetsim.physics.fieldwork import field_operation
from fleetsim.physics.forces import no_task_force_n
from fleetsim.physics.road import road_trip, trip_time_h, trip_wheel_energy_kwh
from fleetsim.refdata.physics_defaults import (
    FIELD_CONSTANT_KEYS,
    field_constants,
    load_physics_defaults,
    road_constants,
    soil_texture_factors,
)

#: the keys whose values are whole numbers in the parameter set, ints as data/physics_defaults.yaml had them
INT_KEYS = {"mass_kg", "vehicle_power_kw", "frontal_area_m2", "field_speed_kmh", "motion_resistance_bn",
            "field_gradient_deg", "road_cruise_speed_kmh", "accel_time_min", "road_gradient_deg", "diesel_tank_l",
            "pump_flow_l_per_min"}


def test_every_key_is_its_constant() -> None:
    d = load_physics_defaults()
    assert len(d) == 30
    for key, value in d.items():
        constant = getattr(constants, key.upper())
        if key == "soil_texture_factor":
            assert value == dict(constant)
            continue
        assert value == constant and type(value) is type(constant), key
        assert type(value) is (int if key in INT_KEYS else float), key
    assert d["soil_texture_factor"] == {"clay_loam": 1.0, "loam": 0.85, "sandy_loam": 0.65}
    assert type(d["soil_texture_factor"]) is dict


def test_there_is_no_second_copy_in_a_file() -> None:
    assert not (DATA_DIR / "physics_defaults.yaml").exists()


def test_each_call_gives_a_new_dict() -> None:
    d = load_physics_defaults()
    d["mass_kg"] = 1
    d["soil_texture_factor"]["clay_loam"] = 2.0
    again = load_physics_defaults()
    assert again["mass_kg"] == constants.MASS_KG
    assert again["soil_texture_factor"]["clay_loam"] == constants.SOIL_TEXTURE_FACTOR_CLAY_LOAM


def test_keyword_tables_take_the_values() -> None:
    d = load_physics_defaults()
    assert field_constants(d) == {kw: float(d[key]) for key, kw in FIELD_CONSTANT_KEYS.items()}
    assert field_constants() == field_constants(d)
    assert road_constants()["accel_time_h"] == d["accel_time_min"] / 60.0 == constants.ACCEL_TIME_H
    assert road_constants(d) == road_constants()
    assert dict(soil_texture_factors()) == d["soil_texture_factor"]
    with pytest.raises(TypeError):
        soil_texture_factors()["clay_loam"] = 2.0  # type: ignore[index]  # shared: read-only


def test_keyword_tables_name_real_keywords_with_the_same_defaults() -> None:
    # the tables turn a defaults dict into keywords: each keyword exists and defaults to the same value
    field = inspect.signature(field_operation).parameters
    for keyword, value in field_constants().items():
        assert field[keyword].default == value, keyword
    no_task = inspect.signature(no_task_force_n).parameters
    keywords = [k for k, p in no_task.items() if p.default is not inspect.Parameter.empty]
    assert len(keywords) == 8
    for keyword in keywords:
        assert no_task[keyword].default == field_constants()[keyword], keyword
    for function in (trip_wheel_energy_kwh, road_trip):
        parameters = inspect.signature(function).parameters
        for keyword, value in road_constants().items():
            assert parameters[keyword].default == value, (function.__name__, keyword)
        assert parameters["mass_kg"].default == load_physics_defaults()["mass_kg"]
    assert inspect.signature(trip_time_h).parameters["cruise_speed_kmh"].default == constants.ROAD_CRUISE_SPEED_KMH
