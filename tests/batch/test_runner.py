"""The batch: store layout, determinism across executors, resume after a kill, errors, columns (SPEC §13.1, §14)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest
from .batch_helpers import write_experiment

import fleetsim.sim.scenario as scenario_module
from fleetsim.batch import plan_batch, run_batch, run_experiment
from fleetsim.batch.store import ResultsStore
from fleetsim.batch.worker import RUN_METRICS
from fleetsim.exceptions import ConfigError, FleetsimError, PhysicsError

FINAL_FILES = ("runs.parquet", "vehicles.parquet", "tasks.parquet", "states.parquet", "summary.csv")

#: SPEC §13.1: the columns of runs.parquet after the key columns, in order.
SPEC_RUN_COLUMNS = [
    "status", "error", "complete", "t_d_days", "t_spring_days", "t_summer_days", "t_autumn_days", "first_workable_h",
    "grid_energy_kwh", "diesel_l", "wheel_energy_kwh", "charges", "swaps", "refuels", "queue_wait_h_mean",
    "queue_length_max", "hours_per_ha", "unfinished_ha", "field_work_days", "transport_days", "charge_days",
    "charge_queue_days", "weather_days", "rest_days", "idle_days", "workable_fraction_tillage",
    "workable_fraction_ploughing", "workable_fraction_tillage_spring", "workable_fraction_ploughing_spring",
]
#: Unit suffixes of dimensional columns; the others are labels, flags, counts or fractions.
UNIT_SUFFIXES = ("_days", "_h", "_kwh", "_l", "_ha", "_h_mean", "_per_ha")
DIMENSIONLESS = {"system", "season", "replicate", "status", "error", "complete", "charges", "swaps", "refuels",
                 "queue_length_max", "workable_fraction_tillage", "workable_fraction_ploughing",
                 "workable_fraction_tillage_spring", "workable_fraction_ploughing_spring"}


def file_bytes(out: Path) -> dict[str, bytes]:
    return {name: (out / name).read_bytes() for name in FINAL_FILES}


def test_store_layout_and_runs_columns(experiment: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    outcome = run_experiment(experiment, out=out, executor="serial")
    # 2 electric systems × 2 battery sizes + Diesel (not swept) = 5 points × 3 seasons = 15 scenario-years
    assert (outcome.status, outcome.n_total, outcome.n_ok, outcome.n_error) == ("complete", 15, 15, 0)
    for name in (*FINAL_FILES, "manifest.json"):
        assert (out / name).is_file(), name
    assert sorted(p.name for p in (out / "parts" / "runs").iterdir()) == ["system=BES", "system=CC", "system=Diesel"]
    runs = pq.read_table(out / "runs.parquet")
    assert runs.column_names == ["system", "vehicles.battery.rated_kwh", "season", "replicate", *SPEC_RUN_COLUMNS]
    assert [n for n, _ in RUN_METRICS] == SPEC_RUN_COLUMNS
    for name in runs.column_names:
        assert name in DIMENSIONLESS or name == "vehicles.battery.rated_kwh" or name.endswith(UNIT_SUFFIXES), name
    df = runs.to_pandas()
    assert list(df["system"]) == ["CC"] * 6 + ["BES"] * 6 + ["Diesel"] * 3
    assert list(df["season"][:6]) == ["2001", "2002", "2003"] * 2
    assert df["vehicles.battery.rated_kwh"].isna().sum() == 3  # not swept on Diesel: null
    for table, key_cols in (("vehicles", ["vehicle"]), ("tasks", ["task"]), ("states", ["vehicle", "start_h"])):
        t = pd.read_parquet(out / f"{table}.parquet")
        assert list(t.columns[:4]) == ["system", "vehicles.battery.rated_kwh", "season", "replicate"], table
        assert not t.duplicated(["system", "vehicles.battery.rated_kwh", "season", "replicate", *key_cols]).any()
    # one vehicle per system: 15 vehicle rows; 6 field-tasks per scenario-year (2 fields × 3 slots): 90 task rows
    assert outcome.tables["vehicles"] == 15 and outcome.tables["tasks"] == 90
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"] == {"scenario_years": 15, "ok": 15, "error": 0, "pending": 0, "run_now": 15, "resumed": 0}
    assert manifest["weather"]["seasons"] == ["2001", "2002", "2003"]
    assert manifest["config_hash"] == outcome.manifest["config_hash"] and len(manifest["config_hash"]) == 64
    assert {"fleetsim_version", "seed", "seeds", "started", "finished", "tables"} <= set(manifest)
    summary = pd.read_csv(out / "summary.csv")
    assert len(summary) == 5 and list(summary["n_seasons"]) == [3] * 5


def test_same_files_on_serial_pool_and_dask(experiment: Path, tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    serial = run_experiment(experiment, out=tmp_path / "serial", executor="serial")
    pool = run_experiment(experiment, out=tmp_path / "pool", executor="local", workers=2)
    assert pool.manifest["executor"] == "local" and pool.manifest["workers"] == 2
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        dask = run_experiment(experiment, out=tmp_path / "dask", executor="dask", scheduler=cluster.scheduler_address)
    assert dask.manifest["executor"] == "dask"
    reference = file_bytes(serial.out_dir)
    assert file_bytes(pool.out_dir) == reference
    assert file_bytes(dask.out_dir) == reference


KILL_SCRIPT = """\
import os, signal, sys
from fleetsim.batch import plan_batch, run_batch
plan = plan_batch(sys.argv[1], out=sys.argv[2], resume=False)
done = []
def kill_after_two(result):
    done.append(result)
    if len(done) == 2:
        os.kill(os.getpid(), signal.SIGKILL)
