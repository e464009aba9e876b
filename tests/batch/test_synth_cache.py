"""Seasons generated on the fly from a synthetic dataset's generator, cached (SPEC §4.2, §13)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from .batch_helpers import SUNSHINE_FACTOR, TEMPERATURE_C, write_experiment

import fleetsim.weather.generator as generator
from fleetsim.batch import plan_batch, run_batch
from fleetsim.batch.synth_cache import select_weather
from fleetsim.exceptions import ConfigError
from fleetsim.weather.dataset import WeatherDataset, WeatherSeason, thornthwaite_heat_index
from fleetsim.weather.fit import fit_dataset

N_HOURS = 2000
SEED = 11


@pytest.fixture(scope="module")
def synthetic_weather(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 2-season synthetic dataset with its generator parameters (fitted to 4 random-rain seasons)."""
    rng = np.random.default_rng(5)
    observed = []
    for i in range(4):
        rain = np.where(rng.random(N_HOURS) < 0.08, np.round(rng.uniform(0.1, 2.0, N_HOURS), 1), 0.0)
        temp = np.array(TEMPERATURE_C) + rng.normal(0, 1, 12)
        sun = np.clip(np.array(SUNSHINE_FACTOR) + rng.normal(0, 0.05, 12), 0.05, 1.0)
        observed.append(WeatherSeason(str(2001 + i), 2001 + i, "03-16", rain, temp, sun, thornthwaite_heat_index(temp)))
    params = fit_dataset(WeatherDataset("obs", tuple(observed)), calibration_seasons=10, calibration_iterations=1)
    # A correlation matrix of 16 monthly values from 4 seasons, rounded to 4 digits in the YAML, need not stay
    # positive semi-definite: use independent months (the batch machinery does not care about the climate).
    k = len(params.climate.correlation)
    identity = tuple(tuple(1.0 if i == j else 0.0 for j in range(k)) for i in range(k))
    params = replace(params, climate=replace(params.climate, correlation=identity))
    folder = tmp_path_factory.mktemp("synthetic") / "synth"
    generator.generate(params, 2, SEED, n_hours=N_HOURS, name="synth").save(folder)
    params.to_yaml(folder / "generator.yaml")
    return folder


def test_more_seasons_than_bundled_are_generated_once(
    synthetic_weather: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("FLEETSIM_CACHE_DIR", str(tmp_path / "cache"))
    bundled = WeatherDataset.load(synthetic_weather)
    sel = select_weather(synthetic_weather, 4, file="exp.yaml")
    assert sel.generated and sel.labels == ["1", "2", "3", "4"]
    assert sel.folder.parent == tmp_path / "cache" / "weather"
    # season k comes from its own child seed: the first two are the bundled ones
    for (_, made), old in zip(sel.seasons[:2], bundled.seasons):
        np.testing.assert_array_equal(made.precipitation_mm, old.precipitation_mm)

    def must_not_run(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise AssertionError("the cached seasons should be reused")

    monkeypatch.setattr(generator, "generate", must_not_run)
    again = select_weather(synthetic_weather, 4, file="exp.yaml")
    assert again.content_hash == sel.content_hash
    fewer = select_weather(synthetic_weather, 2, file="exp.yaml")  # within the dataset: no generation
    assert not fewer.generated and fewer.labels == ["1", "2"]


def test_an_experiment_over_generated_seasons(synthetic_weather: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FLEETSIM_CACHE_DIR", str(tmp_path / "cache"))
    systems = """\
systems:
  - name: Diesel
    vehicles: {count: 1, powertrain: diesel, power_kw: 50, diesel: {tank_l: 130}}
    energy_supply: {kind: pump, flow_l_per_min: 50}
"""
    path = write_experiment(tmp_path, synthetic_weather, "seasons: 5\nreplicates: 2\n", systems=systems)
    outcome = run_batch(plan_batch(path, out=tmp_path / "out"), executor="serial")
    runs = pd.read_parquet(tmp_path / "out" / "runs.parquet")
    assert list(runs["season"]) == [s for s in "12345" for _ in range(2)]
    assert outcome.manifest["weather"]["generated"] is True
    assert outcome.summary.loc[0, "n_seasons"] == 5 and outcome.summary.loc[0, "n_runs"] == 10


def test_no_generator_parameters(synthetic_weather: Path, tmp_path: Path) -> None:
    ds = WeatherDataset.load(synthetic_weather)
    bare = tmp_path / "bare"
    ds.save(bare)  # the seasons and metadata, without generator.yaml
    with pytest.raises(ConfigError) as err:
        select_weather(bare, 10, file="exp.yaml")
    assert err.value.field == "seasons" and "generator.yaml" in str(err.value)


def test_a_number_on_an_observed_dataset_is_a_year(tiny_weather: Path) -> None:
    sel = select_weather(tiny_weather, 2002, file="exp.yaml")
    assert sel.labels == ["2002"] and [i for i, _ in sel.seasons] == [1]
