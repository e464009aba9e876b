"""Charging policy queue_aware (issue 12, policy 2): a vehicle that foresees a queue at the farm works into its
reserve, or leaves early so that the fleet's arrivals are staggered; never below the energy to drive home.

Hand-worked cases: two vehicles, one charger, one 30-ha field 1 km away, always workable. Both leave at t = 0
with full batteries for identical runs; under the study's policy they come home together and the second waits a
whole session.
"""

from __future__ import annotations

import pytest

from fleetsim.config.load import validate
from fleetsim.config.schema import SystemSpec
from fleetsim.exceptions import ConfigError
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

FARM_FIELDS = ((1, 30.0, 1.0),)
CHAIN = battery_chain_efficiency(0.97, 0.95, 0.85)  # η_b η_m η_t of SPEC §7
HELD_KWH = 50 * (0.2 - 0.1)  # E_R (soc_min − reserve_soc): the reserve a normal run keeps [kWh]


def _pair(charger_kw: float, kind: str, chargers: int = 1, **policy):
    sysd = with_(CC, **{"vehicles.count": 2, "energy_supply.charger_power_kw": charger_kw,
                        "energy_supply.chargers": chargers, "charging": {"kind": kind, **policy}})
    return sysd


def _run(sysd, soil, season):
    return run_scenario_year(tiny_farm(fields=FARM_FIELDS), system(sysd), season, soil=soil)


def _first(log, state):
    return next(iv for iv in log if iv[0] == state)


def test_a_vehicle_that_would_queue_briefly_works_into_its_reserve(always_workable, dry_season):
    # a 500-kW charger: a session (0.085 h) is a little longer than the reserve's field time, 5 kWh × η / 50 kW
    result = _run(_pair(500, "queue_aware"), always_workable, dry_season)
    field_kw = result.tasks[0].field_power_kw
    v0, v1 = state_log(result, 0), state_log(result, 1)
    run0 = _first(v0, "field_work")
    run1 = _first(v1, "field_work")
    planned_h = run0[2] - run0[1]  # vehicle 0 plans first and foresees no queue: the study's run
    assert run1[2] - run1[1] == pytest.approx(planned_h + HELD_KWH * CHAIN / field_kw, rel=1e-9)
    # it comes home later by the extension, so its wait is the session less the extension
    session0 = _first(v0, "charge")
    queue1 = _first(v1, "charge_queue")
    assert queue1[1] == pytest.approx(run1[2] + (v1[0][2] - v1[0][1]))
    assert queue1[2] == pytest.approx(session0[2])
    assert queue1[2] - queue1[1] == pytest.approx(session0[2] - session0[1] - HELD_KWH * CHAIN / field_kw)
    study = _run(_pair(500, "proportional"), always_workable, dry_season)
    assert result.run["charge_queue_days"] < study.run["charge_queue_days"]
    # (the tractor itself raises on a planned run beyond Eq. 14 on the whole store and on a vehicle home below
    # zero, so the run completing is that check; here: both vehicles drew from their batteries)
    assert all(v["battery_drawn_kwh"] > 0 for v in result.vehicles)


def test_a_vehicle_that_would_queue_long_leaves_early_and_staggers_the_fleet(always_workable, dry_season):
    # a 50-kW charger: a session (0.84 h) is longer than a run (0.59 h); waiting costs more than leaving early
    result = _run(_pair(50, "queue_aware"), always_workable, dry_season)
    v0, v1 = state_log(result, 0), state_log(result, 1)
    run0, run1 = _first(v0, "field_work"), _first(v1, "field_work")
    planned_h = run0[2] - run0[1]
    # the cheapest candidate by hand: leaving at half its run (earliest_leave_fraction 0.5) puts vehicle 1's
    # charge first, and vehicle 0 waits only for what is left of it: 0.15 h + the half-run's share of a round
    # trip (0.5 × 0.09 h), against a whole session (0.84 h) for vehicle 1 under the study's timing
    assert run1[2] - run1[1] == pytest.approx(0.5 * planned_h, rel=1e-9)
    trip_h = v1[0][2] - v1[0][1]
    charge1 = _first(v1, "charge")
    assert charge1[1] == pytest.approx(run1[2] + trip_h)  # no queue: the charger is free when it comes home
    home0 = run0[2] + trip_h
    queue0 = _first(v0, "charge_queue")
    assert queue0[1] == pytest.approx(home0) and queue0[2] == pytest.approx(charge1[2])  # FIFO behind vehicle 1
    study = _run(_pair(50, "proportional"), always_workable, dry_season)
    study_wait = _first(state_log(study, 1), "charge_queue")
    assert queue0[2] - queue0[1] < 0.25 * (study_wait[2] - study_wait[1])
    assert result.run["charge_queue_days"] < study.run["charge_queue_days"]
    assert result.run["t_d_days"] < study.run["t_d_days"]