run_batch(plan, executor="serial", on_chunk=kill_after_two)
"""


def test_resume_after_a_kill_loses_and_duplicates_nothing(experiment: Path, tmp_path: Path) -> None:
    killed = tmp_path / "killed"
    proc = subprocess.run([sys.executable, "-c", KILL_SCRIPT, str(experiment), str(killed)], capture_output=True)
    assert proc.returncode == -9, proc.stderr.decode()
    assert not (killed / "runs.parquet").exists()  # killed before the tables were built
    plan = plan_batch(experiment, out=killed)
    # serial, 15 scenario-years: chunks of ⌈15 / 4⌉ = 4 within a system: CC 4 + 2, BES 4 + 2, Diesel 3;
    # killed after the second chunk: the 6 CC scenario-years are stored.
    resumed = run_batch(plan, executor="serial")
    assert (resumed.n_resumed, resumed.n_run, resumed.n_ok) == (6, 9, 15)
    fresh = run_experiment(experiment, out=tmp_path / "fresh", executor="serial")
    assert file_bytes(killed) == file_bytes(fresh.out_dir)
    again = run_batch(plan_batch(experiment, out=killed), executor="serial")  # all done: nothing runs
    assert (again.n_resumed, again.n_run) == (15, 0)
    assert file_bytes(killed) == file_bytes(fresh.out_dir)


def test_ctrl_c_keeps_finished_chunks(experiment: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"

    def interrupt(result: object) -> None:
        raise KeyboardInterrupt

    first = run_batch(plan_batch(experiment, out=out), executor="serial", on_chunk=interrupt)
    assert first.status == "interrupted" and first.n_run == 4  # the first chunk (4 CC scenario-years)
    assert len(pd.read_parquet(out / "runs.parquet")) == 4
    assert json.loads((out / "manifest.json").read_text())["status"] == "interrupted"
    rest = run_batch(plan_batch(experiment, out=out), executor="serial")
    assert (rest.status, rest.n_resumed, rest.n_run) == ("complete", 4, 11)
    assert len(pd.read_parquet(out / "runs.parquet")) == 15


def test_orphan_parts_of_a_half_written_chunk_are_dropped(experiment: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_experiment(experiment, out=out, executor="serial")
    runs_part = sorted((out / "parts" / "runs" / "system=CC").glob("*.parquet"))[0]  # orders 0…3
    vehicles_part = out / "parts" / "vehicles" / "system=CC" / runs_part.name
    runs_part.unlink()  # as if killed after the vehicles part was written and before the runs part
    again = run_batch(plan_batch(experiment, out=out), executor="serial")
    # the orphan is deleted and its 4 scenario-years run again (now in chunks of ⌈4 / 4⌉ = 1)
    assert again.n_run == 4 and not vehicles_part.is_file()
    vehicles = pd.read_parquet(out / "vehicles.parquet")
    assert len(vehicles) == 15 and not vehicles.duplicated(["system", "vehicles.battery.rated_kwh", "season"]).any()


def test_two_runs_never_write_one_folder(experiment: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    holder = ResultsStore(out)
    holder.lock()  # another run holds the folder
    try:
        with pytest.raises(FleetsimError, match="another fleetsim run"):
            run_batch(plan_batch(experiment, out=out), executor="serial")
    finally:
        holder.close()
    assert run_batch(plan_batch(experiment, out=out), executor="serial").n_run == 15


def test_resume_of_another_configuration_is_refused(experiment: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_experiment(experiment, out=out, executor="serial")
    experiment.write_text(experiment.read_text().replace("seed: 7", "seed: 8"))
    with pytest.raises(ConfigError) as err:
        plan_batch(experiment, out=out)
    assert "--resume" in str(err.value) and "--no-resume" in str(err.value)
    fresh = run_batch(plan_batch(experiment, out=out, resume=False), executor="serial")
    assert (fresh.n_resumed, fresh.n_run) == (0, 15)


def test_an_error_in_one_scenario_year_is_recorded_and_the_batch_goes_on(
    experiment: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real = scenario_module.run_scenario_year

    def failing(farm, system, season, **kw):  # type: ignore[no-untyped-def]
        if system.name == "BES" and season.label == "2002" and system.vehicles.battery.rated_kwh == 50:
            raise PhysicsError("made to fail by the test")
        return real(farm, system, season, **kw)

    monkeypatch.setattr(scenario_module, "run_scenario_year", failing)
    outcome = run_experiment(experiment, out=tmp_path / "out", executor="serial")
    assert (outcome.status, outcome.n_ok, outcome.n_error) == ("complete", 14, 1)
    runs = pd.read_parquet(tmp_path / "out" / "runs.parquet")
    bad = runs[runs["status"] == "error"]
    assert len(bad) == 1
    row = bad.iloc[0]
    assert (row["system"], row["season"], row["vehicles.battery.rated_kwh"]) == ("BES", "2002", 50)
    assert row["error"] == "PhysicsError: made to fail by the test"
    assert math.isnan(row["t_d_days"]) and not row["complete"]
    assert runs.loc[runs["status"] == "ok", "error"].isna().all()
    vehicles = pd.read_parquet(tmp_path / "out" / "vehicles.parquet")
    assert len(vehicles) == 14  # no vehicle rows for the failed scenario-year
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    bes50 = summary[(summary["system"] == "BES") & (summary["vehicles.battery.rated_kwh"] == 50)].iloc[0]
    assert (bes50["n_runs"], bes50["n_errors"], bes50["n_seasons"]) == (2, 1, 2)


def test_a_physically_impossible_sweep_point_is_rejected_before_anything_runs(tmp_path: Path, tiny_weather: Path) -> None:
    # 3 kW cannot even move a tractor through the field (the no-task power exceeds it): the experiment is refused.
    path = write_experiment(tmp_path, tiny_weather, "sweep:\n  parameters:\n    vehicles.power_kw: [50, 3]\n")
    with pytest.raises(ConfigError) as err:
        plan_batch(path, out=tmp_path / "out")
    assert err.value.field.endswith("vehicles.power_kw") and err.value.value == 3
    assert not (tmp_path / "out").exists()


def test_draft_spread_replicates(tmp_path: Path, tiny_weather: Path) -> None:
    body = 'seasons: "2001"\nreplicates: 2\ndraft_spread: {flag}\n'
    spread = write_experiment(tmp_path / "a", tiny_weather, body.format(flag="true"))
    fixed = write_experiment(tmp_path / "b", tiny_weather, body.format(flag="false"))
    a = pd.read_parquet(run_experiment(spread, out=tmp_path / "oa", executor="serial").out_dir / "runs.parquet")
    b = pd.read_parquet(run_experiment(fixed, out=tmp_path / "ob", executor="serial").out_dir / "runs.parquet")
    # each replicate draws its own draft factors: the field energy differs between replicates …
    wa = a.pivot(index="system", columns="replicate", values="wheel_energy_kwh")
    assert (wa[0] != wa[1]).all()
    # … and without the spread the replicates are the same run
    wb = b.pivot(index="system", columns="replicate", values="wheel_energy_kwh")
    assert (wb[0] == wb[1]).all()
    again = pd.read_parquet(run_experiment(spread, out=tmp_path / "oc", executor="serial").out_dir / "runs.parquet")
    pd.testing.assert_frame_equal(a, again)


def test_bad_season_selection_names_the_field(experiment: Path, tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as err:
        plan_batch(experiment, out=tmp_path / "out", seasons="1990-1995")
    assert err.value.field == "--seasons"
    experiment.write_text(experiment.read_text().replace("seed: 7", 'seed: 7\nseasons: "2001,2009"'))
    with pytest.raises(ConfigError) as err:
        plan_batch(experiment, out=tmp_path / "out")
    assert err.value.field == "seasons" and "2009" in str(err.value)
    assert not (tmp_path / "out").exists()


def test_manifest_records_the_supplies_and_compare_only_when_given(tiny_weather: Path, tmp_path: Path) -> None:
    plain = write_experiment(tmp_path / "plain", tiny_weather, "seasons: 2001\n")
    paired = write_experiment(tmp_path / "paired", tiny_weather, "seasons: 2001\ncompare: {BES: CC}\n")
    a = run_experiment(plain, out=tmp_path / "a", executor="serial").manifest
    b = run_experiment(paired, out=tmp_path / "b", executor="serial").manifest
    supplies = {"CC": {"kind": "conductive", "chargers": 1, "vehicles": 1},
                "BES": {"kind": "battery_exchange", "chargers": 1, "vehicles": 1},
                "Diesel": {"kind": "pump", "vehicles": 1}}
    assert a["supplies"] == supplies and b["supplies"] == supplies
    assert "compare" not in a and b["compare"] == {"BES": "CC"}
    # the pairs are the report's: they do not decide the results, so not the config hash either
    assert a["config_hash"] == b["config_hash"]
    assert json.loads((tmp_path / "b" / "manifest.json").read_text())["compare"] == {"BES": "CC"}
