"""DES scenarios on tiny farms whose event logs are worked out by hand (SimPy's testing style).

The physics (trip time and energy, field power, work rate) is tested in tests/physics against the papers; here
those values are taken from the same functions and the DES arithmetic — when each state starts and ends — is
composed by hand, step by step, in each test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetsim.physics.fieldwork import field_operation
from fleetsim.physics.road import road_trip
from fleetsim.paths import DATA_DIR
from fleetsim.refdata.implements import load_implements
from fleetsim.sim.scenario import run_scenario_year

from .conftest import CC, DIESEL, soil_from_mask, state_log, system, tiny_farm, with_

APPROX = dict(rel=1e-9, abs=1e-9)

HARROW = field_operation(load_implements(DATA_DIR / "implements" / "lagnelov_model.csv")["harrow"], vehicle_power_kw=50.0, mass_kg=3200.0)
TRIP_1KM = road_trip(1.0, 3200.0)
TAU = TRIP_1KM.time_h            # 0.045238 h one way
E_ROAD = TRIP_1KM.wheel_energy_kwh
R = HARROW.work_rate_ha_per_h    # 1.8557 ha/h at 50 kW
P = HARROW.field_power_kw        # 50 kW
CHAIN = 0.97 * 0.95 * 0.85       # battery × motor × transmission
WHEEL_FULL = 50 * 0.8 * CHAIN    # 31.33 kWh at the wheels from a full 50 kWh battery
RUN = (WHEEL_FULL - 2 * E_ROAD) / P  # L2020 Eq. 14 run limit
CHARGE_FULL = 40.0 / (50 * 0.95)     # 40 kWh back into the battery at 47.5 kW: 0.8421 h
SWAP = 10 / 60


def logs_equal(actual, expected):
    assert [s for s, _, _ in actual] == [s for s, _, _ in expected]
    for (s, a0, a1), (_, e0, e1) in zip(actual, expected):
        assert a0 == pytest.approx(e0, **APPROX), s
        assert a1 == pytest.approx(e1, **APPROX), s


def test_hand_values_are_the_studys():
    assert P == pytest.approx(50.0, rel=1e-9)
    assert WHEEL_FULL == pytest.approx(31.33, abs=0.005)
    assert 0 < RUN < 1


def test_cc_one_vehicle_one_short_run(always_workable, dry_season):
    """0.5 ha, one vehicle: out, work 0.5/R h, back, recharge what was used; T_D ends at completion."""
    area = 0.5
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    f = area / R
    used_battery = (2 * E_ROAD + P * f) / CHAIN
    c = used_battery / (50 * 0.95)
    logs_equal(state_log(res), [
        ("transport", 0, TAU),
        ("field_work", TAU, TAU + f),
        ("transport", TAU + f, 2 * TAU + f),
        ("charge", 2 * TAU + f, 2 * TAU + f + c),
    ])
    assert res.run["t_d_days"] == pytest.approx((TAU + f) / 24, **APPROX)
    assert res.run["t_spring_days"] == pytest.approx((TAU + f) / 24, **APPROX)
    assert res.run["grid_energy_kwh"] == pytest.approx(used_battery / 0.95, **APPROX)
    assert res.run["charges"] == 1 and res.run["complete"]
    assert res.tasks[0]["completed_h"] == pytest.approx(TAU + f, **APPROX)


def test_cc_energy_limited_runs(always_workable, dry_season):
    """1.5 runs' worth of area: a full run to the energy limit, a full recharge, then half a run."""
    area = 1.5 * R * RUN
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    t1 = 2 * TAU + RUN                      # back at the farm, battery at θ_min
    t2 = t1 + CHARGE_FULL                   # full again
    f2 = 0.5 * RUN
    c2 = (2 * E_ROAD + P * f2) / CHAIN / 47.5
    logs_equal(state_log(res), [
        ("transport", 0, TAU), ("field_work", TAU, TAU + RUN), ("transport", TAU + RUN, t1),
        ("charge", t1, t2),
        ("transport", t2, t2 + TAU), ("field_work", t2 + TAU, t2 + TAU + f2), ("transport", t2 + TAU + f2, t2 + 2 * TAU + f2),
        ("charge", t2 + 2 * TAU + f2, t2 + 2 * TAU + f2 + c2),
    ])
    assert res.run["t_d_days"] == pytest.approx((t2 + TAU + f2) / 24, **APPROX)


