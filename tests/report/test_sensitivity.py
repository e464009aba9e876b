"""Global sensitivity (issue 13, part 4): SALib's indices on the Ishigami function against their published values,
an inert input with index 0, and an analysis run end to end through the batch engine."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

from fleetsim.cli import main
from fleetsim.config.analysis import AnalysisSpec, analysis_sample
from fleetsim.paths import FARMS_DIR, WEATHER_DIR
from fleetsim.report.sensitivity import morris_indices, sobol_indices

#: The Ishigami function's indices (a = 7, b = 0.1), as SALib's documentation and Saltelli et al. (2008) give them
ISHIGAMI_S1 = (0.3139, 0.4424, 0.0)
ISHIGAMI_ST = (0.5576, 0.4424, 0.2437)


def _ishigami_spec(method: str, samples: int) -> AnalysisSpec:
    # x4 is a dummy: the function ignores it
    return AnalysisSpec(method=method, samples=samples,
                        parameters={f"x{i}": {"low": -np.pi, "high": np.pi} for i in (1, 2, 3, 4)})


def _ishigami(x: np.ndarray) -> np.ndarray:
    from SALib.test_functions import Ishigami

    return Ishigami.evaluate(x[:, :3])


def test_sobol_indices_of_the_ishigami_function():
    """N = 1024 (6,144 evaluations): each estimate lies within its own 95 % bootstrap half-width of the published
    value (SALib's S1_conf, ST_conf at a fixed seed: 0.03-0.08); the dummy input's indices are exactly 0."""
    spec = _ishigami_spec("sobol", 1024)
    x = analysis_sample(spec)
    assert x.shape == (1024 * (4 + 2), 4)
    ix = sobol_indices(spec.problem(), _ishigami(x), spec.seed)
    for j in range(3):
        assert abs(ix["S1"][j] - ISHIGAMI_S1[j]) <= ix["S1_conf"][j]
        assert abs(ix["ST"][j] - ISHIGAMI_ST[j]) <= ix["ST_conf"][j]
    assert ix["S1"][3] == 0.0 and ix["ST"][3] == 0.0  # an input that does not affect the output


def test_morris_screening_of_the_ishigami_function():
    spec = _ishigami_spec("morris", 50)
    x = analysis_sample(spec)
    ix = morris_indices(spec.problem(), x, _ishigami(x), spec.levels, spec.seed)
    assert ix["mu_star"][3] == 0.0 and ix["sigma"][3] == 0.0  # the dummy has no elementary effect
    assert np.all(ix["mu_star"][:3] > 1.0)
    # x3 acts only through its interaction with x1 (b x3⁴ sin x1): its signed mean effect is near 0, μ* is not
    assert abs(ix["mu"][2]) < 0.1 * ix["mu_star"][2]


def test_whole_number_inputs_are_rounded_and_the_sample_is_deterministic():
    spec = AnalysisSpec(method="sobol", samples=8, parameters={"vehicles.count": {"low": 1, "high": 4, "integer": True},
                                                               "energy_supply.charger_power_kw": {"low": 10, "high": 100}})
    x = analysis_sample(spec)
    assert np.all(x[:, 0] == np.round(x[:, 0])) and x[:, 0].min() >= 1 and x[:, 0].max() <= 4
    assert np.array_equal(x, analysis_sample(spec))


def test_an_analysis_runs_through_the_batch_and_writes_its_indices(tmp_path):
    exp = {
        "name": "sa", "farm": str(FARMS_DIR / "uppsala_200ha.yaml"), "weather": str(WEATHER_DIR / "uppsala"),
        "seasons": 1, "model_profile": "lagnelov2020",
        "systems": [
            {"name": "CC", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
             "energy_supply": {"kind": "conductive", "chargers": 1, "charger_power_kw": 50}},
            {"name": "BES", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
             "energy_supply": {"kind": "battery_exchange", "chargers": 1, "charger_power_kw": 50,
                               "additional_batteries": 1, "swap_time_min": 10}},
        ],
        "analysis": {"method": "sobol", "samples": 4, "outputs": ["t_d_days", "grid_energy_kwh"],
                     "parameters": {"energy_supply.charger_power_kw": {"low": 20, "high": 80},
                                    "energy_supply.swap_time_min": {"low": 5, "high": 30}}},
    }
    path = tmp_path / "sa.yaml"
    path.write_text(yaml.safe_dump(exp, sort_keys=False))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet", "--workers", "1"]) == 0
    runs = pd.read_parquet(out / "runs.parquet")
    assert len(runs) == 2 * 4 * (2 + 2)  # two systems × N (D + 2) sample rows × one season
    assert runs.loc[runs.system == "CC", "energy_supply.swap_time_min"].isna().all()  # (not a CC path)
    table = pd.read_parquet(out / "sobol.parquet")
    assert set(table.columns) == {"system", "output", "parameter", "S1", "S1_conf", "ST", "ST_conf"}
    assert len(table) == 2 * 2 * 2
    cc_swap = table[(table.system == "CC") & (table.parameter == "energy_supply.swap_time_min")]
    assert (cc_swap["ST"] == 0.0).all() and (cc_swap["S1"] == 0.0).all()  # CC has no swap: no effect at all
    cc_power = table[(table.system == "CC") & (table.parameter == "energy_supply.charger_power_kw")
                     & (table.output == "t_d_days")]
    assert float(cc_power["ST"].iloc[0]) > 0.0
    assert (out / "figures" / "sensitivity.png").is_file()


@pytest.mark.parametrize(("change", "needle"), [
    (lambda e: e["analysis"]["parameters"]["energy_supply.charger_power_kw"].update(low=90), "below high"),
    (lambda e: e.update(sweep={"parameters": {"vehicles.count": [1, 2]}}), "a sweep or an analysis"),
    (lambda e: e["analysis"].update(method="fast"), "analysis.method"),
    (lambda e: e["analysis"]["parameters"].update({"vehicles.wings": {"low": 1, "high": 2}}), "vehicles.wings"),
])
def test_a_bad_analysis_is_refused_before_it_runs(tmp_path, capsys, change, needle):
    exp = {"name": "sa", "farm": str(FARMS_DIR / "uppsala_200ha.yaml"), "weather": str(WEATHER_DIR / "uppsala"),
           "systems": [{"name": "CC", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
                        "energy_supply": {"kind": "conductive", "chargers": 1, "charger_power_kw": 50}}],
           "analysis": {"method": "sobol", "samples": 4,
                        "parameters": {"energy_supply.charger_power_kw": {"low": 20, "high": 80}}}}
    change(exp)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(exp, sort_keys=False))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 2
    assert needle in capsys.readouterr().err
    assert not out.exists()
