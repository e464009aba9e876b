"""Supply mobile_exchange (issue 12, policy 4): a service vehicle brings charged batteries to the field.

Hand-worked case: one tractor, one 30-ha field 2 km away, always workable, one 50-kW charger at the farm's
station, one spare battery, a service vehicle at 40 km/h (0.05 h each way) and 10-min swaps. The tractor leaves
the farm with a full battery and works until only the trip home is left (L2020 Eq. 14 with both trips, then with
the trip home only); the service vehicle leaves so as to arrive when it stops, swaps, drives the depleted battery
home, where it charges (Eq. 15); the next sortie waits for that charge.
"""

from __future__ import annotations

import pytest

from fleetsim.config.load import validate
from fleetsim.config.schema import SystemSpec
from fleetsim.exceptions import ConfigError
from fleetsim.inputs.road import road_trips
from fleetsim.physics.energy import battery_chain_efficiency
from fleetsim.sim.scenario import run_scenario_year

from .conftest import (
    CC,
    base_case_with,
    refused_before_it_runs,
    state_log,
    system,
    tiny_farm,
    with_,
)

FIELDS = ((1, 30.0, 2.0),)
MOBILE = {"kind": "mobile_exchange", "chargers": 1, "charger_power_kw": 50, "spare_batteries": 1,
          "swap_time_min": 10, "service_speed_kmh": 40, "service_kwh_per_km": 0.5}
CHAIN = battery_chain_efficiency(0.97, 0.95, 0.85)
USABLE_KWH = 50 * (1.0 - 0.2)
SWAP_H = 10 / 60
DRIVE_H = 2.0 / 40


def _run(sysd, soil, season):
    return run_scenario_year(tiny_farm(fields=FIELDS), system(sysd), season, soil=soil)


def _mobile(**changes):
    return with_(CC, energy_supply={**MOBILE, **changes})


def test_the_service_vehicle_meets_the_tractor_in_the_field(always_workable, dry_season):
    sysd = _mobile()
    result = _run(sysd, always_workable, dry_season)
    assert result.run["complete"]
    farm = tiny_farm(fields=FIELDS)
    trip = road_trips(farm, system(sysd).vehicles)[1]
    power_kw = result.tasks[0].field_power_kw
    wheel_kwh = USABLE_KWH * CHAIN
    run1_h = (wheel_kwh - 2 * trip.wheel_energy_kwh) / power_kw
    run2_h = (wheel_kwh - trip.wheel_energy_kwh) / power_kw
    stop1 = trip.time_h + run1_h
    stop2 = stop1 + SWAP_H + run2_h
    # the depleted battery (the trip home left in it) charges from the service vehicle's return
    need_kwh = USABLE_KWH - trip.wheel_energy_kwh / CHAIN
    charged = stop1 + SWAP_H + DRIVE_H + need_kwh / (50 * 0.95)
    tractor = state_log(result, 0)
    expected = [
        ("transport", 0.0, trip.time_h), ("field_work", trip.time_h, stop1), ("charge", stop1, stop1 + SWAP_H),
        ("field_work", stop1 + SWAP_H, stop2), ("charge_queue", stop2, charged + DRIVE_H),
        ("charge", charged + DRIVE_H, charged + DRIVE_H + SWAP_H),
    ]
    for (state, a, b), (want, wa, wb) in zip(tractor, expected, strict=False):
        assert state == want and a == pytest.approx(wa, abs=1e-9) and b == pytest.approx(wb, abs=1e-9)
    service = state_log(result, -1)
    # idle until it leaves to arrive when the tractor stops; home, idle until it would leave for the next stop,
    # then it waits at the station for the charge to end
    assert [s for s, _, _ in service[:8]] == ["idle", "transport", "charge", "transport", "idle", "charge_queue",
                                              "transport", "charge"]
    assert service[1][1] == pytest.approx(stop1 - DRIVE_H)
    assert service[5][1] == pytest.approx(stop2 - DRIVE_H) and service[5][2] == pytest.approx(charged)
    # the tractor drives the road twice in the season: out at the start, home at the end
    tractor_row = next(v for v in result.vehicles if v.vehicle == 0)
    assert tractor_row.transport_h == pytest.approx(2 * trip.time_h)
    assert tractor_row.wheel_road_kwh == pytest.approx(2 * trip.wheel_energy_kwh)
    # the service vehicle's energy: 0.5 kWh per km driven, 4 km per sortie
    service_row = next(v for v in result.vehicles if v.vehicle == -1)
    sorties = sum(1 for s, _, _ in service if s == "transport") / 2
    assert service_row.battery_drawn_kwh == pytest.approx(sorties * 4 * 0.5)
    assert service_row.field_area_ha == 0.0 and service_row.runs == 0
    # the run's time split is the fleet's (the service vehicle is a row of its own, not in the means)
    assert result.run["transport_days"] == pytest.approx(2 * trip.time_h / 24)


