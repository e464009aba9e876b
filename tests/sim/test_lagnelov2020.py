"""The mechanisms of the authors' model (model profile ``lagnelov2020``, SPEC §16), each alone on a tiny farm whose
event log is worked out by hand (SimPy's testing style; the physics values come from the tested functions).

Every test switches one option from the ``physical`` profile, so the log differs from the physical one only by
that mechanism.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetsim.config.model import PROFILES, ModelOptions, apply_model, authors_constants
from fleetsim.paths import DATA_DIR
from fleetsim.physics.fieldwork import field_operation
from fleetsim.physics.road import authors_road_speed_kmh, constant_speed_trip, road_trip
from fleetsim.refdata.implements import load_implements
from fleetsim.sim.scenario import run_scenario_year, task_definitions

from .conftest import CC, DIESEL, soil_from_mask, state_log, system, tiny_farm, with_
from .test_scenarios import APPROX, CHAIN, CHARGE_FULL, E_ROAD, P, R, RUN, SWAP, TAU, WHEEL_FULL, logs_equal

IMPLEMENTS = load_implements(DATA_DIR / "implements" / "lagnelov_model.csv")
ROLL = field_operation(IMPLEMENTS["roll"], vehicle_power_kw=50.0, mass_kg=3200.0)
A_STORE = WHEEL_FULL / P * R  # one vehicle's harrow area per full battery (no road energy) [ha]


def opts(**changes) -> ModelOptions:
    """The physical profile with some options switched."""
    return PROFILES["physical"].model_copy(update=changes)


def test_road_speed_authors_constant(always_workable, dry_season):
    """system_1727: v settles at 2 × 0.29 / (1/30) = 17.4 km/h; a trip is D / v at constant force."""
    v = authors_road_speed_kmh()
    assert v == pytest.approx(17.4, rel=1e-6)
    trip = constant_speed_trip(1.0, 3200.0, speed_kmh=v)
    force = 0.1 * 3200 * 9.81 + 0.5 * 1.225 * 0.9 * 2.0 * (v / 3.6) ** 2
    assert trip.time_h == pytest.approx(1.0 / v, rel=1e-12)
    assert trip.wheel_energy_kwh == pytest.approx(force * 1000 / 3.6e6, rel=1e-12)
    farm = tiny_farm(fields=((1, 0.5, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable, model=opts(road_speed="authors_constant"))
    tau, f = trip.time_h, 0.5 / R
    c = (2 * trip.wheel_energy_kwh + P * f) / CHAIN / 47.5
    logs_equal(state_log(res), [("transport", 0, tau), ("field_work", tau, tau + f), ("transport", tau + f, 2 * tau + f),
                                ("charge", 2 * tau + f, 2 * tau + f + c)])


def test_full_window_recharge(always_workable, dry_season):
    """system_3990: a charge always takes E_R (θ_max − θ_min) / (P_C η) = 40 / 47.5 h, though half a run was used;
    the energy put back (and the grid energy) is what was used."""
    farm = tiny_farm(fields=((1, 0.5, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable, model=opts(recharge="full_window"))
    f = 0.5 / R
    t = 2 * TAU + f
    logs_equal(state_log(res), [("transport", 0, TAU), ("field_work", TAU, TAU + f), ("transport", TAU + f, t),
                                ("charge", t, t + CHARGE_FULL)])
    assert res.run["grid_energy_kwh"] == pytest.approx((2 * E_ROAD + P * f) / CHAIN / 0.95, **APPROX)


def test_full_window_refuel(always_workable, dry_season):
    """The diesel tank too: 130 L at 50 L/min is 2.6 min whatever the vehicle used."""
    farm = tiny_farm(fields=((1, 0.5, 1.0),))
    res = run_scenario_year(farm, system(DIESEL), dry_season, soil=always_workable, model=opts(recharge="full_window"))
    log = state_log(res)
    assert log[-1][0] == "charge" and log[-1][2] - log[-1][1] == pytest.approx(130 / 50 / 60, **APPROX)


def test_eq2_battery_run_and_eq16_grid_energy(always_workable, dry_season):
    """L2020 Eq. 2 and 14: the run draws on E_B = 50 × 0.97 × 0.8 = 38.8 kWh at the wheels; the grid energy is the
    authors' energy block: wheel energy / (η_m η_t η_b η_c)."""
    wheel_full = 50 * 0.8 * 0.97
    assert wheel_full == pytest.approx(38.8)
    run = (wheel_full - 2 * E_ROAD) / P
    area = 1.5 * R * run
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable, model=opts(battery_run="eq2_window"))
    log = state_log(res)
    assert log[1] == ("field_work", pytest.approx(TAU), pytest.approx(TAU + run))
    assert log[3] == ("charge", pytest.approx(2 * TAU + run), pytest.approx(2 * TAU + run + 40 / 47.5))
    wheel = res.run["wheel_energy_kwh"]
    assert res.run["grid_energy_kwh"] == pytest.approx(wheel / (0.95 * 0.85 * 0.97 * 0.95), rel=1e-9)


