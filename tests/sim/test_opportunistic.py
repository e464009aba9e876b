"""Charging policy opportunistic (issue 12, policy 1): charge when waiting anyway, not after every run."""

from __future__ import annotations

import numpy as np
import pytest

from fleetsim.exceptions import ConfigError
from fleetsim.config.load import validate
from fleetsim.config.schema import SystemSpec
from fleetsim.sim.scenario import run_scenario_year

from .conftest import CC, N_HOURS, soil_from_mask, state_log, system, tiny_farm, with_

# a 150-kWh battery; field 1 takes a third of it (0.8 h of work), field 2 more than the rest: the run on field 1
# ends early with more than half the battery left
FIELDS = ((1, 1.5, 3.0), (2, 6.0, 3.0))
BIG = with_(CC, **{"vehicles.battery.rated_kwh": 150})
OPPORTUNISTIC = with_(BIG, **{"charging": {"kind": "opportunistic", "threshold_soc": 0.5}})


def _run(sysd, soil, season):
    return run_scenario_year(tiny_farm(fields=FIELDS), system(sysd), season, soil=soil)


def test_without_a_wait_the_vehicle_goes_on_with_what_it_has(always_workable, dry_season):
    study = _run(BIG, always_workable, dry_season)
    opp = _run(OPPORTUNISTIC, always_workable, dry_season)
    assert study.run["complete"] and opp.run["complete"]
    log = [s for s, _, _ in state_log(opp)]
    # back from field 1 with more than half the battery: straight on to field 2 (the trips merge into one
    # transport interval), no charge in between
    first_charge = log.index("charge")
    assert log[:first_charge] == ["transport", "field_work", "transport", "field_work", "transport"]
    assert opp.run["charges"] < study.run["charges"]
    assert sum(v["field_area_ha"] for v in opp.vehicles) == pytest.approx(7.5)


def test_the_store_is_topped_up_when_the_soil_turns_unworkable(dry_season):
    # workable in hour 10 only, then unworkable for a day: the season opens at 10 h, the vehicle works field 1 and
    # is home in hour 11, when the soil has turned unworkable
    mask = np.ones(N_HOURS, dtype=bool)
    mask[:10] = False
    mask[11:35] = False
    opp = _run(OPPORTUNISTIC, soil_from_mask(mask), dry_season)
    log = state_log(opp)
    states = [s for s, _, _ in log]
    assert states[:6] == ["weather", "transport", "field_work", "transport", "charge", "weather"]
    home_h = log[3][2]
    assert 11.0 <= home_h < 12.0
    charge, weather = log[4], log[5]
    assert charge[1] == pytest.approx(home_h)  # it charges on arrival, instead of waiting with a part-full store
    assert weather[2] == pytest.approx(35.0)  # then waits for the soil, full
    assert opp.run["complete"]


def test_without_the_wait_hook_the_vehicle_would_wait_part_full(dry_season, monkeypatch):
    from fleetsim.sim.charging import OpportunisticCharging

    mask = np.ones(N_HOURS, dtype=bool)
    mask[:10] = False
    mask[11:35] = False
    monkeypatch.setattr(OpportunisticCharging, "charge_while_waiting", lambda self, vehicle, now_h: False)
    log = [s for s, _, _ in state_log(_run(OPPORTUNISTIC, soil_from_mask(mask), dry_season))]
    assert log[:5] == ["weather", "transport", "field_work", "transport", "weather"]  # no charge before the wait


def test_the_policy_is_validated_by_the_schema():
    spec = validate(SystemSpec, OPPORTUNISTIC, "fleet.yaml")
    assert spec.charging.kind == "opportunistic" and spec.charging.threshold_soc == 0.5
    with pytest.raises(ConfigError) as err:
        validate(SystemSpec, with_(CC, **{"charging": {"kind": "opportunistic", "threshold_soc": 1.5}}), "fleet.yaml")
    assert "charging.threshold_soc" in str(err.value) and "1.5" in str(err.value)
    with pytest.raises(ConfigError) as err:
        validate(SystemSpec, with_(CC, **{"charging": {"kind": "proportional", "threshold_soc": 0.5}}), "fleet.yaml")
    assert "threshold_soc" in str(err.value)