def test_two_vehicles_share_the_task_and_queue_for_one_charger(always_workable, dry_season):
    """Both work together (rates add), return together; vehicle 1 queues while vehicle 0 charges.

    Area: one joint full run (2 R RUN) plus R × CHARGE_FULL/2, which vehicle 0 finishes alone on its second run,
    before vehicle 1 is charged — so vehicle 1 is done after its charge, and vehicle 0, back before that, queues
    again behind vehicle 1.
    """
    extra = R * CHARGE_FULL / 2
    area = 2 * R * RUN + extra
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(with_(CC, **{"vehicles.count": 2})), dry_season, soil=always_workable)
    t1 = 2 * TAU + RUN
    t2 = t1 + CHARGE_FULL
    done = t2 + TAU + extra / R
    c_last = (2 * E_ROAD + P * extra / R) / CHAIN / 47.5
    logs_equal(state_log(res, 0), [
        ("transport", 0, TAU), ("field_work", TAU, TAU + RUN), ("transport", TAU + RUN, t1), ("charge", t1, t2),
        ("transport", t2, t2 + TAU), ("field_work", t2 + TAU, done), ("transport", done, done + TAU),
        ("charge_queue", done + TAU, t2 + CHARGE_FULL), ("charge", t2 + CHARGE_FULL, t2 + CHARGE_FULL + c_last),
    ])
    logs_equal(state_log(res, 1), [
        ("transport", 0, TAU), ("field_work", TAU, TAU + RUN), ("transport", TAU + RUN, t1),
        ("charge_queue", t1, t2), ("charge", t2, t2 + CHARGE_FULL),
        ("idle", t2 + CHARGE_FULL, t2 + CHARGE_FULL + c_last),
    ])
    assert res.run["t_d_days"] == pytest.approx(done / 24, **APPROX)
    assert res.run["queue_length_max"] == 1
    waits = [0.0, CHARGE_FULL, t2 + CHARGE_FULL - (done + TAU)]  # every charge, zero waits included
    assert res.run["queue_wait_h_mean"] == pytest.approx(np.mean(waits), **APPROX)


def test_bes_one_spare_battery(always_workable, dry_season):
    """Two vehicles, one full battery at the station, one charger: vehicle 0 swaps at once; vehicle 1 waits until
    vehicle 0's depleted battery is recharged, then swaps."""
    area = 2 * R * RUN + 0.01
    bes = {"name": "BES", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
           "energy_supply": {"kind": "battery_exchange", "chargers": 1, "charger_power_kw": 50, "spare_batteries": 1}}
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(bes), dry_season, soil=always_workable)
    t1 = 2 * TAU + RUN
    log0 = state_log(res, 0)
    log1 = state_log(res, 1)
    assert log0[3] == ("charge", pytest.approx(t1), pytest.approx(t1 + SWAP))
    assert log1[3] == ("charge_queue", pytest.approx(t1), pytest.approx(t1 + SWAP + CHARGE_FULL))
    assert log1[4] == ("charge", pytest.approx(t1 + SWAP + CHARGE_FULL), pytest.approx(t1 + 2 * SWAP + CHARGE_FULL))
    # vehicle 0 leaves with the spare and finishes the last 0.01 ha alone
    assert log0[4][0] == "transport" and log0[4][1] == pytest.approx(t1 + SWAP)
    assert res.run["swaps"] >= 3 and res.run["charges"] == 0