def test_counter_holds_an_autonomous_vehicle_one_hour_in_25(dry_season):
    """system_6170: the gate is closed while the counter (t mod 25) is 24. Spring's soil is workable from hour 24:
    the vehicle waits for the soil until then, rests one hour, and leaves at 25."""
    mask = np.ones(24 * 200, dtype=bool)
    mask[:24] = False
    farm = tiny_farm(fields=((1, 0.5, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=soil_from_mask(mask), model=opts(working_day="counter_25h"))
    log = state_log(res)
    assert log[0] == ("weather", 0.0, 24.0)
    assert log[1] == ("rest", 24.0, 25.0)
    assert log[2] == ("transport", 25.0, pytest.approx(25 + TAU))


def test_counter_manned_window_gates_departures_not_runs(always_workable, dry_season):
    """Manned 10 h under the counter: leave only while t mod 25 < 10; a run started inside the window goes on past
    it (runs are capped at 10 h, a full tank's run is 6.7 h); back at the farm after hour 10, the vehicle rests until
    the next cycle at 25."""
    tank_wheel = 130 * 0.845 * 43.1 / 3.6 * 0.30 * 0.85
    run = (tank_wheel - 2 * E_ROAD) / P
    refuel = lambda wheel: wheel / (tank_wheel / 130) / 50 / 60  # noqa: E731 - litres used / flow
    area = 2.5 * R * run
    manned = with_(DIESEL, schedule={"kind": "manned", "hours_per_day": 10})
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(manned), dry_season, soil=always_workable, model=opts(working_day="counter_25h"))
    log = state_log(res)
    back1 = 2 * TAU + run
    out2 = back1 + refuel(2 * E_ROAD + P * run)
    assert out2 < 10
    back2 = out2 + 2 * TAU + run
    assert back2 > 10  # the second run ends past the window: not cut
    out3 = back2 + refuel(2 * E_ROAD + P * run)
    logs_equal(log[:9], [
        ("transport", 0, TAU), ("field_work", TAU, TAU + run), ("transport", TAU + run, back1), ("charge", back1, out2),
        ("transport", out2, out2 + TAU), ("field_work", out2 + TAU, out2 + TAU + run), ("transport", out2 + TAU + run, back2),
        ("charge", back2, out3), ("rest", out3, 25.0),
    ])


def test_counter_weather_gate_shares_the_window(dry_season):
    """system_6187: Product1 = workable × (counter < working hours). Workable from hour 12 only: at 12 the manned
    window is shut (12 mod 25 ≥ 10), so the vehicle rests until 25 and leaves then; it never leaves outside it."""
    mask = np.ones(24 * 200, dtype=bool)
    mask[:12] = False
    manned = with_(CC, schedule={"kind": "manned", "hours_per_day": 10})
    farm = tiny_farm(fields=((1, 0.5, 1.0),), periods=(("spring", "03-16"),))
    res = run_scenario_year(farm, system(manned), dry_season, soil=soil_from_mask(mask), model=opts(working_day="counter_25h"))
    log = state_log(res)
    assert log[0] == ("weather", 0.0, 12.0)
    assert log[1] == ("rest", 12.0, 25.0)
    assert log[2][0] == "transport" and log[2][1] == 25.0


def test_carry_over_and_the_minimum_run_fraction(always_workable, dry_season):
    """system_3096 and chart_301: field 1 (1 km) holds 0.1 of one vehicle's full-battery area, so the run is the 0.2
    minimum of the full-store run; the field is done after 0.1 × E_wheel / P, and the vehicle goes on with field 2
    (2 km) without a road trip, then drives home from field 2. The next run, on field 2, is a full one."""
    a1 = 0.1 * A_STORE
    a2 = 3.0
    farm = tiny_farm(fields=((1, a1, 1.0), (2, a2, 2.0)))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable, model=opts(field_runs="fixed_carry_over"))
    trip2 = road_trip(2.0, 3200.0)
    run1 = 0.2 * RUN
    done1 = TAU + a1 / R
    assert a1 / R < run1
    back1 = TAU + run1 + trip2.time_h
    used1 = (E_ROAD + P * run1 + trip2.wheel_energy_kwh) / CHAIN
    out2 = back1 + used1 / 47.5
    run2 = (WHEEL_FULL - 2 * trip2.wheel_energy_kwh) / P  # remaining ≥ one full battery's area: fraction 1
    log = state_log(res)
    logs_equal(log[:6], [
        ("transport", 0, TAU), ("field_work", TAU, TAU + run1), ("transport", TAU + run1, back1), ("charge", back1, out2),
        ("transport", out2, out2 + trip2.time_h), ("field_work", out2 + trip2.time_h, out2 + trip2.time_h + run2),
    ])
    assert res.tasks[0]["completed_h"] == pytest.approx(done1, **APPROX)
    assert res.tasks[1]["opened_h"] == pytest.approx(done1, **APPROX)  # worked from then on, with no trip between
    assert res.run["complete"] and res.vehicles[0]["field_area_ha"] == pytest.approx(a1 + a2, rel=1e-9)