def test_without_a_charger_bottleneck_it_saves_the_road_time_per_battery(always_workable, dry_season):
    hardware = {"chargers": 2, "charger_power_kw": 50, "swap_time_min": 10}
    bes = _run(with_(CC, **{"vehicles.count": 2, "energy_supply": {"kind": "battery_exchange", "spare_batteries": 4,
                                                                    **hardware}}), always_workable, dry_season)
    mobile = _run(with_(CC, **{"vehicles.count": 2, "energy_supply": {**MOBILE, "spare_batteries": 4, **hardware}}),
                  always_workable, dry_season)
    assert bes.run["complete"] and mobile.run["complete"]
    assert mobile.run["transport_days"] < 0.2 * bes.run["transport_days"]
    assert mobile.run["t_d_days"] < bes.run["t_d_days"]
    assert sum(v.field_area_ha for v in mobile.vehicles) == pytest.approx(30.0)


def test_a_diesel_service_vehicle_burns_diesel_not_grid_energy(always_workable, dry_season):
    electric = _run(_mobile(), always_workable, dry_season)
    diesel = _run(_mobile(service_powertrain="diesel", service_l_per_km=0.2), always_workable, dry_season)
    service = next(v for v in diesel.vehicles if v.vehicle == -1)
    assert service.battery_drawn_kwh == 0.0 and service.diesel_l > 0
    assert diesel.run["diesel_l"] == pytest.approx(service.diesel_l)
    km = service.diesel_l / 0.2
    assert electric.run["grid_energy_kwh"] - diesel.run["grid_energy_kwh"] == pytest.approx(km * 0.5 / 0.95)


def test_the_supply_is_validated_with_the_fleet_it_serves():
    assert validate(SystemSpec, _mobile(), "fleet.yaml").energy_supply.service_vehicles == 1
    bad = [
        (with_(CC, energy_supply=MOBILE, schedule={"kind": "manned"}), "field 'schedule.kind' = 'manned'"),
        (with_(CC, energy_supply=MOBILE, charging={"kind": "opportunistic"}), "field 'charging.kind' = 'opportunistic'"),
        ({"name": "D", "vehicles": {"count": 1, "powertrain": "diesel"}, "energy_supply": MOBILE}, "battery_electric"),
        (_mobile(batteries_carried=0), "'energy_supply.batteries_carried' = 0"),
        (_mobile(spare_batteries=0), "spare_batteries"),
        (_mobile(service_powertrain="hydrogen"), "service_powertrain"),
    ]
    for data, needle in bad:
        with pytest.raises(ConfigError) as err:
            validate(SystemSpec, data, "fleet.yaml")
        assert needle in str(err.value), str(err.value)


def test_an_experiment_with_mobile_exchange_under_carry_over_is_refused_before_it_runs(tmp_path):
    path = base_case_with(tmp_path, "energy_supply: {kind: conductive, chargers: 1, charger_power_kw: 50}",
                          "energy_supply: {kind: mobile_exchange, chargers: 1, charger_power_kw: 50, spare_batteries: 1}")
    message = refused_before_it_runs(path, tmp_path)
    assert "systems[CC].energy_supply.kind" in message and "until_complete" in message