def test_bes_three_spare_batteries_swap_without_waiting(always_workable, dry_season):
    """Three full batteries at the station: both vehicles swap at once at t1. Both go out again for the last
    0.01 ha and come back together: one full battery is left, so vehicle 1 waits until the first depleted battery
    (on the charger since t1 + swap) is full."""
    area = 2 * R * RUN + 0.01
    bes = {"name": "BES", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
           "energy_supply": {"kind": "battery_exchange", "chargers": 1, "charger_power_kw": 50, "additional_batteries": 1}}
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(bes), dry_season, soil=always_workable)
    t1 = 2 * TAU + RUN
    for v in (0, 1):
        log = state_log(res, v)
        assert log[3] == ("charge", pytest.approx(t1), pytest.approx(t1 + SWAP))
    back = t1 + SWAP + 2 * TAU + (0.01 / (2 * R))
    log1 = state_log(res, 1)
    assert log1[7] == ("charge_queue", pytest.approx(back), pytest.approx(t1 + SWAP + CHARGE_FULL))
    assert state_log(res, 0)[7] == ("charge", pytest.approx(back), pytest.approx(back + SWAP))
    assert res.run["queue_length_max"] == 1


def test_diesel_one_run_and_refuel(always_workable, dry_season):
    area = 5.0
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(DIESEL), dry_season, soil=always_workable)
    f = area / R
    kwh_per_l = 0.845 * 43.1 / 3.6  # 10.117 kWh/L
    litres = (2 * E_ROAD + P * f) / (kwh_per_l * 0.30 * 0.85)
    logs_equal(state_log(res), [
        ("transport", 0, TAU), ("field_work", TAU, TAU + f), ("transport", TAU + f, 2 * TAU + f),
        ("charge", 2 * TAU + f, 2 * TAU + f + litres / 50 / 60),
    ])
    assert res.run["diesel_l"] == pytest.approx(litres, **APPROX)
    assert res.run["refuels"] == 1 and res.run["grid_energy_kwh"] == 0


def test_manned_diesel_works_at_most_ten_hours_a_day(always_workable, dry_season):
    """Manned 10 h: the window opens at 00:00 (workable), the second run is shortened so the vehicle is back and
    refuelled at 10:00, then it rests until midnight."""
    farm = tiny_farm(fields=((1, 60.0, 1.0),))
    manned = with_(DIESEL, schedule={"kind": "manned", "hours_per_day": 10})
    res = run_scenario_year(farm, system(manned), dry_season, soil=always_workable)
    log = state_log(res)
    work = {"transport", "field_work", "charge", "charge_queue"}
    per_day: dict[int, float] = {}
    for s, a, b in log:
        if s in work:
            day = math.floor(a / 24 + 1e-12)
            assert b <= day * 24 + 10 + 1e-9, (s, a, b)
            per_day[day] = per_day.get(day, 0.0) + b - a
    assert max(per_day.values()) <= 10 + 1e-9
    assert per_day[0] == pytest.approx(10.0, abs=1e-9)  # day 1 uses its whole window
    rest = [(a, b) for s, a, b in log if s == "rest"]
    assert rest[0] == (pytest.approx(10.0, abs=1e-9), pytest.approx(24.0, abs=1e-9))
    # first run is energy limited: (full tank at the wheels − 2 E_road) / P
    tank_wheel = 130 * 0.845 * 43.1 / 3.6 * 0.30 * 0.85
    assert log[1] == ("field_work", pytest.approx(TAU), pytest.approx(TAU + (tank_wheel - 2 * E_ROAD) / P))
    assert res.run["complete"] and res.run["rest_days"] > 0


def test_weather_wait_and_spring_opening(dry_season):
    """Spring opens at the first workable hour (5): the vehicle waits for the soil until then (``weather``: part of
    T_D); unworkable hours 6–8 make it wait at the farm after its first recharge, with one timeout to hour 8."""
    mask = np.ones(24 * 200, dtype=bool)
    mask[:5] = False
    mask[6:8] = False
    soil = soil_from_mask(mask)
    area = 1.5 * R * RUN
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=soil)
    log = state_log(res)
    t1 = 5 + 2 * TAU + RUN
    t2 = t1 + CHARGE_FULL  # 6.93 h: hour 6 is not workable
    assert 6 < t2 < 8
    assert log[0] == ("weather", 0.0, 5.0)
    assert log[4] == ("charge", pytest.approx(t1), pytest.approx(t2))
    assert log[5] == ("weather", pytest.approx(t2), pytest.approx(8.0))
    assert log[6][0] == "transport" and log[6][1] == pytest.approx(8.0)
    f2 = 0.5 * RUN
    assert res.run["first_workable_h"] == 5.0
    assert res.run["t_spring_days"] == pytest.approx((8 + TAU + f2 - 5) / 24, **APPROX)
    # T_D counts from the season start (SPEC §11, the authors' Days = (Clock − T_1 − T_2 − T_3)/24): the 5 h
    # before the first workable hour are in it; T_spring counts from that hour
    assert res.run["t_d_days"] == pytest.approx((8 + TAU + f2) / 24, **APPROX)