def test_carry_over_run_ends_when_the_next_task_would_take_the_trip_home(always_workable, dry_season):
    """Two vehicles roll field 1 (18.5 kW) whose area is one vehicle's full-battery roll area: each leaves for a
    full run, the field is done half-way, and both go on harrowing (50 kW) the same field. fleetsim ends the run
    when what is left is the energy of the trip home: the battery comes back exactly at θ_min (a full charge)."""
    wheel_roll_area = WHEEL_FULL / ROLL.field_power_kw * ROLL.work_rate_ha_per_h
    farm = tiny_farm(fields=((1, wheel_roll_area, 1.0),), slots=(("spring", "roll"), ("spring", "harrow")))
    res = run_scenario_year(farm, system(with_(CC, **{"vehicles.count": 2})), dry_season, soil=always_workable,
                            model=opts(field_runs="fixed_carry_over"))
    done_roll = TAU + wheel_roll_area / (2 * ROLL.work_rate_ha_per_h)
    left = WHEEL_FULL - E_ROAD - ROLL.field_power_kw * (done_roll - TAU) - E_ROAD
    leave = done_roll + left / P
    run_roll = (WHEEL_FULL - 2 * E_ROAD) / ROLL.field_power_kw
    assert leave < TAU + run_roll  # the guard cuts the planned run
    assert res.tasks[0]["completed_h"] == pytest.approx(done_roll, **APPROX)
    log = state_log(res, 0)
    logs_equal(log[:4], [("transport", 0, TAU), ("field_work", TAU, leave), ("transport", leave, leave + TAU),
                         ("charge", leave + TAU, leave + TAU + CHARGE_FULL)])


def test_period_end_task(always_workable, dry_season):
    """chart_301: after the last field of spring the chart re-enters spring with X_last + 1 on field 1 — here the
    summer slot's spray on field 1; after the last period, past the last slot, the last slot again. T_spring ends
    with spring's own tasks; T_D includes the extra task."""
    farm = tiny_farm(fields=((1, 0.5, 1.0), (2, 0.5, 1.0)), slots=(("spring", "harrow"), ("summer", "spray")),
                     periods=(("spring", "first_workable"), ("summer", "03-18")))
    defs = task_definitions(farm, period_end_task=True)
    assert [(d.period, d.slot, d.field_n, d.operation, d.extra) for d in defs] == [
        ("spring", 1, 1, "harrow", False), ("spring", 1, 2, "harrow", False), ("spring", 2, 1, "spray", True),
        ("summer", 2, 1, "spray", False), ("summer", 2, 2, "spray", False), ("summer", 2, 1, "spray", True),
    ]
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable, model=opts(period_end_task=True))
    tasks = res.tasks
    assert [t["extra"] for t in tasks] == [False, False, True, False, False, True]
    harrow_done = tasks[1]["completed_h"]
    extra_done = tasks[2]["completed_h"]
    assert tasks[2]["opened_h"] >= harrow_done and extra_done > harrow_done
    assert res.run["t_spring_days"] == pytest.approx(harrow_done / 24, **APPROX)
    assert res.run["t_d_days"] == pytest.approx((extra_done + tasks[5]["completed_h"] - 48.0) / 24, **APPROX)


def test_bes_pool_paper_and_model_file(always_workable, dry_season):
    """additional_batteries N_B = 1 with two vehicles: the paper's reading puts 1 full battery at the station
    (vehicle 1 waits for vehicle 0's to charge, as with spare_batteries: 1); the 2023 file's, N_B + N_V = 3."""
    area = 2 * R * RUN + 0.01
    bes = {"name": "BES", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
           "energy_supply": {"kind": "battery_exchange", "chargers": 1, "charger_power_kw": 50, "additional_batteries": 1}}
    farm = tiny_farm(fields=((1, area, 1.0),))
    t1 = 2 * TAU + RUN
    paper = run_scenario_year(farm, system(bes), dry_season, soil=always_workable, model=opts(bes_pool="paper"))
    assert state_log(paper, 1)[3] == ("charge_queue", pytest.approx(t1), pytest.approx(t1 + SWAP + CHARGE_FULL))
    file = run_scenario_year(farm, system(bes), dry_season, soil=always_workable, model=opts(bes_pool="plus_vehicles"))
    assert state_log(file, 1)[3] == ("charge", pytest.approx(t1), pytest.approx(t1 + SWAP))


