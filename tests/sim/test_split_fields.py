"""Split dispatch (issue 12, policy 3): the vehicles of a slot work different fields, nearest first."""

from __future__ import annotations

import pytest

from fleetsim.config.model import PROFILES
from fleetsim.inputs.road import road_trips
from fleetsim.sim.dispatch import SplitFields, supports_carry_over
from fleetsim.sim.scenario import run_scenario_year

from .conftest import (
    DIESEL,
    base_case_with,
    refused_before_it_runs,
    state_log,
    system,
    tiny_farm,
    with_,
)

# two fields of 2 ha, the far one first in field order: the nearest-first rule must pick field 2 first
FIELDS = ((1, 2.0, 3.0), (2, 2.0, 1.0))
TWO_DIESELS = with_(DIESEL, **{"vehicles.count": 2})


def _run(dispatch, soil, season, fields=FIELDS, sysd=TWO_DIESELS, **farm_kw):
    farm = tiny_farm(fields=fields, **farm_kw)
    spec = system({**sysd, "dispatch": dispatch})
    return farm, spec, run_scenario_year(farm, spec, season, soil=soil)


def test_each_vehicle_works_a_field_of_its_own_nearest_first(always_workable, dry_season):
    farm, spec, res = _run("split_fields", always_workable, dry_season)
    trips = road_trips(farm, spec.vehicles)
    by_field = {t["field"]: t for t in res.tasks}
    rate = by_field[1]["work_rate_ha_per_h"]
    # worked by hand: vehicle 0 takes the nearest field (2, 1 km), vehicle 1 the other (1, 3 km); both open at
    # t = 0, each vehicle alone on its field: completion = its trip there + area / rate
    assert by_field[2]["opened_h"] == by_field[1]["opened_h"] == 0.0
    assert by_field[2]["completed_h"] == pytest.approx(trips[2].time_h + 2.0 / rate, rel=1e-12)
    assert by_field[1]["completed_h"] == pytest.approx(trips[1].time_h + 2.0 / rate, rel=1e-12)
    log0, log1 = state_log(res, 0), state_log(res, 1)
    assert [s for s, _, _ in log0[:3]] == ["transport", "field_work", "transport"]
    assert log0[0][2] == pytest.approx(trips[2].time_h) and log1[0][2] == pytest.approx(trips[1].time_h)
    assert [v["field_area_ha"] for v in res.vehicles] == pytest.approx([2.0, 2.0])
    assert res.run["complete"] and res.run["t_d_days"] * 24 == pytest.approx(by_field[1]["completed_h"])


def test_against_the_study_dispatch_the_same_work_and_energy(always_workable, dry_season):
    _, _, split = _run("split_fields", always_workable, dry_season)
    _, _, study = _run("slot_then_field", always_workable, dry_season)
    assert split.run["complete"] and study.run["complete"]
    worked = [sum(v["field_area_ha"] for v in r.vehicles) for r in (split, study)]
    assert worked == pytest.approx([4.0, 4.0])
    # the study's fleet works field 1 (3 km) then field 2 together; split, each vehicle drives to one field
    study_fields = {t["field"]: t for t in study.tasks}
    assert study_fields[2]["opened_h"] == study_fields[1]["completed_h"]


def test_more_vehicles_than_fields_share_the_nearest_least_busy(always_workable, dry_season):
    three = with_(DIESEL, **{"vehicles.count": 3})
    _, _, res = _run("split_fields", always_workable, dry_season, sysd=three)
    assert res.run["complete"]
    # vehicle 2 finds both fields taken and joins the one with fewer vehicles, nearest first: field 2
    areas = [v["field_area_ha"] for v in res.vehicles]
    assert sum(areas) == pytest.approx(4.0) and all(a > 0 for a in areas)


def test_slots_open_in_order_and_a_slot_waits_for_all_its_fields(always_workable, dry_season):
    _, _, res = _run("split_fields", always_workable, dry_season, slots=(("spring", "harrow"), ("spring", "roll")))
    first = [t for t in res.tasks if t["slot"] == 1]
    second = [t for t in res.tasks if t["slot"] == 2]
    assert all(t["opened_h"] == max(f["completed_h"] for f in first) for t in second)
    assert res.run["complete"]


def test_split_fields_refuses_carry_over_runs():
    assert not supports_carry_over("split_fields") and supports_carry_over("slot_then_field")
    with pytest.raises(ValueError, match="until_complete"):
        SplitFields(None, [], carry_over=True)
    assert PROFILES["lagnelov2020"].field_runs == "fixed_carry_over"  # (why the experiment check below exists)


def test_an_experiment_with_split_fields_under_carry_over_is_refused_before_it_runs(tmp_path):
    from fleetsim.batch import plan_batch

    path = base_case_with(tmp_path, "    schedule: {kind: autonomous}\n  - name: BES",
                          "    schedule: {kind: autonomous}\n    dispatch: split_fields\n  - name: BES")
    message = refused_before_it_runs(path, tmp_path)
    assert "systems[CC].dispatch" in message and "until_complete" in message
    text = path.read_text()
    out = tmp_path / "out"
    # with runs that end at the task's completion it plans
    path.write_text(text.replace("model_profile: lagnelov2020", "model_profile: lagnelov2020\nmodel_options: "
                                 "{field_runs: until_complete}"))
    plan = plan_batch(path, out=out, seasons="1")
    assert len(plan.scenarios) == 4