def test_without_a_queue_it_is_the_study_run(always_workable, dry_season):
    # one charger per vehicle: nobody ever queues, so every run is the planned one and the reserve is never used
    aware = _run(_pair(50, "queue_aware", chargers=2), always_workable, dry_season)
    study = _run(_pair(50, "proportional", chargers=2), always_workable, dry_season)
    for key in ("t_d_days", "grid_energy_kwh", "charges", "field_work_days", "charge_days", "transport_days"):
        assert aware.run[key] == pytest.approx(study.run[key], rel=1e-12), key
    assert aware.run["charge_queue_days"] == study.run["charge_queue_days"] == 0.0


def test_battery_exchange_foresees_the_swap_rack(always_workable, dry_season):
    # one spare battery: the second vehicle home waits for the first one's depleted battery to charge
    sysd = with_(_pair(50, "queue_aware"), energy_supply={"kind": "battery_exchange", "chargers": 1,
                                                                 "charger_power_kw": 50, "spare_batteries": 1})
    aware = _run(sysd, always_workable, dry_season)
    study = _run(with_(sysd, charging={"kind": "proportional"}), always_workable, dry_season)
    assert aware.run["complete"] and study.run["complete"]
    assert aware.run["charge_queue_days"] < study.run["charge_queue_days"]
    assert aware.run["swaps"] > 0


def test_the_policy_is_validated_by_the_schema():
    spec = validate(SystemSpec, with_(CC, charging={"kind": "queue_aware"}), "fleet.yaml")
    assert spec.charging.reserve_soc == 0.1 and spec.charging.earliest_leave_fraction == 0.5
    bad = [
        ({"charging": {"kind": "queue_aware", "reserve_soc": 0.3}}, "field 'charging.reserve_soc' = 0.3"),  # above soc_min 0.2
        ({"charging": {"kind": "queue_aware", "earliest_leave_fraction": 0}}, "charging.earliest_leave_fraction"),
        ({"charging": {"kind": "queue_aware"}, "energy_supply": {"kind": "battery_exchange", "spare_batteries": 1,
                                                                 "swap_stations": 2}}, "field 'charging.kind' = 'queue_aware'"),
    ]
    for changes, needle in bad:
        with pytest.raises(ConfigError) as err:
            validate(SystemSpec, with_(CC, **changes), "fleet.yaml")
        assert needle in str(err.value), str(err.value)
    diesel = {"name": "D", "vehicles": {"count": 1, "powertrain": "diesel"}, "energy_supply": {"kind": "pump"},
              "charging": {"kind": "queue_aware"}}
    with pytest.raises(ConfigError) as err:
        validate(SystemSpec, diesel, "fleet.yaml")
    assert "battery_electric" in str(err.value)


def test_an_experiment_with_queue_aware_under_carry_over_is_refused_before_it_runs(tmp_path):
    path = base_case_with(tmp_path, "    schedule: {kind: autonomous}\n  - name: BES",
                          "    schedule: {kind: autonomous}\n    charging: {kind: queue_aware}\n  - name: BES")
    message = refused_before_it_runs(path, tmp_path)
    assert "systems[CC].charging.kind" in message and "until_complete" in message
