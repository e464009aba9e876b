"""Road trips of a farm on the model floor (fleetsim.inputs.road, SPEC §6)."""

from __future__ import annotations

import pytest

from fleetsim.config.load import load_farm, validate
from fleetsim.config.schema import VehicleSpec
from fleetsim.inputs.road import road_trips
from fleetsim.paths import FARMS_DIR
from fleetsim.physics.road import authors_road_speed_kmh, constant_speed_trip, road_trip

FARM = load_farm(FARMS_DIR / "uppsala_200ha.yaml")
VEHICLE = validate(VehicleSpec, {}, "test")


def test_one_trip_per_field_with_the_farm_road() -> None:
    trips = road_trips(FARM, VEHICLE)
    assert sorted(trips) == sorted(f.n for f in FARM.fields)
    r = FARM.road
    for f in FARM.fields:
        assert trips[f.n] == road_trip(
            f.distance_km, 3200.0, cruise_speed_kmh=r.cruise_speed_kmh, accel_time_h=r.accel_time_min / 60.0,
            rolling_resistance=r.rolling_resistance, drag_coefficient=r.drag_coefficient,
            frontal_area_m2=r.frontal_area_m2, air_density_kg_m3=r.air_density_kg_m3,
        )
    assert road_trips(FARM, VEHICLE) is trips  # cached on the specs


def test_constant_speed_trips_for_the_authors_road_speed() -> None:
    speed = authors_road_speed_kmh()
    trips = road_trips(FARM, VEHICLE, constant_speed_kmh=speed)
    f = FARM.fields[0]
    assert trips[f.n] == constant_speed_trip(f.distance_km, 3200.0, speed_kmh=speed)
    assert trips[f.n].time_h == pytest.approx(f.distance_km / 17.4, rel=1e-6)
    assert trips[f.n] != road_trips(FARM, VEHICLE)[f.n]
