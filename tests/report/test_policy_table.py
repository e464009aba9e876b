"""policies.csv (issue 12): policies varied one at a time are compared per season with the study's policy."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from fleetsim.report.policies import METRICS, bootstrap_interval, policy_table


@pytest.fixture(scope="module")
def policy_results(tmp_path_factory):
    from fleetsim.batch import plan_batch, run_batch
    from fleetsim.config.experiment import Experiment, load_experiment
    from fleetsim.paths import EXPERIMENTS_DIR
    from fleetsim.report import Results

    exp = load_experiment(EXPERIMENTS_DIR / "policies.yaml")
    spec = exp.spec.model_copy(update={"systems": tuple(s for s in exp.spec.systems if s.name in ("CC", "BES*"))})
    exp = Experiment(spec, exp.path, exp.farm, exp.farm_path, exp.weather_path)
    out = tmp_path_factory.mktemp("policies") / "out"
    run_batch(plan_batch(exp, out=out, seasons="1-3", resume=False), executor="serial")
    return Results.open(out)


def test_each_variant_is_paired_season_by_season_with_the_study_policy(policy_results):
    table = policy_table(policy_results)
    dispatch = table[table["path"] == "dispatch"]
    charging = table[table["path"] == "charging.kind"]
    assert list(dispatch["system"]) == ["CC", "BES*"] and set(dispatch["variant"]) == {"split_fields"}
    assert (dispatch["reference"] == "slot_then_field").all() and (charging["reference"] == "profile").all()
    assert set(charging["variant"]) == {"proportional", "opportunistic"} and (table["n_pairs"] == 3).all()
    runs = policy_results.ok
    for _, row in table.iterrows():
        other = "charging.kind" if row["path"] == "dispatch" else "dispatch"
        mine = runs[(runs["system"] == row["system"]) & runs[other].isna()]
        ref = mine[mine[row["path"]] == row["reference"]].set_index("season")
        var = mine[mine[row["path"]] == row["variant"]].set_index("season")
        for m in METRICS:
            d = (var[m] - ref[m]).dropna()
            assert row[f"d_{m}_mean"] == pytest.approx(d.mean(), abs=1e-12)
            assert row[f"d_{m}_median"] == pytest.approx(d.median(), abs=1e-12)
            assert row[f"d_{m}_lo"] <= row[f"d_{m}_mean"] + 1e-12 <= row[f"d_{m}_hi"] + 2e-12
        assert 0.0 <= row["complete_variant"] <= 1.0


def test_the_report_writes_policies_csv_and_the_same_table_twice(policy_results):
    from fleetsim.report import make_report

    make_report(policy_results.out_dir)
    first = pd.read_csv(policy_results.out_dir / "policies.csv")
    make_report(policy_results.out_dir)
    assert first.equals(pd.read_csv(policy_results.out_dir / "policies.csv"))  # a fixed bootstrap seed


def test_bootstrap_interval_covers_the_mean_and_needs_two_values():
    rng = np.random.default_rng(0)
    d = np.array([1.0, 2.0, 3.0, 4.0])
    lo, hi = bootstrap_interval(d, rng)
    assert 1.0 <= lo <= d.mean() <= hi <= 4.0
    assert all(np.isnan(bootstrap_interval(np.array([1.0]), rng)))
    assert bootstrap_interval(np.full(5, 2.0), rng) == (2.0, 2.0)


def test_no_policy_table_for_other_experiments(tmp_path):
    from fleetsim.report.policies import write_policy_table
    from fleetsim.report.results import Results

    res = Results(out_dir=tmp_path, runs=pd.DataFrame({"status": ["ok"], "system": ["CC"]}), manifest={},
                  experiment="x", systems=("CC",), swept=(), mode="none")
    assert policy_table(res).empty and write_policy_table(res) == [] and not (tmp_path / "policies.csv").exists()
