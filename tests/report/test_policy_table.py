"""policies.csv (issue 12): policies varied one at a time are compared per season with the study's policy."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from fleetsim.report.policies import (
    METRICS,
    bootstrap_interval,
    policy_table,
    with_utilisation,
)


@pytest.fixture(scope="module")
def policy_results(tmp_path_factory):
    from fleetsim.batch import plan_batch, run_batch
    from fleetsim.config.experiment import Experiment, load_experiment
    from fleetsim.paths import EXPERIMENTS_DIR
    from fleetsim.report import Results

    exp = load_experiment(EXPERIMENTS_DIR / "policies.yaml")
    spec = exp.spec.model_copy(update={"systems": tuple(s for s in exp.spec.systems if s.name in ("CC", "BES*")),
                                       "compare": {"BES*": "CC"}})
    exp = Experiment(spec, exp.path, exp.farm, exp.farm_path, exp.weather_path)
    out = tmp_path_factory.mktemp("policies") / "out"
    run_batch(plan_batch(exp, out=out, seasons="1-3", resume=False), executor="serial")
    return Results.open(out)


def test_each_variant_is_paired_season_by_season_with_the_study_policy(policy_results):
    from fleetsim.config.experiment import load_experiment_spec
    from fleetsim.paths import EXPERIMENTS_DIR

    swept = load_experiment_spec(EXPERIMENTS_DIR / "policies.yaml")[0].sweep.parameters
    table = policy_table(policy_results)
    dispatch = table[table["path"] == "dispatch"]
    charging = table[table["path"] == "charging.kind"]
    assert list(dispatch["system"]) == ["CC", "BES*"]
    assert set(dispatch["variant"]) == set(swept["dispatch"].values) - {"slot_then_field"}
    assert (dispatch["reference"] == "slot_then_field").all() and (charging["reference"] == "profile").all()
    assert set(charging["variant"]) == set(swept["charging.kind"].values) - {"profile"}
    assert (table["n_pairs"] == 3).all()
    runs = with_utilisation(policy_results, policy_results.ok)
    assert runs.loc[runs["system"] == "CC", "charger_utilisation"].between(0.0, 1.0).all()
    assert runs.loc[runs["system"] == "BES*", "charger_utilisation"].isna().all()  # battery exchange
    # the compare pair: BES* − CC at their base (the study's dispatch and charging: the dispatch sweep's base runs)
    [pair] = table[table["path"] == "system"].to_dict("records")
    assert (pair["system"], pair["reference"], pair["variant"]) == ("BES*", "CC", "BES*")
    base = runs[(runs["dispatch"] == "slot_then_field")].set_index(["system", "season"])["t_d_days"]
    assert pair["d_t_d_days_mean"] == pytest.approx((base["BES*"] - base["CC"]).mean(), abs=1e-12)
    assert np.isnan(pair["d_charger_utilisation_mean"])
    for _, row in table[table["path"] != "system"].iterrows():
        other = "charging.kind" if row["path"] == "dispatch" else "dispatch"
        mine = runs[(runs["system"] == row["system"]) & runs[other].isna()]
        ref = mine[mine[row["path"]] == row["reference"]].set_index("season")
        var = mine[mine[row["path"]] == row["variant"]].set_index("season")
        for m in METRICS:
            d = (var[m] - ref[m]).dropna()
            if d.empty:  # the utilisation of battery exchange
                assert m == "charger_utilisation" and np.isnan(row[f"d_{m}_mean"])
                continue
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


# --------------------------------------------------------------------------- a tiny hand-computed folder
@pytest.fixture
def tiny(tmp_path):
    from fake_results import write_policy_results

    from fleetsim.report import Results

    write_policy_results(tmp_path / "policies", {"CC2": "CC", "BES": "CC"})
    return Results.open(tmp_path / "policies")


def test_results_read_the_compare_pairs_and_the_supplies_from_the_manifest(tiny, tmp_path):
    from fake_results import POLICY_SUPPLIES, write_policy_results

    from fleetsim.report import Results

    assert tiny.compare == {"CC2": "CC", "BES": "CC"} and tiny.supplies == POLICY_SUPPLIES
    write_policy_results(tmp_path / "plain")
    assert Results.open(tmp_path / "plain").compare == {}


def test_the_base_point_is_one_run_per_season_the_first_swept_path_s(tiny):
    from fleetsim.report.policies import base_point_rows

    # the base case is run twice (dispatch: slot_then_field; charging.kind: profile, 0.5 d longer here)
    rows = base_point_rows(tiny, "CC")
    assert list(rows["season"]) == ["1", "2", "3"] and (rows["dispatch"] == "slot_then_field").all()
    assert list(rows["t_d_days"]) == [100.0, 110.0, 120.0]


def test_compare_rows_pair_two_systems_at_their_base_season_by_season(tiny):
    table = policy_table(tiny)
    pairs = table[table["path"] == "system"]
    assert list(pairs["system"]) == ["CC2", "BES"] and list(pairs["variant"]) == ["CC2", "BES"]
    assert list(pairs["reference"]) == ["CC", "CC"] and list(pairs["n_pairs"]) == [3, 3]
    cc2, bes = pairs.iloc[0], pairs.iloc[1]
    # T_D: CC2 (90, 105, 111) − CC (100, 110, 120) = (−10, −5, −9)
    assert cc2["d_t_d_days_mean"] == pytest.approx(-8.0) and cc2["d_t_d_days_median"] == pytest.approx(-9.0)
    assert cc2["d_t_spring_days_mean"] == pytest.approx(-2.0)  # T_D / 4
    assert cc2["d_grid_energy_kwh_mean"] == pytest.approx(-80.0)  # 10 T_D
    assert cc2["d_transport_days_mean"] == 0.0 and cc2["d_charge_queue_days_mean"] == 0.0
    # U: CC 2 · (20, 22, 24) / (1 · (100, 110, 120)) = 0.4; CC2 2 · (18, 21, 22.2) / (2 · (90, 105, 111)) = 0.2
    for stat in ("mean", "median", "lo", "hi"):
        assert cc2[f"d_charger_utilisation_{stat}"] == pytest.approx(-0.2)
    assert cc2["complete_reference"] == 1.0 and cc2["complete_variant"] == pytest.approx(2 / 3)
    # BES (95, 100, 118) − CC: (−5, −10, −2); no utilisation for battery exchange
    assert bes["d_t_d_days_mean"] == pytest.approx(-17 / 3) and bes["d_t_d_days_median"] == pytest.approx(-5.0)
    assert np.isnan(bes["d_charger_utilisation_mean"]) and np.isnan(bes["d_charger_utilisation_lo"])


def test_policy_rows_carry_the_utilisation_and_no_compare_rows_without_pairs(tiny, tmp_path):
    from fake_results import write_policy_results

    from fleetsim.report import Results

    table = policy_table(tiny)
    row = table[(table["system"] == "CC") & (table["variant"] == "split_fields")].iloc[0]
    assert row["d_t_d_days_mean"] == pytest.approx(-3.0)
    # split_fields: T_D 3 d shorter, the same charge days: 2 c / (T_D − 3) − 2 c / T_D
    expected = np.mean([2 * c / (t - 3.0) - 2 * c / t for c, t in ((20, 100), (22, 110), (24, 120))])
    assert row["d_charger_utilisation_mean"] == pytest.approx(expected)
    opportunistic = table[(table["system"] == "CC") & (table["variant"] == "opportunistic")].iloc[0]
    assert opportunistic["d_t_d_days_mean"] == pytest.approx(-1.5)  # against its own path's profile runs
    write_policy_results(tmp_path / "plain")
    plain = policy_table(Results.open(tmp_path / "plain"))
    assert len(plain) == 6 and "system" not in set(plain["path"])


def test_charger_utilisation_by_hand_from_the_manifest_or_the_swept_counts(tmp_path):
    from fleetsim.report.policies import charger_utilisation
    from fleetsim.report.results import Results

    runs = pd.DataFrame({
        "system": ["CC", "CC", "CC", "BES", "other"],
        "vehicles.count": [None, None, 3, None, None],
        "energy_supply.chargers": [None, 4, None, None, None],
        "charge_days": [10.0] * 5,
        "t_d_days": [50.0] * 5,
        "status": ["ok"] * 5,
    })
    supplies = {"CC": {"kind": "conductive", "chargers": 1, "vehicles": 2},
                "BES": {"kind": "battery_exchange", "chargers": 1, "vehicles": 2}}
    res = Results(out_dir=tmp_path, runs=runs, manifest={}, experiment="x", systems=("CC", "BES", "other"),
                  swept=("vehicles.count", "energy_supply.chargers"), mode="one_at_a_time", supplies=supplies)
    u = charger_utilisation(res, runs)
    # 10 d · N_V / (N_C · 50 d): (2, 1) → 0.4, N_C = 4 → 0.1, N_V = 3 → 0.6; battery exchange and unknown: NaN
    assert u.iloc[:3].tolist() == pytest.approx([0.4, 0.1, 0.6])
    assert u.iloc[3:].isna().all()