def test_idle_between_periods_is_not_active_time(always_workable, dry_season):
    """Spring (harrow) ends early; summer (spray) opens on 18 March (t = 48 h). T_D excludes the idle gap."""
    farm = tiny_farm(fields=((1, 0.5, 1.0),), slots=(("spring", "harrow"), ("summer", "spray")),
                     periods=(("spring", "first_workable"), ("summer", "03-18")))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    spray = res.tasks[1]
    spring_done = res.tasks[0]["completed_h"]
    assert spray["opened_h"] == 48.0
    assert res.run["t_d_days"] == pytest.approx((spring_done + spray["completed_h"] - 48.0) / 24, **APPROX)
    log = state_log(res)
    idle = [(a, b) for s, a, b in log if s == "idle"]
    assert idle and idle[0][1] == pytest.approx(48.0)


def test_unworkable_season_leaves_everything_unfinished(dry_season):
    soil = soil_from_mask(np.zeros(24 * 200, dtype=bool))
    farm = tiny_farm(fields=((1, 3.0, 1.0), (2, 4.0, 2.0)))
    res = run_scenario_year(farm, system(CC), dry_season, soil=soil)
    assert not res.run["complete"]
    assert res.run["unfinished_ha"] == pytest.approx(7.0)
    assert math.isinf(res.run["first_workable_h"])
    assert res.run["weather_days"] == pytest.approx(24 * 200 / 24)  # all of it waiting for workable soil
    assert res.run["idle_days"] == 0.0


def test_field_out_of_reach_is_an_error(always_workable, dry_season):
    from fleetsim.exceptions import PhysicsError

    farm = tiny_farm(fields=((1, 3.0, 40.0),))
    small = with_(CC, **{"vehicles.battery.rated_kwh": 10})
    with pytest.raises(PhysicsError, match="cannot work field 1"):
        run_scenario_year(farm, system(small), dry_season, soil=always_workable)


def test_unworkable_season_counts_the_whole_season_in_t_d(dry_season):
    """T_D counts from the season start (SPEC §11): a season whose soil never dries is all waiting."""
    soil = soil_from_mask(np.zeros(24 * 200, dtype=bool))
    res = run_scenario_year(tiny_farm(fields=((1, 3.0, 1.0),)), system(CC), dry_season, soil=soil)
    assert res.run["t_d_days"] == pytest.approx(200.0)
    assert math.isnan(res.run["t_spring_days"])


def test_hours_per_ha_divides_by_the_farm_area(always_workable, dry_season):
    """Two operations on one 1-ha field: 2 ha of field-tasks on a 1-ha farm. hours_per_ha is the field work and
    transport hours of all vehicles / the farm's area (SPEC §11), not / the task areas."""
    farm = tiny_farm(fields=((1, 1.0, 1.0),), slots=(("spring", "harrow"), ("spring", "spray")))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    spray = field_operation(load_implements(DATA_DIR / "implements" / "lagnelov_model.csv")["spray"], vehicle_power_kw=50.0, mass_kg=3200.0)
    field_h = 1.0 / R + 1.0 / spray.work_rate_ha_per_h  # each task in one run, ended by its completion
    assert 1.0 / R < RUN
    transport_h = 4 * TAU
    assert res.run["hours_per_ha"] == pytest.approx((field_h + transport_h) / 1.0, **APPROX)
