"""Unit tests of the synthetic weather generator (no observed data needed: they use the committed parameters)."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from fleetsim.exceptions import ConfigError, FleetsimError
from fleetsim.paths import WEATHER_DIR
from fleetsim.weather.dataset import WeatherDataset
from fleetsim.weather.fit import fit_dataset, quantile_table, shrunk_correlation, spells
from fleetsim.weather.generator import GENERATOR_NAME, generate, load_parameters

PARAMS_FILE = WEATHER_DIR / "uppsala" / "generator.yaml"


@pytest.fixture(scope="module")
def params():
    return load_parameters(PARAMS_FILE)


def test_same_seed_gives_identical_seasons(params):
    a, b = generate(params, 3, 42), generate(params, 3, 42)
    for sa, sb in zip(a.seasons, b.seasons):
        assert np.array_equal(sa.precipitation_mm, sb.precipitation_mm)
        assert np.array_equal(sa.air_temperature_c, sb.air_temperature_c, equal_nan=True)
        assert np.array_equal(sa.sunshine_factor, sb.sunshine_factor, equal_nan=True)
        assert sa.heat_index == sb.heat_index


def test_season_k_does_not_depend_on_the_number_of_seasons(params):
    two, five = generate(params, 2, 7), generate(params, 5, 7)
    assert np.array_equal(two.seasons[1].precipitation_mm, five.seasons[1].precipitation_mm)
    assert two.seasons[1].heat_index == five.seasons[1].heat_index


def test_different_seeds_and_seasons_differ(params):
    a, b = generate(params, 2, 1), generate(params, 2, 2)
    assert not np.array_equal(a.seasons[0].precipitation_mm, b.seasons[0].precipitation_mm)
    assert not np.array_equal(a.seasons[0].precipitation_mm, a.seasons[1].precipitation_mm)


def test_amounts_are_on_the_observed_grid(params):
    ds = generate(params, 5, 3)
    p = np.concatenate([s.precipitation_mm for s in ds.seasons])
    assert p.min() >= 0.0
    assert p[p > 0].min() >= 0.1 - 1e-12  # a wet hour holds at least one 0.1 mm step
    assert np.allclose(p * 10, np.round(p * 10), atol=1e-9)  # 0.1 mm resolution like the SMHI series
    assert p.max() <= 100.0  # the dataset's accepted range


def test_season_layout_and_monthly_tables(params):
    ds = generate(params, 3, 11, n_hours=6380)
    assert ds.labels == ["1", "2", "3"]
    s = ds.seasons[0]
    assert s.year is None and s.season_start == "03-16" and s.n_hours == 6380
    # March…October drawn, the other months left to WeatherSeason.hourly_monthly
    assert not np.isnan(s.air_temperature_c[2:10]).any() and np.isnan(s.air_temperature_c[[0, 1, 10, 11]]).all()
    assert not np.isnan(s.sunshine_factor[2:10]).any() and np.isnan(s.sunshine_factor[[0, 1, 10, 11]]).all()
    lo, hi = params.climate.sunshine_factor_bounds
    assert ((s.sunshine_factor[2:10] >= lo) & (s.sunshine_factor[2:10] <= hi)).all()
    # the heat index is at least its March…October part Σ (T/5)^1.514 (the other months only add)
    t = s.air_temperature_c[2:10]
    assert s.heat_index >= np.sum((t[t > 0] / 5) ** 1.514) - 1e-9


def test_metadata_records_provenance(params):
    meta = generate(params, 2, 5).metadata
    assert meta["kind"] == "synthetic" and meta["generator"] == GENERATOR_NAME and meta["seed"] == 5
    assert {"generator_version", "fitted_from", "stations", "licence", "units", "time_zone"} <= set(meta)
    assert "CC BY 4.0" in meta["licence"]
    assert all(len(f["sha256"]) == 64 for f in meta["fitted_from"]["files"].values())


def test_bad_generate_arguments(params):
    with pytest.raises(ConfigError, match="n_seasons"):
        generate(params, 0, 1)
    with pytest.raises(ConfigError, match="seed"):
        generate(params, 1, -1)
    with pytest.raises(ConfigError, match="n_hours"):
        generate(params, 1, 1, n_hours=9000)


def test_yaml_round_trip(params, tmp_path):
    path = params.to_yaml(tmp_path / "g.yaml")
    again = load_parameters(path)
    assert again.to_dict() == params.to_dict()
    a, b = generate(params, 2, 9), generate(again, 2, 9)
    assert np.array_equal(a.seasons[1].precipitation_mm, b.seasons[1].precipitation_mm)


def test_the_parameter_file_stays_small():
    assert PARAMS_FILE.stat().st_size < 16_000  # fitted tables, not the 6380 × 30 observed values


def _write_broken(tmp_path, edit):
    data = yaml.safe_load(PARAMS_FILE.read_text(encoding="utf-8"))
    edit(data)
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["precipitation"]["variability"].pop("season_occurrence_sd"),
         "precipitation.variability.season_occurrence_sd"),
        (lambda d: d["precipitation"]["months"][5]["amount_mm"].pop(), "precipitation.months.5.amount_mm"),
        (lambda d: d["precipitation"]["months"][7]["dry_spell_h"].reverse(), "precipitation.months.7.dry_spell_h"),
        (lambda d: d["monthly_climate"].update(sd="wide"), "monthly_climate.sd"),
        (lambda d: d["heat_index"].update(slope=None), "heat_index.slope"),
        (lambda d: d.update(schema="other/9"), "schema"),
        (lambda d: d["heat_index"].update(slop=1.0), "heat_index.slop"),
        (lambda d: d["precipitation"]["variability"].update(season_correlation="0.5"),
         "precipitation.variability.season_correlation"),
        (lambda d: d["precipitation"]["months"].update({13: d["precipitation"]["months"][5]}),
         "precipitation.months.13"),
        (lambda d: d["monthly_climate"]["correlation"][0].__setitem__(1, 0.9), "monthly_climate.correlation"),
        (lambda d: d["probabilities"].pop(), "probabilities"),
    ],
)  # fmt: skip
def test_bad_parameter_file_names_file_and_field(tmp_path, edit, field):
    path = _write_broken(tmp_path, edit)
    with pytest.raises(ConfigError) as err:
        load_parameters(path)
    assert isinstance(err.value, FleetsimError)
    assert str(path) in str(err.value) and field in str(err.value)


def test_parameter_file_errors_say_value_and_what_is_allowed(tmp_path):
    path = _write_broken(tmp_path, lambda d: d["heat_index"].update(slop=1.0))
    with pytest.raises(ConfigError, match="unknown key"):
        load_parameters(path)
    path = _write_broken(tmp_path, lambda d: d["precipitation"]["variability"].update(season_occurrence_sd=7.0))
    with pytest.raises(ConfigError) as err:
        load_parameters(path)
    assert err.value.field == "precipitation.variability.season_occurrence_sd" and err.value.value == 7.0
    assert "less than or equal to 5" in err.value.allowed
    path = _write_broken(tmp_path, lambda d: d["precipitation"]["months"][5]["dry_spell_h"].append(1e6))
    with pytest.raises(ConfigError) as err:
        load_parameters(path)
    assert err.value.field == "precipitation.months.5.dry_spell_h" and err.value.value == "31 values"


def test_missing_parameter_file(tmp_path):
    with pytest.raises(ConfigError, match="missing.yaml"):
        load_parameters(tmp_path / "missing.yaml")


def test_quantile_table_by_hand():
    # data 1, 1, 2, 4 h: the continuous extension's CDF runs through (0, 0), (1, 0.5), (2, 0.75), flat to
    # (3, 0.75), then (4, 1.0); so Q(0.25) = 0.5, Q(0.5) = 1, Q(0.625) = 1.5, Q(0.875) = 3.5, Q(1) = 4.
    q = quantile_table(np.array([1, 1, 2, 4]), 1.0, [0.0, 0.25, 0.5, 0.625, 0.875, 1.0])
    assert np.allclose(q, [0.0, 0.5, 1.0, 1.5, 3.5, 4.0])
    # 0.1 mm data: 0.1, 0.3 → (0, 0), (0.1, 0.5), flat, (0.2, 0.5), (0.3, 1): Q(0.75) = 0.25
    assert np.allclose(quantile_table(np.array([0.1, 0.3]), 0.1, [0.0, 0.75, 1.0]), [0.0, 0.25, 0.3])


def test_spells_run_lengths():
    starts, lengths, wet = spells(np.array([0, 0, 1, 1, 1, 0, 1]) > 0)
    assert starts.tolist() == [0, 2, 5, 6] and lengths.tolist() == [2, 3, 1, 1]
    assert wet.tolist() == [False, True, False, True]


def test_shrunk_correlation_is_a_correlation_matrix():
    rng = np.random.default_rng(0)
    x = rng.standard_normal((11, 6))
    r, lam = shrunk_correlation(x)
    assert 0.0 <= lam <= 1.0
    assert np.allclose(np.diag(r), 1.0) and np.allclose(r, r.T)
    raw = np.corrcoef(x, rowvar=False)
    off = ~np.eye(6, dtype=bool)
    assert np.allclose(r[off], (1 - lam) * raw[off])  # shrinks every off-diagonal entry by the same factor


def test_fit_recovers_what_it_was_fitted_to(params):
    """Fit to 30 synthetic seasons (a stand-in for the record) with a tiny calibration; checks the plumbing."""
    source = generate(params, 30, 123)
    fitted = fit_dataset(source, calibration_seasons=30, calibration_iterations=2)
    # monthly temperature means are the sample means of the source (direct estimates)
    t = np.vstack([s.air_temperature_c for s in source.seasons])[:, 2:10]
    assert np.allclose(fitted.climate.temperature_mean_c, t.mean(axis=0))
    again = generate(fitted, 30, 5)
    p_src = np.mean([s.precipitation_mm.sum() for s in source.seasons])
    p_new = np.mean([s.precipitation_mm.sum() for s in again.seasons])
    # season totals: CV ≈ 0.2, so each 30-season mean has SE ≈ 3.7 %; 15 % is 2.9 SE of the difference
    assert abs(p_new / p_src - 1) < 0.15


def test_bundled_dataset_is_the_generator_output():
    """weather/uppsala/ = generate(generator.yaml, 30, seed recorded in its metadata), bit for bit."""
    bundled = WeatherDataset.load(WEATHER_DIR / "uppsala")
    meta = bundled.metadata
    assert meta["kind"] == "synthetic" and len(bundled.seasons) == 30
    again = generate(load_parameters(PARAMS_FILE), 30, int(meta["seed"]))
    for a, b in zip(bundled.seasons, again.seasons):
        assert np.array_equal(a.precipitation_mm, b.precipitation_mm)
        assert np.allclose(a.air_temperature_c, b.air_temperature_c, equal_nan=True)
        assert np.isclose(a.heat_index, b.heat_index)