def test_authors_mass_rule():
    """start_function.m: 3027 kg + 10 kg per kWh (3527 kg for 50 kWh); diesel 56 kg/PS × 50 / 0.85 kW (4479 kg);
    a mass written in the system wins."""
    farm = tiny_farm()
    lag = PROFILES["lagnelov2020"]
    _, cc = apply_model(farm, system(CC), lag)
    assert cc.vehicles.mass_kg == pytest.approx(3527.0)
    _, big = apply_model(farm, system(with_(CC, **{"vehicles.battery.rated_kwh": 150})), lag)
    assert big.vehicles.mass_kg == pytest.approx(4527.0)
    _, d = apply_model(farm, system(DIESEL), lag)
    assert d.vehicles.mass_kg == pytest.approx(56 * 50 / 0.85 / 0.73549875)
    assert d.vehicles.mass_kg == pytest.approx(4479, abs=1)
    _, given = apply_model(farm, system(with_(CC, **{"vehicles.mass_kg": 3000})), lag)
    assert given.vehicles.mass_kg == 3000.0


def test_authors_farm_and_soil_options():
    """system_2884 areas (where the farm gives model_area_ha), 140 mm initial moisture, signed ET; compaction only
    above 5000 kg."""
    farm = tiny_farm(fields=((1, 22.0, 1.0),))
    farm = farm.model_copy(update={"fields": (farm.fields[0].model_copy(update={"model_area_ha": 20.0}),)})
    f2, _ = apply_model(farm, system(CC), PROFILES["lagnelov2020"])
    assert f2.fields[0].area_ha == 20.0
    assert f2.soil_model.initial_moisture == authors_constants()["initial_moisture_mm"] == 140
    assert f2.soil_model.negative_temperature_et == "signed"
    assert f2.soil_model.k_sat_factor == 1.0
    heavy = system(with_(DIESEL, **{"vehicles.mass_kg": 6000}))
    f3, _ = apply_model(farm, heavy, opts(compaction=True))
    assert f3.soil_model.k_sat_factor == 0.26
    f4, _ = apply_model(farm, system(CC), opts(compaction=True))
    assert f4.soil_model.k_sat_factor == 1.0


def test_battery_ageing_shortens_runs_as_the_cycles_add_up(always_workable, dry_season):
    """system_5122/5516: P_C / E_R = 1 takes coefficient set 2, f(0) = 0.9655: the first run is
    (0.9655 E_wheel − 2 E_road) / P; after charges the factor falls, so later full runs are shorter."""
    area = 20.0
    farm = tiny_farm(fields=((1, area, 1.0),))
    res = run_scenario_year(farm, system(CC), dry_season, soil=always_workable, model=opts(battery_ageing=True))
    log = state_log(res)
    work = [(a, b) for s, a, b in log if s == "field_work"]
    assert work[0][1] - work[0][0] == pytest.approx((0.9655 * WHEEL_FULL - 2 * E_ROAD) / P, **APPROX)
    lengths = [b - a for a, b in work[:-1]]
    assert all(x > y for x, y in zip(lengths, lengths[1:]))
    old = run_scenario_year(farm, system(CC), dry_season, soil=always_workable,
                            model=opts(battery_ageing=True, battery_cycles_at_start=1000.0))
    first_old = [(b - a) for s, a, b in state_log(old) if s == "field_work"][0]
    k = (-3.37e-12, 2.77e-8, -9.6e-5, 0.9655)
    f1000 = ((k[0] * 1000 + k[1]) * 1000 + k[2]) * 1000 + k[3]
    assert first_old == pytest.approx((f1000 * WHEEL_FULL - 2 * E_ROAD) / P, **APPROX)


def test_lagnelov2020_profile_runs_the_study_farm(dry_season):
    """Every option at once on the study farm (one dry season, always workable): complete, balances closed."""
    from fleetsim.config.load import load_farm
    from fleetsim.paths import REPO_ROOT

    farm = load_farm(REPO_ROOT / "farms" / "uppsala_200ha.yaml")
    soil = soil_from_mask(np.ones(24 * 200, dtype=bool))
    lag = PROFILES["lagnelov2020"]
    for sysd in (with_(CC, **{"vehicles.count": 2}), with_(DIESEL, **{"vehicles.count": 2})):
        f, s = apply_model(farm, system(sysd), lag)
        res = run_scenario_year(f, s, dry_season, soil=soil, model=lag)
        assert res.run["complete"] and res.run["unfinished_ha"] == 0.0
        assert sum(t["extra"] for t in res.tasks) == 3
        assert not math.isnan(res.run["t_spring_days"])
