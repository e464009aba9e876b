"""The numbers the figures are drawn from, on tables small enough to work out by hand."""

from __future__ import annotations

import math
from itertools import product
from pathlib import Path

import pandas as pd
import pytest

from fleetsim.report import base_summary, load_results
from fleetsim.report.tables import season_means, spread, step_gains, sweep_stats

PC, NV = "energy_supply.charger_power_kw", "vehicles.count"


def _write(tmp_path: Path, records: list[dict]) -> Path:
    runs = pd.DataFrame.from_records(records)
    runs.to_parquet(tmp_path / "runs.parquet")
    return tmp_path


def test_season_means_over_replicates() -> None:
    rows = pd.DataFrame({"system": ["CC"] * 4, "season": [1, 1, 2, 2], "replicate": [0, 1, 0, 1],
                         "t_d_days": [10.0, 20.0, 30.0, 50.0]})
    per = season_means(rows, ["t_d_days", "not_a_column"], by=["system"])
    # season 1: (10 + 20) / 2 = 15; season 2: (30 + 50) / 2 = 40
    assert per["t_d_days"].tolist() == [15.0, 40.0]
    assert list(per.columns) == ["system", "season", "t_d_days"]


def test_spread() -> None:
    # [1, 2, 3, 4]: mean 2.5, median 2.5; linear quartiles at positions 0.75 and 2.25 → 1.75 and 3.25
    assert spread(pd.Series([4.0, 1.0, float("nan"), 3.0, 2.0])) == (2.5, 2.5, 1.75, 3.25)
    assert all(math.isnan(v) for v in spread(pd.Series([], dtype=float)))


def _factorial(tmp_path: Path) -> Path:
    # T_D = 100 − 10 N_V − P_C / 10 + season, for N_V ∈ {1, 2, 4}, P_C ∈ {10, 50}, seasons 1, 2; and a diesel
    # reference with N_V only, T_D = 60 − 5 N_V.
    records = []
    for nv, pc, season in product([1, 2, 4], [10.0, 50.0], [1, 2]):
        records.append({"system": "CC", PC: pc, NV: nv, "season": season, "replicate": 0, "status": "ok",
                        "complete": True, "t_d_days": 100 - 10 * nv - pc / 10 + season, "t_spring_days": 30.0})
    for nv, season in product([1, 2, 4], [1, 2]):
        records.append({"system": "Diesel", PC: None, NV: nv, "season": season, "replicate": 0, "status": "ok",
                        "complete": True, "t_d_days": 60.0 - 5 * nv, "t_spring_days": 20.0})
    return _write(tmp_path, records)


def test_sweep_stats_factorial_averages_other_parameters(tmp_path: Path) -> None:
    res = load_results(_factorial(tmp_path))
    assert res.mode == "factorial"
    stats = sweep_stats(res, "CC", NV)
    # N_V = 1: season 1 mean over P_C = (100 − 10 − 1 + 1 + 100 − 10 − 5 + 1) / 2 = 88; season 2: 89 → mean 88.5
    assert stats[NV].tolist() == [1, 2, 4]
    assert stats["mean"].tolist() == pytest.approx([88.5, 78.5, 58.5])
    # quartiles of the two seasons (88, 89): 88.25 and 88.75
    assert stats.loc[0, ["q1", "q3"]].tolist() == pytest.approx([88.25, 88.75])
    assert stats["n_seasons"].tolist() == [2, 2, 2]


def test_step_gains_are_paired_differences(tmp_path: Path) -> None:
    res = load_results(_factorial(tmp_path))
    # CC: each step of N_V saves 10 days per vehicle added: 1→2 saves 10, 2→4 saves 20 (same P_C and season)
    assert step_gains(res, "CC", NV, [1, 2, 4]) == pytest.approx([10.0, 20.0])
    # P_C 10 → 50 saves (50 − 10) / 10 = 4 days
    assert step_gains(res, "CC", PC, [10.0, 50.0]) == pytest.approx([4.0])
    # Diesel: 5 days per vehicle: 1→2 saves 5, 2→4 saves 10
    assert step_gains(res, "Diesel", NV, [1, 2, 4]) == pytest.approx([5.0, 10.0])


def test_step_gains_skip_a_failed_side(tmp_path: Path) -> None:
    path = _factorial(tmp_path)
    runs = pd.read_parquet(path / "runs.parquet")
    # Fail CC at N_V = 2, P_C = 10, season 1: that pair drops out of both steps it belongs to, the others stay.
    hit = (runs["system"] == "CC") & (runs[NV] == 2) & (runs[PC] == 10.0) & (runs["season"] == 1)
    runs.loc[hit, "status"] = "error"
    runs.to_parquet(path / "runs.parquet")
    res = load_results(path)
    # Differences do not depend on the season or P_C here, so the means stay 10 and 20.
    assert step_gains(res, "CC", NV, [1, 2, 4]) == pytest.approx([10.0, 20.0])


def test_base_summary(tmp_path: Path) -> None:
    records = [{"system": "CC", "season": s, "replicate": 0, "status": "ok", "complete": s != 3,
                "t_d_days": t, "t_spring_days": 20.0 + s, "grid_energy_kwh": 1000.0 * s, "diesel_l": 0.0}
               for s, t in [(1, 100.0), (2, 110.0), (3, 150.0)]]
    res = load_results(_write(tmp_path, records))
    table = base_summary(res).set_index("system")
    # mean (100 + 110 + 150) / 3 = 120, median 110, sample std sqrt((400 + 100 + 900) / 2) = sqrt(700)
    assert table.loc["CC", "t_d_days_mean"] == pytest.approx(120.0)
    assert table.loc["CC", "t_d_days_median"] == pytest.approx(110.0)
    assert table.loc["CC", "t_d_days_std"] == pytest.approx(math.sqrt(700.0))
    assert table.loc["CC", "n_seasons"] == 3 and table.loc["CC", "n_incomplete"] == 1
    assert table.loc["CC", "grid_energy_kwh"] == pytest.approx(2000.0)
