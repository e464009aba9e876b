"""The "add a powertrain" example of docs/architecture.md (examples/powertrain.py) runs in the fleet DES: with no
implement load it is the built-in battery-electric tractor bit for bit; with one, the battery gives the implement's
energy on top, and the fleet charges more often for the same work."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from fleetsim.config.load import validate
from fleetsim.config.schema import FarmSpec, SystemSpec
from fleetsim.inputs.soil import SeasonSoil
from fleetsim.physics.workability import Workability, next_workable_hour
from fleetsim.powertrain import POWERTRAINS, Powertrain, make_powertrain
from fleetsim.sim.scenario import run_scenario_year
from fleetsim.weather.dataset import WeatherSeason

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "powertrain.py"
N_HOURS = 24 * 200
#: Four 0.25-ha fields 0.5 km out (a harrow run takes about a quarter of a full battery).
FIELDS = [{"n": n, "crop": "oats", "area_ha": 0.25, "distance_km": 0.5} for n in range(1, 5)]
CC = {"name": "CC", "vehicles": {"count": 1, "battery": {"rated_kwh": 50}},
      "energy_supply": {"kind": "conductive", "chargers": 1, "charger_power_kw": 50}}


@pytest.fixture
def example():
    spec = importlib.util.spec_from_file_location("fleetsim_example_powertrain", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)  # registers its kind
    yield module
    POWERTRAINS.pop(module.KIND, None)
    sys.modules.pop(spec.name, None)


@pytest.fixture
def scenario():
    farm = validate(FarmSpec, {"name": "tiny", "fields": FIELDS, "periods": [{"name": "spring", "opens": "first_workable"}],
                               "slots": [{"period": "spring", "operations": {"oats": "harrow"}}]}, "tiny-farm")
    mask = np.ones(N_HOURS, dtype=bool)
    w = Workability(threshold_mm=76.3, mask=mask, next_hour=next_workable_hour(mask))
    soil = SeasonSoil(workability={"0.85*FC": w, "1.10*FC": w}, tillage=w, ploughing=w, n_hours=N_HOURS)
    season = WeatherSeason("dry", 2001, "03-16", np.zeros(N_HOURS), np.full(12, 10.0), np.full(12, 0.6), 40.0)
    return farm, validate(SystemSpec, CC, "tiny-system"), soil, season


def _same_record(a, b) -> bool:
    """Two output records hold the same values, bit for bit (NaN equal to NaN)."""
    left, right = dataclasses.asdict(a), dataclasses.asdict(b)
    return left.keys() == right.keys() and all(
        left[k] == right[k] or (left[k] != left[k] and right[k] != right[k]) for k in left)


def _with_example(system: SystemSpec, kind: str) -> SystemSpec:
    return system.model_copy(update={"vehicles": system.vehicles.model_copy(update={"powertrain": kind})})


def test_the_example_is_registered_in_one_line_and_satisfies_the_protocol(example, scenario):
    farm, system, _, _ = scenario
    vehicle = _with_example(system, example.KIND).vehicles
    pt = make_powertrain(vehicle, farm)
    assert isinstance(pt, example.ElectricWithImplementLoad) and isinstance(pt, Powertrain)
    assert pt.kind == example.KIND and pt.linear_draw() is None
    # one field kWh costs the chain's battery energy plus the implement's share; a road kWh only the chain's
    p_field = pt.field_power_kw["harrow"]
    store = pt.full_store()
    _, road = pt.draw(store, 1.0, None)
    _, field = pt.draw(store, 1.0, "harrow")
    assert road.battery_kwh == pytest.approx(1.0 / pt.electric.chain_efficiency)
    assert field.battery_kwh == pytest.approx(road.battery_kwh + example.IMPLEMENT_LOAD_KW / (p_field * pt.battery_efficiency))
    assert pt.wheel_capacity_kwh(store, "harrow") * field.battery_kwh == pytest.approx(store.battery_kwh)


def test_without_implement_load_it_is_the_built_in_battery_electric_tractor(example, scenario, monkeypatch):
    farm, system, soil, season = scenario
    monkeypatch.setattr(example, "IMPLEMENT_LOAD_KW", 0.0)
    built_in = run_scenario_year(farm, system, season, soil=soil)
    plug_in = run_scenario_year(farm, _with_example(system, example.KIND), season, soil=soil)
    assert built_in.run.complete and plug_in.run.complete
    assert _same_record(plug_in.run, built_in.run)
    assert len(plug_in.vehicles) == len(built_in.vehicles) == 1
    assert _same_record(plug_in.vehicles[0], built_in.vehicles[0])


def test_the_implement_load_is_drawn_from_the_battery_during_field_work(example, scenario):
    farm, system, soil, season = scenario
    built_in = run_scenario_year(farm, system, season, soil=soil)
    plug_in = run_scenario_year(farm, _with_example(system, example.KIND), season, soil=soil)
    assert plug_in.run.complete
    v, b = plug_in.vehicles[0], built_in.vehicles[0]
    chain = make_powertrain(system.vehicles).chain_efficiency
    eta_battery = system.vehicles.battery.battery_efficiency
    # the same work at the wheels; the battery gives the wheel energy through the chain plus P_implement t / η_b
    assert v.field_area_ha == pytest.approx(b.field_area_ha)
    expected = (v.wheel_road_kwh + v.wheel_field_kwh) / chain + example.IMPLEMENT_LOAD_KW * v.field_work_h / eta_battery
    assert v.battery_drawn_kwh == pytest.approx(expected, rel=1e-9)
    assert v.battery_drawn_kwh > b.battery_drawn_kwh
    assert plug_in.run.grid_energy_kwh > built_in.run.grid_energy_kwh
    assert plug_in.run.charges >= built_in.run.charges
