"""The worked examples of docs/architecture.md run: a new charging policy and a new supply, each registered in one
line, on a tiny farm whose outcome is worked out from the built-in policy it departs from."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

from fleetsim.sim.charging import CHARGING_POLICIES
from fleetsim.sim.scenario import run_scenario_year
from fleetsim.sim.supplies import SUPPLIES

from .conftest import CC, same_record, state_log, system, tiny_farm

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
APPROX = {"rel": 1e-9, "abs": 1e-9}


def _load(name: str):
    """Import ``examples/<name>.py`` by path (it registers its kind on import; the fixtures unregister it)."""
    spec = importlib.util.spec_from_file_location(f"fleetsim_example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def charging_example():
    module = _load("charging_policy")
    yield module
    CHARGING_POLICIES.pop("threshold_soc", None)
    sys.modules.pop(module.__name__, None)


@pytest.fixture
def supply_example():
    module = _load("supply")
    yield module
    SUPPLIES.pop("conductive_overhead", None)
    sys.modules.pop(module.__name__, None)


#: Four 0.25-ha fields 0.5 km out: a field (and its trips) takes about a quarter of a full battery (the harrow
#: draws ~27 kWh/ha of the 31.3 kWh), so a run ends when its task is done, with most of the battery left.
SMALL_FIELDS = tuple((n, 0.25, 0.5) for n in range(1, 5))


def test_threshold_policy_skips_charges_while_the_battery_is_above_its_threshold(charging_example, always_workable,
                                                                                  dry_season):
    farm = tiny_farm(fields=SMALL_FIELDS)
    every_run = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    spec = charging_example.ThresholdChargingSpec(threshold=0.5)
    threshold = run_scenario_year(farm, system(CC).model_copy(update={"charging": spec}), dry_season,
                                  soil=always_workable)
    assert every_run.run.complete and threshold.run.complete
    # the built-in rule charges after each of the four runs; the threshold rule keeps the battery after a run that
    # leaves more than half of it, so it charges less often for the same work and the same energy drawn
    assert every_run.run.charges == every_run.vehicles[0].runs == 4
    assert threshold.vehicles[0].runs == 4
    assert 1 <= threshold.run.charges < every_run.run.charges
    assert threshold.run.wheel_energy_kwh == pytest.approx(every_run.run.wheel_energy_kwh, **APPROX)
    # the first field run is not followed by a charge: the vehicle drives straight on to the second field
    log = [state for state, _start, _end in state_log(threshold)]
    assert log[:3] == ["transport", "field_work", "transport"]
    assert log.index("charge") > log.index("field_work") + 2
    assert log.count("field_work") == 4


def test_threshold_policy_at_a_full_threshold_is_the_built_in_rule(charging_example, always_workable, dry_season):
    """A threshold of 0.999 sends the vehicle after every run, as ``proportional`` does: the same run record."""
    farm = tiny_farm(fields=SMALL_FIELDS)
    proportional = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    spec = charging_example.ThresholdChargingSpec(threshold=0.999)
    threshold = run_scenario_year(farm, system(CC).model_copy(update={"charging": spec}), dry_season,
                                  soil=always_workable)
    assert same_record(threshold.run, proportional.run)
    assert same_record(threshold.vehicles[0], proportional.vehicles[0])


def test_overhead_supply_adds_its_overhead_to_every_session(supply_example, always_workable, dry_season):
    farm = tiny_farm(fields=((1, 20.0, 1.0),))
    plain = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    base = system(CC)
    spec = supply_example.OverheadChargingSpec(kind="conductive_overhead", chargers=1, charger_power_kw=50.0,
                                              overhead_min=6.0)
    overhead = run_scenario_year(farm, base.model_copy(update={"energy_supply": spec}), dry_season, soil=always_workable)
    assert plain.run.complete and overhead.run.complete
    # one vehicle, always workable: the same runs and charges, each session 0.1 h longer; the same grid energy
    assert overhead.run.charges == plain.run.charges >= 2
    assert overhead.vehicles[0].charge_h == pytest.approx(plain.vehicles[0].charge_h + 0.1 * plain.run.charges, **APPROX)
    assert overhead.run.grid_energy_kwh == pytest.approx(plain.run.grid_energy_kwh, **APPROX)
    assert overhead.vehicles[0].field_work_h == pytest.approx(plain.vehicles[0].field_work_h, **APPROX)
