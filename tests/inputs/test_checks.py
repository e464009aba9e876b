"""Pre-checks of an experiment on the model floor (fleetsim.inputs.checks): implements that cannot fit a vehicle
are a ConfigError naming the system's field, before anything runs."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from fleetsim.config.experiment import expand_points, load_experiment
from fleetsim.exceptions import ConfigError
from fleetsim.inputs.checks import check_field_operations
from fleetsim.paths import EXPERIMENTS_DIR, FARMS_DIR, WEATHER_DIR

BASE = yaml.safe_load((EXPERIMENTS_DIR / "uppsala_base.yaml").read_text(encoding="utf-8"))
FARM = yaml.safe_load((FARMS_DIR / "uppsala_200ha.yaml").read_text(encoding="utf-8"))


def _experiment(tmp_path: Path, diesel_power_kw: float, **farm_changes):
    farm = {**copy.deepcopy(FARM), **farm_changes}
    (tmp_path / "farm.yaml").write_text(yaml.safe_dump(farm), encoding="utf-8")
    exp = copy.deepcopy(BASE)
    exp.update(farm=str(tmp_path / "farm.yaml"), weather=str(WEATHER_DIR / "uppsala"))
    diesel = next(s for s in exp["systems"] if s["vehicles"].get("powertrain") == "diesel")
    diesel["vehicles"]["power_kw"] = diesel_power_kw
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(exp, sort_keys=False), encoding="utf-8")
    return load_experiment(path), diesel["name"]


def test_the_base_case_passes(tmp_path: Path) -> None:
    exp, _ = _experiment(tmp_path, 50.0)
    check_field_operations(exp, expand_points(exp))  # no error


def test_fixed_widths_above_the_vehicle_power_name_the_system(tmp_path: Path) -> None:
    exp, name = _experiment(tmp_path, 30.0, implements="lagnelov2020_table_a2.csv", width_rule="fixed")
    with pytest.raises(ConfigError) as info:
        check_field_operations(exp, expand_points(exp))
    assert info.value.field == f"systems[{name}].vehicles.power_kw"
    assert info.value.value == 30.0
    assert "exceeds the vehicle power limit" in str(info.value) and "width_rule 'fixed'" in str(info.value)
