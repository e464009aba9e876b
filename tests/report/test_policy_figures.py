"""The policy figures (issue 12): T_spring and the time split per system and policy variant, on a tiny folder whose
numbers are known (fake_results.write_policy_results)."""

from __future__ import annotations

import numpy as np
import pytest
from fake_results import write_policy_results

from fleetsim.report import Results, make_report
from fleetsim.report.fig_policies import (
    SERVICE_LABEL,
    STUDY_LABEL,
    fig_policy_t_spring,
    fig_policy_time_split,
    mean_split_days,
    policy_variants,
    vehicle_rows,
)
from fleetsim.report.policies import base_point_rows

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
#: The boxes and bars of the tiny folder: per system the study's policy and its two variants, then two compare pairs.
LABELS = [STUDY_LABEL, "dispatch: split_fields", "charging.kind: opportunistic"] * 3 + ["CC", "CC2", "CC", "BES"]
GROUPS = ["CC"] * 3 + ["CC2"] * 3 + ["BES"] * 3 + ["CC2 vs CC"] * 2 + ["BES vs CC"] * 2


@pytest.fixture
def tiny(tmp_path) -> Results:
    write_policy_results(tmp_path / "policies", {"CC2": "CC", "BES": "CC"})
    return Results.open(tmp_path / "policies")


def test_variants_are_the_study_policy_first_then_the_variants_then_the_compare_pairs(tiny):
    variants = policy_variants(tiny)
    assert [v.label for v in variants] == LABELS and [v.group for v in variants] == GROUPS
    assert [v.reference for v in variants] == [True, False, False] * 3 + [True, False] * 2
    assert all(len(v.rows) == 3 for v in variants)  # one run per season, the base case not twice


def test_make_report_writes_both_policy_figures(tiny):
    written = make_report(tiny.out_dir)
    names = {p.name for p in written}
    assert {"policies.csv", "policy_t_spring.png", "policy_time_split.png"} <= names
    for p in written:
        if p.name.startswith("policy_"):
            assert p.parent == tiny.out_dir / "figures" and p.read_bytes()[:8] == PNG_MAGIC


def test_no_policy_figures_without_policy_rows(loaded, tmp_path):
    for kind in ("base", "one_at_a_time", "factorial"):
        assert fig_policy_t_spring(loaded[kind]) is None and fig_policy_time_split(loaded[kind]) is None
    write_policy_results(tmp_path / "plain")  # a policy sweep, no compare: the figures without the pairs
    fig = fig_policy_t_spring(Results.open(tmp_path / "plain"))
    assert fig is not None
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == LABELS[:9]


def test_t_spring_boxes_hold_one_point_per_season(tiny):
    fig = fig_policy_t_spring(tiny)
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == LABELS
    groups = [t.get_text() for t in ax.texts]
    assert groups == ["CC", "CC2", "BES", "CC2\nvs CC", "BES\nvs CC"]
    # the first scatter: CC under the study's policy, T_spring = T_D / 4 of the dispatch base runs (not the
    # charging.kind: profile runs, 0.5 d longer)
    points = ax.collections[0].get_offsets()[:, 1]
    assert sorted(points.tolist()) == pytest.approx([25.0, 27.5, 30.0])


def test_the_time_split_keeps_service_vehicles_apart(tiny):
    bes = vehicle_rows(tiny, base_point_rows(tiny, "BES"))
    assert len(bes) == 9 and (bes["vehicle"] == -1).sum() == 3  # 3 seasons × (2 tractors + 1 service vehicle)
    tractors = mean_split_days(bes[bes["vehicle"] >= 0])
    service = mean_split_days(bes[bes["vehicle"] < 0])
    assert tractors["field_work"] == pytest.approx(30.0) and tractors["charge"] == pytest.approx(2.0)
    assert service["transport"] == pytest.approx(40.0) and service["field_work"] == 0.0
    fig = fig_policy_time_split(tiny)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels.count(f"{STUDY_LABEL}: {SERVICE_LABEL}") == 1  # BES's own group
    assert sum(SERVICE_LABEL in lab for lab in labels) == 4  # BES's three variants and BES in "BES vs CC"
    widths = np.array([p.get_width() for p in ax.patches])
    # field work: 30 d on every tractor bar (13), never averaged with a service vehicle's 0 d (that would be 20 d)
    assert int(np.isclose(widths, 30.0).sum()) == 13 and not np.isclose(widths, 20.0).any()
    assert int(np.isclose(widths, 40.0).sum()) == 4  # the service vehicles' transport


def test_compare_pairs_alone_give_the_table_and_the_t_spring_figure(tmp_path):
    import json

    from fake_results import write_fake_results

    from fleetsim.report.policies import policy_table

    runs = write_fake_results(tmp_path / "base", "base", n_seasons=4, n_errors=0)
    manifest = json.loads((tmp_path / "base" / "manifest.json").read_text())
    (tmp_path / "base" / "manifest.json").write_text(json.dumps({**manifest, "compare": {"BES": "CC"}}))
    res = Results.open(tmp_path / "base")
    table = policy_table(res)
    assert list(table["path"]) == ["system"] and table["n_pairs"].tolist() == [4]
    by_season = runs.set_index(["system", "season"])["t_d_days"]
    expected = (by_season["BES"] - by_season["CC"]).mean()
    assert table["d_t_d_days_mean"].iloc[0] == pytest.approx(expected)
    assert np.isnan(table["d_charger_utilisation_mean"].iloc[0])  # no supplies in this manifest: N_C unknown
    fig = fig_policy_t_spring(res)
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["CC", "BES"]
    assert fig_policy_time_split(res) is None  # no vehicles.parquet in this folder
