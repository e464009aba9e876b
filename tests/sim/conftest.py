"""Tiny farms and hand-made workability for DES tests (SimPy style: event logs worked out by hand)."""

from __future__ import annotations

import numpy as np
import pytest

from fleetsim.config.load import validate
from fleetsim.config.schema import FarmSpec, SystemSpec
from fleetsim.inputs.soil import SeasonSoil
from fleetsim.physics.workability import Workability, next_workable_hour
from fleetsim.weather.dataset import WeatherSeason

N_HOURS = 24 * 200


def tiny_farm(fields=((1, 10.0, 1.0),), slots=(("spring", "harrow"),), periods=(("spring", "first_workable"),), **kw) -> FarmSpec:
    """One crop 'oats' on the given (n, area_ha, distance_km) fields; one operation per slot."""
    data = {
        "name": "tiny",
        "fields": [{"n": n, "crop": "oats", "area_ha": a, "distance_km": d} for n, a, d in fields],
        "periods": [{"name": p, "opens": o} for p, o in periods],
        "slots": [{"period": p, "operations": {"oats": op}} for p, op in slots],
        **kw,
    }
    return validate(FarmSpec, data, "tiny-farm")


def system(data: dict) -> SystemSpec:
    return validate(SystemSpec, data, "tiny-system")


CC = {"name": "CC", "vehicles": {"count": 1, "battery": {"rated_kwh": 50}},
      "energy_supply": {"kind": "conductive", "chargers": 1, "charger_power_kw": 50}}
DIESEL = {"name": "D", "vehicles": {"count": 1, "powertrain": "diesel"}, "energy_supply": {"kind": "pump"}}


def with_(base: dict, **changes) -> dict:
    """A copy of a system dict with nested changes given as dotted keys: with_(CC, **{'vehicles.count': 2})."""
    import copy

    out = copy.deepcopy(base)
    for path, value in changes.items():
        cur = out
        parts = path.split(".")
        for p in parts[:-1]:
            cur = cur.setdefault(p, {})
        cur[parts[-1]] = value
    return out


def soil_from_mask(mask: np.ndarray) -> SeasonSoil:
    w = Workability(threshold_mm=76.3, mask=mask, next_hour=next_workable_hour(mask))
    work = {"0.85*FC": w, "1.10*FC": w}
    return SeasonSoil(workability=work, tillage=w, ploughing=w, n_hours=mask.size)


@pytest.fixture
def always_workable() -> SeasonSoil:
    return soil_from_mask(np.ones(N_HOURS, dtype=bool))


@pytest.fixture
def dry_season() -> WeatherSeason:
    t = np.full(12, 10.0)
    k = np.full(12, 0.6)
    return WeatherSeason("dry", 2001, "03-16", np.zeros(N_HOURS), t, k, 40.0)


def state_log(result, vehicle: int = 0) -> list[tuple[str, float, float]]:
    s = result.states
    sel = s["vehicle"] == vehicle
    return [(str(st), float(a), float(b)) for st, a, b in zip(s["state"][sel], s["start_h"][sel], s["end_h"][sel])]


def same_record(a, b) -> bool:
    """Two output records hold the same values, bit for bit (NaN equal to NaN)."""
    import dataclasses

    left, right = dataclasses.asdict(a), dataclasses.asdict(b)
    return left.keys() == right.keys() and all(
        left[k] == right[k] or (left[k] != left[k] and right[k] != right[k]) for k in left)


def base_case_with(tmp_path, old: str, new: str):
    """``experiments/uppsala_base.yaml`` with ``old`` replaced by ``new`` once (paths made absolute), written to
    ``tmp_path``: the base case (the ``lagnelov2020`` profile's carry-over runs) with one system changed."""
    from fleetsim.paths import EXPERIMENTS_DIR

    text = (EXPERIMENTS_DIR / "uppsala_base.yaml").read_text()
    text = text.replace("farm: farms/", f"farm: {EXPERIMENTS_DIR.parent}/farms/")
    text = text.replace("weather: weather/", f"weather: {EXPERIMENTS_DIR.parent}/weather/")
    assert old in text
    path = tmp_path / "changed.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def refused_before_it_runs(path, tmp_path) -> str:
    """Plan the experiment at ``path``: it must raise a ConfigError and write nothing; returns the message."""
    from fleetsim.batch import plan_batch
    from fleetsim.exceptions import ConfigError

    out = tmp_path / "out"
    with pytest.raises(ConfigError) as err:
        plan_batch(path, out=out)
    assert not out.exists()
    return str(err.value)
