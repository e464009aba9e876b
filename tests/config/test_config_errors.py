"""Bad experiments and farms are rejected before anything runs: exit code 2, a message naming the file, the field
path and the value, and nothing written."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from fleetsim.cli import main
from fleetsim.paths import EXPERIMENTS_DIR, FARMS_DIR, WEATHER_DIR

BASE = yaml.safe_load((EXPERIMENTS_DIR / "uppsala_base.yaml").read_text(encoding="utf-8"))
FARM = yaml.safe_load((FARMS_DIR / "uppsala_200ha.yaml").read_text(encoding="utf-8"))


def write_experiment(tmp_path: Path, change, farm_change=None) -> Path:
    exp = copy.deepcopy(BASE)
    exp["weather"] = str(WEATHER_DIR / "uppsala")
    farm = copy.deepcopy(FARM)
    if farm_change is not None:
        farm_change(farm)
    farm_file = tmp_path / "farm.yaml"
    farm_file.write_text(yaml.safe_dump(farm), encoding="utf-8")
    exp["farm"] = str(farm_file)
    change(exp)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(exp, sort_keys=False), encoding="utf-8")
    return path


def run_bad(tmp_path: Path, capsys, change, farm_change=None) -> str:
    path = write_experiment(tmp_path, change, farm_change)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet", "--no-figures"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert not out.exists(), "nothing may be written for a rejected experiment"
    return err


def test_unknown_key(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][0]["energy_supply"].update(charger_speed=3))
    assert "bad.yaml" in err and "systems[0].energy_supply.charger_speed" in err and "unknown key" in err


def test_wrong_type(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][1]["vehicles"].update(count="two"))
    assert "systems[1].vehicles.count" in err and "'two'" in err and "whole number" in err


def test_negative_battery(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][0]["vehicles"]["battery"].update(rated_kwh=-50))
    assert "systems[0].vehicles.battery.rated_kwh" in err and "-50" in err and "greater than 0" in err


def test_field_power_above_vehicle_power_with_fixed_widths(tmp_path, capsys):
    def farm(f):
        f["implements"] = "lagnelov2020_table_a2.csv"
        f["width_rule"] = "fixed"

    def exp(e):
        e["systems"][2]["vehicles"]["power_kw"] = 30

    err = run_bad(tmp_path, capsys, exp, farm)
    assert "systems[Diesel-24].vehicles.power_kw" in err and "30" in err
    assert "exceeds the vehicle power limit" in err and "fixed" in err


def test_missing_farm_file(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(farm=str(tmp_path / "nowhere.yaml")))
    assert "field 'farm'" in err and "nowhere.yaml" in err and "not found" in err


def test_missing_weather_folder(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(weather=str(tmp_path / "no-weather")))
    assert "field 'weather'" in err and "no-weather" in err


def test_bad_farm_field_names_the_farm_file(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: None, lambda f: f["fields"][3].update(area_ha=-13))
    assert "farm.yaml" in err and "fields[3].area_ha" in err and "-13" in err


def test_slot_naming_a_crop_grown_nowhere(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: None, lambda f: f["slots"][0]["operations"].update(rye="harrow"))
    assert "farm.yaml" in err and "rye" in err


def test_sweep_path_that_is_not_a_config_path(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(sweep={"parameters": {"vehicles.colour": ["red"]}}))
    assert "vehicles.colour" in err


def test_bes_needs_a_battery_count(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][1]["energy_supply"].pop("additional_batteries"))
    assert "systems[1].energy_supply" in err and "spare_batteries" in err


def test_missing_implement_set(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: None, lambda f: f.update(implements="nope.csv"))
    assert "farm.yaml" in err and "implements" in err and "nope.csv" in err


def test_unknown_model_profile(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(model_profile="lagnelov2021"))
    assert "model_profile" in err and "'lagnelov2021'" in err and "physical" in err and "lagnelov2020" in err


def test_unknown_model_option(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(model_options={"road_sped": "authors_constant"}))
    assert "model_options.road_sped" in err and "unknown key" in err


def test_bad_model_option_value(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(model_options={"field_runs": "carry"}))
    assert "model_options.field_runs" in err and "'carry'" in err and "fixed_carry_over" in err


def test_sweep_of_an_unknown_model_option(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(sweep={"parameters": {"model.gate": ["calendar"]}}))
    assert "sweep.parameters.model.gate" in err and "not a model option" in err and "working_day" in err


def test_sweep_of_a_bad_model_profile(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(sweep={"parameters": {"model.profile": ["fast"]}}))
    assert "sweep.parameters.model.profile" in err and "'fast'" in err


def test_sweep_of_a_bad_model_option_value(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(sweep={"parameters": {"model.recharge": ["slow"]}}))
    assert "sweep.parameters.model.recharge" in err and "'slow'" in err and "full_window" in err


def test_true_is_not_a_count(tmp_path, capsys):
    # pydantic alone takes `count: true` as 1 vehicle: the schema's numbers are strict
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][0]["vehicles"].update(count=True))
    assert "systems[0].vehicles.count" in err and "True" in err and "whole number" in err and "Input should" not in err


def test_true_is_not_a_power(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][0]["energy_supply"].update(charger_power_kw=True))
    assert "systems[0].energy_supply.charger_power_kw" in err and "must be a number" in err


def test_an_unknown_kind_is_named_without_jargon(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][0].update(energy_supply={"kind": "conductiv"}))
    assert "systems[0].energy_supply" in err and "kind 'conductiv' is not one of" in err and "'conductive'" in err
    assert "discriminator" not in err and "Input tag" not in err


# ------------------------------------------------------------------------------------------------ experiment kinds
def test_an_unknown_kind_names_the_field_and_the_kinds(tmp_path, capsys):
    err = run_bad(tmp_path, capsys, lambda e: e.update(kind="fleat"))
    assert "field 'kind' = 'fleat'" in err and "'fleet'" in err and "'series_hybrid_sizing'" in err


def test_a_file_without_kind_is_a_fleet_experiment_and_a_sizing_file_is_its_kind():
    from fleetsim.config.experiment import ExperimentSpec, load_experiment_spec
    from fleetsim.config.sizing import SizingExperimentSpec

    assert "kind" not in BASE
    spec, _ = load_experiment_spec(EXPERIMENTS_DIR / "uppsala_base.yaml")
    assert isinstance(spec, ExperimentSpec) and spec.kind == "fleet"
    spec, _ = load_experiment_spec(EXPERIMENTS_DIR / "series_hybrid_vineyard.yaml")
    assert isinstance(spec, SizingExperimentSpec) and spec.grid.gear_ratio == [0.2, 0.25, 0.3]


@pytest.mark.parametrize(
    ("text", "field", "value"),
    [
        ("name: x\nfarm: f.yaml\n", "systems", "None"),  # no kind: checked as a fleet file
        ("kind: series_hybrid_sizing\nname: x\nfarm: f.yaml\n", "farm", "'f.yaml'"),
        ("kind: series_hybrid_sizing\nname: x\nsweep: {soc_step: 0.3, parameters: {fuel_cost_eur_per_l: [1]}}\n",
         "sweep.soc_step", "0.3"),
        ("kind: series_hybrid_sizing\nname: x\nsweep: {parameters: {fuel_cost_eur_per_l: []}}\n",
         "sweep.parameters", None),
    ],
)
def test_errors_of_each_kind_name_their_field(tmp_path, capsys, text, field, value):
    path = tmp_path / "exp.yaml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet", "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert f"field '{field}'" in err and (value is None or f"= {value}" in err), err
    assert not out.exists()


@pytest.mark.parametrize(
    ("compare", "bad"),
    [({"BES": "CC-2"}, "'CC-2'"), ({"BES*": "CC"}, "'BES*'"), ({"CC": "CC"}, "'CC'")],
)
def test_compare_names_two_distinct_systems_of_the_experiment(tmp_path, capsys, compare, bad):
    err = run_bad(tmp_path, capsys, lambda e: e.update(compare=compare))
    assert "field 'compare'" in err and f"system {bad}" in err, err
    assert "['CC', 'BES', 'Diesel-24', 'Diesel-10']" in err, err
    [(variant, reference)] = compare.items()
    assert ("with itself" in err) == (variant == reference)


def test_compare_of_two_systems_is_kept_in_the_spec():
    from fleetsim.config.experiment import ExperimentSpec
    from fleetsim.config.load import validate

    spec = validate(ExperimentSpec, {**BASE, "compare": {"BES": "CC", "Diesel-10": "Diesel-24"}}, "x.yaml")
    assert spec.compare == {"BES": "CC", "Diesel-10": "Diesel-24"}
    assert validate(ExperimentSpec, BASE, "x.yaml").compare == {}


def test_a_cross_field_check_names_the_field_at_fault(tmp_path, capsys):
    # (issue 12) a policy that does not fit its fleet: the message names the field inside the system, not the system
    err = run_bad(tmp_path, capsys, lambda e: e["systems"][0].update(charging={"kind": "queue_aware", "reserve_soc": 0.5}))
    assert "field 'systems[0].charging.reserve_soc' = 0.5" in err and "soc_min (0.2)" in err


def test_mobile_exchange_with_a_manned_fleet_is_refused(tmp_path, capsys):
    def change(e):
        e["systems"][3]["vehicles"] = {"count": 2, "battery": {"rated_kwh": 50}}
        e["systems"][3]["energy_supply"] = {"kind": "mobile_exchange"}

    err = run_bad(tmp_path, capsys, change)
    assert "field 'systems[3].schedule.kind' = 'manned'" in err and "autonomous" in err
