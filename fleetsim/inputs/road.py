"""The one-way road trip from the farm to every field (SPEC §6)."""

from __future__ import annotations

from fleetsim.config.schema import FarmSpec, VehicleSpec
from fleetsim.physics.road import RoadTrip, constant_speed_trip, road_trip

_TRIPS_CACHE: dict[tuple, dict[int, RoadTrip]] = {}


def road_trips(farm: FarmSpec, vehicle: VehicleSpec, constant_speed_kmh: float | None = None) -> dict[int, RoadTrip]:
    """The one-way trip to every field, field number → trip (SPEC §6); cached on the specs' JSON.

    ``constant_speed_kmh``: trips at that constant speed instead of the cruise profile (model option
    ``road_speed: authors_constant``, :func:`fleetsim.physics.road.constant_speed_trip`).
    """
    key = (farm.road.model_dump_json(), tuple((f.n, f.distance_km) for f in farm.fields), vehicle.mass_kg,
           constant_speed_kmh)
    if key not in _TRIPS_CACHE:
        _TRIPS_CACHE[key] = _road_trips(farm, vehicle, constant_speed_kmh)
    return _TRIPS_CACHE[key]


def _road_trips(farm: FarmSpec, vehicle: VehicleSpec, constant_speed_kmh: float | None) -> dict[int, RoadTrip]:
    r = farm.road
    if constant_speed_kmh is not None:
        return {
            f.n: constant_speed_trip(
                f.distance_km,
                vehicle.mass_kg,
                speed_kmh=constant_speed_kmh,
                rolling_resistance=r.rolling_resistance,
                drag_coefficient=r.drag_coefficient,
                frontal_area_m2=r.frontal_area_m2,
                air_density_kg_m3=r.air_density_kg_m3,
            )
            for f in farm.fields
        }
    return {
        f.n: road_trip(
            f.distance_km,
            vehicle.mass_kg,
            cruise_speed_kmh=r.cruise_speed_kmh,
            accel_time_h=r.accel_time_min / 60.0,
            rolling_resistance=r.rolling_resistance,
            drag_coefficient=r.drag_coefficient,
            frontal_area_m2=r.frontal_area_m2,
            air_density_kg_m3=r.air_density_kg_m3,
        )
        for f in farm.fields
    }
