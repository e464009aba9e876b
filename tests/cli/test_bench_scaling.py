"""`fleetsim bench --scaling`: the cost-against-work rows, the events-per-replenishment fit, the table and the
figure (no timing is asserted; the fixed-sweep part, three batch runs, is left to the bench itself)."""

from __future__ import annotations

import pytest

from fleetsim.bench.scaling import SCALING_PARAMETERS, bench_work, draw_scaling, format_scaling
from fleetsim.bench.scaling import _fit as fit
from fleetsim.cli import main


@pytest.fixture(scope="module")
def work_rows():
    return bench_work(n_seasons=1)


def test_work_rows_cover_every_value_of_each_parameter(work_rows):
    by = {(r["system"], r["parameter"]): [] for r in work_rows}
    for r in work_rows:
        by[(r["system"], r["parameter"])].append(r["value"])
        assert r["events"] > 0 and r["replenishments"] > 0 and r["norm_tmo"] > 0 and r["ms_median"] > 0
    assert by[("CC", "N_V")] == [1, 2, 3, 4, 5]
    assert by[("BES", "E_R [kWh]")] == [25, 50, 75, 100, 150]
    assert by[("CC", "P_C [kW]")] == [10, 25, 50, 75, 100]
    assert {p for _, p in by} == set(SCALING_PARAMETERS.values())


def test_events_grow_with_the_replenishments(work_rows):
    # a smaller battery charges more often: more replenishments and more events per scenario-year
    cc = {r["value"]: r for r in work_rows if r["system"] == "CC" and r["parameter"] == "E_R [kWh]"}
    assert cc[25]["replenishments"] > cc[50]["replenishments"] > cc[150]["replenishments"]
    assert cc[25]["events"] > cc[50]["events"] > cc[150]["events"]
    f = fit(work_rows, "CC")
    assert f["slope"] > 1.0 and f["r2"] > 0.9


def test_table_and_figure(work_rows, tmp_path):
    fig = {"scaling_seasons": 1, "scaling_work": work_rows,
           "events_per_replenishment": {s: fit(work_rows, s) for s in ("CC", "BES")},
           "scaling_workers": [{"executor": "serial", "workers": 1, "scenario_years": 10, "wall_s": 2.0, "wall_s_norm": 1.0},
                               {"executor": "local", "workers": 2, "scenario_years": 10, "wall_s": 1.2, "wall_s_norm": 0.6}]}
    text = format_scaling(fig)
    assert "| CC | N_V | 5 |" in text and "events per replenishment" in text and "| local | 2 | 10 | 1.2 | 0.6 |" in text
    path = draw_scaling(fig, tmp_path / "scaling.png")
    assert path.stat().st_size > 10_000


def test_figure_needs_scaling(tmp_path, capsys):
    assert main(["bench", "--figure", str(tmp_path / "x.png")]) == 2
    assert "--scaling" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
