"""Hypothesis: random small farms, fleets, supplies, schedules and weather never break an invariant.

run_scenario_year checks its invariants itself and raises InvariantError; here we also re-derive a few from the
records so that the check itself is checked.
"""

from __future__ import annotations

from typing import get_args

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fleetsim.config.model import ModelOptions, apply_model
from fleetsim.sim.ledger import STATES
from fleetsim.sim.scenario import run_scenario_year
from fleetsim.weather.dataset import WeatherSeason

from .conftest import soil_from_mask, system, tiny_farm

N_HOURS = 24 * 60

OPS = ("harrow", "sow", "roll", "spray", "fertilise", "cultivate", "plough")


@st.composite
def scenarios(draw):
    n_fields = draw(st.integers(1, 3))
    fields = tuple((i + 1, draw(st.floats(0.2, 8.0)), draw(st.floats(0.3, 4.0))) for i in range(n_fields))
    n_slots = draw(st.integers(1, 3))
    slots = tuple(("spring", draw(st.sampled_from(OPS))) for _ in range(n_slots))
    kind = draw(st.sampled_from(("conductive", "battery_exchange", "pump", "mobile_exchange")))
    count = draw(st.integers(1, 3))
    if kind == "pump":
        sysd = {"name": "S", "vehicles": {"count": count, "powertrain": "diesel"}, "energy_supply": {"kind": "pump"}}
    else:
        supply = {"kind": kind, "chargers": draw(st.integers(1, 2)), "charger_power_kw": draw(st.sampled_from((10, 25, 50, 100)))}
        if kind == "battery_exchange":
            supply["spare_batteries"] = draw(st.integers(0, 3))
            supply["swap_stations"] = draw(st.sampled_from(("unlimited", 1)))
        if kind == "mobile_exchange":  # (issue 12: service vehicles swap the batteries in the field)
            supply.update(spare_batteries=draw(st.integers(1, 3)), service_vehicles=draw(st.integers(1, 2)),
                          batteries_carried=draw(st.integers(1, 3)), service_speed_kmh=draw(st.sampled_from((20, 60))),
                          service_powertrain=draw(st.sampled_from(("electric", "diesel"))))
        sysd = {"name": "S", "vehicles": {"count": count, "battery": {"rated_kwh": draw(st.sampled_from((25, 50, 100)))}},
                "energy_supply": supply}
    if kind != "mobile_exchange" and draw(st.booleans()):  # (the mobile supply serves autonomous fleets)
        sysd["schedule"] = {"kind": "manned", "hours_per_day": draw(st.sampled_from((6, 10, 16)))}
    # weather: blocks of 6 h workable or not
    blocks = draw(st.lists(st.booleans(), min_size=N_HOURS // 6, max_size=N_HOURS // 6))
    mask = np.repeat(np.array(blocks, dtype=bool), 6)
    # often cut the season short, so that runs, charges and swaps are interrupted by the season end
    season_end_h = draw(st.one_of(st.none(), st.floats(2.0, 120.0)))
    # any combination of model options (SPEC §16): every mechanism keeps every balance
    model = {}
    for name, f in ModelOptions.model_fields.items():
        if name == "battery_cycles_at_start":
            model[name] = draw(st.sampled_from((0.0, 800.0)))
        else:
            choices = get_args(f.annotation) or (False, True)
            model[name] = draw(st.sampled_from(choices))
    if kind == "mobile_exchange":  # (the authors' carry-over runs cannot stop where a battery ends)
        model["field_runs"] = "until_complete"
    # the opportunistic charging policy (issue 12): runs go on with what the store has, waits top it up; the
    # queue-aware one (battery-electric, deterministic supplies, runs that end at their task's completion) plans
    # each run against the foreseen queue, into its reserve or leaving early
    queue_aware_fits = (kind == "conductive" or (kind == "battery_exchange" and supply["swap_stations"] == "unlimited")
                        ) and model["field_runs"] == "until_complete"
    policy = draw(st.sampled_from(("study",) if kind == "mobile_exchange" else ("study", "opportunistic",
                                                                              "queue_aware") if queue_aware_fits
                                  else ("study", "opportunistic")))
    if policy == "opportunistic":
        sysd["charging"] = {"kind": "opportunistic", "threshold_soc": draw(st.sampled_from((0.1, 0.5, 0.9, 1.0)))}
    elif policy == "queue_aware":
        sysd["charging"] = {"kind": "queue_aware", "reserve_soc": draw(st.sampled_from((0.0, 0.1, 0.2))),
                            "earliest_leave_fraction": draw(st.sampled_from((0.25, 0.5, 1.0)))}
    # the split dispatch (issue 12) where runs end at their task's completion (it refuses carry-over runs)
    if model["field_runs"] == "until_complete" and draw(st.booleans()):
        sysd["dispatch"] = "split_fields"
    return fields, slots, sysd, mask, season_end_h, ModelOptions(**model)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios())
def test_random_scenarios_keep_their_invariants(case):
    fields, slots, sysd, mask, season_end_h, model = case
    farm = tiny_farm(fields=fields, slots=slots, season_end_h=season_end_h)
    season = WeatherSeason("h", 2001, "03-16", np.zeros(N_HOURS), np.full(12, 8.0), np.full(12, 0.5), 30.0)
    # spare_batteries 0 with one vehicle is a valid (if slow) system: the vehicle waits for its own battery
    farm, spec = apply_model(farm, system(sysd), model)
    res = run_scenario_year(farm, spec, season, soil=soil_from_mask(mask), model=model)
    run = res.run
    required = sum(t["area_ha"] for t in res.tasks)  # (with period_end_task, the extra tasks too)
    assert run["unfinished_ha"] <= required + 1e-9
    worked = sum(v["field_area_ha"] for v in res.vehicles)
    assert abs(worked + run["unfinished_ha"] - required) < 1e-6 * required
    hours = np.array([[v[f"{s}_h"] for s in STATES] for v in res.vehicles])
    assert np.allclose(hours.sum(axis=1), res.simulated_h, rtol=0, atol=1e-6)
    assert np.all(hours >= -1e-12)
    if run["complete"]:
        assert run["t_d_days"] * 24 <= res.simulated_h + 1e-9
        assert run["unfinished_ha"] == 0.0
    # states never overlap per vehicle: intervals are contiguous
    s = res.states
    for v in np.unique(s["vehicle"]):  # (a mobile supply's service vehicles are −1, −2, …)
        sel = s["vehicle"] == v
        assert np.allclose(s["end_h"][sel][:-1], s["start_h"][sel][1:])
    if sysd.get("schedule", {}).get("kind") == "manned" and model.working_day == "calendar":
        assert_within_manned_windows(res, sysd["schedule"]["hours_per_day"])


def assert_within_manned_windows(res, h: float) -> None:
    """Driving and field work of a calendar day lie within ``h`` hours of that day's first departure and before
    midnight (queueing for a busy charger may run past the window; nothing else does)."""
    s = res.states
    moving = np.isin(s["state"], ["transport", "field_work"])
    for v in range(len(res.vehicles)):
        sel = moving & (s["vehicle"] == v)
        starts, ends = s["start_h"][sel], s["end_h"][sel]
        day = np.floor(starts / 24 + 1e-12).astype(int)
        for d in np.unique(day):
            first = starts[day == d].min()
            assert ends[day == d].max() <= min(first + h, (d + 1) * 24) + 1e-6


def test_a_manned_carry_over_run_is_home_when_its_window_closes():
    """Found by the property test above (a manned 6-h calendar window, carry-over runs): a run carried over to a
    farther field drove home 0.7 min after the window closed. Carried runs now end in time to be home from the
    field they go on to, or go home from the field worked last."""
    fields = ((1, 5.0, 1.0), (2, 1.0, 2.0), (3, 1.0, 1.0))
    sysd = {"name": "S", "vehicles": {"count": 2, "battery": {"rated_kwh": 100}},
            "energy_supply": {"kind": "conductive", "chargers": 1, "charger_power_kw": 100},
            "schedule": {"kind": "manned", "hours_per_day": 6}}
    model = ModelOptions(road_speed="authors_constant", working_day="calendar", field_runs="fixed_carry_over",
                         battery_run="eq2_window")
    farm, spec = apply_model(tiny_farm(fields=fields, slots=(("spring", "plough"),)), system(sysd), model)
    season = WeatherSeason("h", 2001, "03-16", np.zeros(N_HOURS), np.full(12, 8.0), np.full(12, 0.5), 30.0)
    mask = np.repeat(np.random.default_rng(0).random(N_HOURS // 6) < 0.5, 6)
    res = run_scenario_year(farm, spec, season, soil=soil_from_mask(mask), model=model)
    assert_within_manned_windows(res, 6)
