"""Reading a results folder: sweep layout, base points, and the errors a user sees."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from fake_results import BASE, write_fake_results

from fleetsim.exceptions import FleetsimError
from fleetsim.report import NotFleetResults, ReportError, Results, load_results

PC, ER, NV, NB, DF = (
    "energy_supply.charger_power_kw",
    "vehicles.battery.rated_kwh",
    "vehicles.count",
    "energy_supply.additional_batteries",
    "farm.fields.distance_km",
)


def test_no_sweep(loaded: dict[str, Results]) -> None:
    res = loaded["base"]
    assert res.mode == "none" and res.swept == ()
    assert res.systems == ("CC", "BES", "Diesel-24", "Diesel-10")
    assert res.experiment == "fake_base"
    # 4 systems × 5 seasons, one error row (fake_results default n_errors=1).
    assert len(res.runs) == 20 and res.n_error == 1 and len(res.ok) == 19
    assert sum(len(res.base_rows(s)) for s in res.systems) == 19


def test_factorial_mode_applying_paths_and_middle_base(loaded: dict[str, Results]) -> None:
    res = loaded["factorial3"]
    assert res.mode == "factorial"
    assert res.applying["CC"] == (PC, ER, NV)
    assert res.applying["BES"] == (PC, ER, NV, NB)
    assert res.applying["Diesel-24"] == (NV,)
    # Middle of the sorted values, the lower one of an even count: P_C (10, 25, 50, 100) → 25;
    # E_R (25, 50, 100) → 50; N_V (1, 2, 3) → 2; N_B (1, 2) → 1.
    assert res.base["BES"] == {PC: 25.0, ER: 50.0, NV: 2, NB: 1}
    assert "middle of each sweep" in res.base_source
    rows = res.base_rows("BES")
    assert set(rows["season"]) == {"1", "2", "3", "4", "5"}
    assert (rows[PC] == 25.0).all() and (rows[NB] == 1).all() and len(rows) <= 5
    # Leaving N_V free keeps its 3 values: 3 points × 5 seasons (less any error row among them).
    free = res.base_rows("BES", free=NV)
    assert set(free[NV]) == {1, 2, 3} and 14 <= len(free) <= 15


def test_one_at_a_time_with_null_paths(loaded: dict[str, Results]) -> None:
    res = loaded["one_at_a_time"]
    assert res.mode == "one_at_a_time"
    # Rows leave the paths they do not vary null, so the base case has no row marked as such; it is the point
    # every varied path repeats with the same results (the fake model, like the simulator, is deterministic).
    assert res.base["CC"] == {PC: BASE[PC], ER: BASE[ER], NV: BASE[NV], DF: BASE[DF]}
    # BES: P_C = 50 and 100 kW give the same results (the fake station never queues above 50 kW): lowest named.
    assert res.base["BES"] == res.base["CC"]
    assert res.base["Diesel-24"] == {NV: BASE[NV], DF: BASE[DF]}
    assert "every varied path repeats" in res.base_source
    rows = res.base_rows("CC")
    # One base run per varied path and season (4 × 5), all with the same T_D within each season.
    assert len(rows) == 4 * 5
    assert (rows.groupby("season")["t_d_days"].agg(lambda t: t.max() - t.min()) < 1e-9).all()


def test_one_at_a_time_without_a_repeated_point(tmp_path: Path) -> None:
    write_fake_results(tmp_path, "one_at_a_time", n_seasons=3, deterministic=False)
    res = load_results(tmp_path)
    # Every row scattered on its own: no point repeats, so the middle value of the first path stands in.
    assert res.base["CC"] == {PC: 25.0}
    assert "stand-in" in res.base_source
    rows = res.base_rows("CC")
    assert (rows[PC] == 25.0).all() and rows[[ER, NV, DF]].isna().all().all()


def test_one_at_a_time_with_filled_base_values(tmp_path: Path) -> None:
    write_fake_results(tmp_path, "one_at_a_time", n_seasons=3, fill_base=True, n_errors=0)
    res = load_results(tmp_path)
    assert res.mode == "one_at_a_time"
    # The value of a path that rows of the other paths hold is its base value: the most frequent one.
    assert res.base["CC"] == {PC: BASE[PC], ER: BASE[ER], NV: BASE[NV], DF: BASE[DF]}
    # Base rows: the point where every path is at base appears once per varied path (all value lists hold the
    # base value): 4 paths × 3 seasons.
    assert len(res.base_rows("CC")) == 4 * 3
    # Free in P_C: its 4 values, plus the base rows of the other 3 paths: (4 + 3) × 3 seasons.
    assert len(res.base_rows("CC", free=PC)) == (4 + 3) * 3


@pytest.mark.parametrize("kind", ["factorial", "factorial3", "one_at_a_time"])
def test_mode_inferred_without_manifest(tmp_path: Path, kind: str) -> None:
    write_fake_results(tmp_path, kind, n_seasons=2, manifest=False)
    res = load_results(tmp_path)
    assert res.mode == ("one_at_a_time" if kind == "one_at_a_time" else "factorial")
    assert res.experiment == tmp_path.name


def test_base_from_manifest(tmp_path: Path) -> None:
    write_fake_results(tmp_path, "factorial", n_seasons=2, n_errors=0)
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    manifest["systems"] = [
        {"name": "CC", "vehicles": {"count": 2}, "energy_supply": {"charger_power_kw": 50.0}},
        {"name": "BES", "vehicles": {"count": 2}, "energy_supply": {"charger_power_kw": 50.0}},
        "Diesel-24",
        "Diesel-10",
    ]
    manifest["base"] = {"Diesel-24": {NV: 3}}
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    res = load_results(tmp_path)
    assert res.base["CC"] == {PC: 50.0, NV: 2}
    assert res.base["Diesel-24"] == {NV: 3}
    assert res.base["Diesel-10"] == {NV: 2}  # not in the manifest: middle of 1, 2, 3


def test_missing_folder(tmp_path: Path) -> None:
    with pytest.raises(ReportError, match="no such results folder"):
        load_results(tmp_path / "nowhere")


def test_folder_without_runs(tmp_path: Path) -> None:
    with pytest.raises(ReportError, match="no runs.parquet"):
        load_results(tmp_path)


def test_series_hybrid_folder(tmp_path: Path) -> None:
    (tmp_path / "configurations.parquet").write_bytes(b"")
    with pytest.raises(NotFleetResults, match="series-hybrid"):
        load_results(tmp_path)


def test_all_rows_failed(tmp_path: Path) -> None:
    runs = pd.DataFrame({"system": ["CC", "CC"], "season": [1, 2], "replicate": [0, 0], "status": ["error"] * 2,
                         "error": ["PhysicsError: implement power 60 kW above the vehicle's 50 kW", None],
                         "t_d_days": [float("nan")] * 2})
    runs.to_parquet(tmp_path / "runs.parquet")
    with pytest.raises(ReportError, match="all 2 scenario-years failed.*implement power 60 kW"):
        load_results(tmp_path)


def test_not_a_run_table(tmp_path: Path) -> None:
    pd.DataFrame({"system": ["CC"], "x": [1]}).to_parquet(tmp_path / "runs.parquet")
    with pytest.raises(ReportError, match=r"columns \['season', 'status', 't_d_days'\] are missing"):
        load_results(tmp_path)


def test_report_errors_are_fleetsim_errors() -> None:
    assert issubclass(ReportError, FleetsimError) and issubclass(NotFleetResults, ReportError)
