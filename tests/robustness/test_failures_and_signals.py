"""Item 5 (failed scenario-years exit non-zero, the summary says how many and why; a store too small for one field
run is refused before anything runs) and item 10 (SIGTERM stops like Ctrl-C; no worker outlives a killed parent)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

import fleetsim.sim.scenario as scenario_module
from fleetsim.exceptions import PhysicsError

from .conftest import experiment


def test_a_run_with_failed_scenario_years_exits_3_after_writing_the_rest(cli, tmp_path, monkeypatch):
    real = scenario_module.run_scenario_year

    def failing(farm, system, season, **kw):
        if season.label == "2":
            raise PhysicsError("made to fail by the test")
        return real(farm, system, season, **kw)

    monkeypatch.setattr(scenario_module, "run_scenario_year", failing)
    out = tmp_path / "out"
    code, printed, err = cli("run", experiment(tmp_path, lambda e: e.update(seasons="1-3")), "--out", out,
                             "--executor", "serial", "--no-figures")
    assert code == 3, err
    assert "1 of 3 scenario-years failed" in err and "PhysicsError: made to fail by the test" in err
    assert "exit code 3" in err
    assert "(1 err)" in printed
    summary = pd.read_csv(out / "summary.csv")
    assert summary.loc[0, "n_errors"] == 1 and summary.loc[0, "first_error"] == "PhysicsError: made to fail by the test"
    assert (pd.read_parquet(out / "runs.parquet")["status"] == "ok").sum() == 2


def test_a_battery_too_small_for_one_field_run_is_refused_before_anything_runs(cli, tmp_path):
    def tiny(e):
        e["systems"] = [{"name": "CC", "vehicles": {"count": 2, "battery": {"rated_kwh": 0.5}},
                         "energy_supply": {"kind": "conductive"}}]
    out = tmp_path / "out"
    code, _, err = cli("run", experiment(tmp_path, tiny), "--out", out, "--quiet")
    assert code == 2 and not out.exists()
    assert "systems[CC].vehicles.battery.rated_kwh" in err and "0.5" in err and "no field run is possible" in err


def test_a_small_battery_at_one_sweep_point_is_named_with_the_point(cli, tmp_path):
    def sweep(e):
        e["systems"] = [{"name": "CC", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
                         "energy_supply": {"kind": "conductive"}}]
        e["sweep"] = {"parameters": {"vehicles.battery.rated_kwh": [50, 1]}}
    code, _, err = cli("run", experiment(tmp_path, sweep), "--out", tmp_path / "out", "--quiet")
    assert code == 2 and "vehicles.battery.rated_kwh = 1" in err


# ------------------------------------------------------------------ signals (POSIX)
posix = pytest.mark.skipif(os.name != "posix" or not Path("/proc").is_dir(), reason="needs POSIX signals and /proc")


def _start(tmp_path: Path, out: Path) -> subprocess.Popen:
    exp = experiment(tmp_path, lambda e: e.update(seasons="all", states=False))
    # the four systems of the base case on 30 seasons take long enough (≈ 10 s on two workers) to be stopped
    exp_data = exp.read_text()
    from fleetsim.paths import EXPERIMENTS_DIR

    import yaml

    full = yaml.safe_load((EXPERIMENTS_DIR / "uppsala_base.yaml").read_text())
    data = yaml.safe_load(exp_data)
    data["systems"] = full["systems"]
    exp.write_text(yaml.safe_dump(data, sort_keys=False))
    code = "import sys; from fleetsim.cli import main; sys.exit(main())"
    return subprocess.Popen([sys.executable, "-c", code, "run", str(exp), "--out", str(out), "--workers", "2",
                             "--quiet", "--no-figures"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _descendants(pid: int) -> set[int]:
    found, todo = set(), [pid]
    while todo:
        p = todo.pop()
        for task in Path(f"/proc/{p}/task").glob("*"):
            try:
                children = (task / "children").read_text().split()
            except OSError:
                continue
            for c in map(int, children):
                if c not in found:
                    found.add(c)
                    todo.append(c)
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _wait_for(cond, timeout_s: float = 60.0) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(0.1)
    return False


@posix
def test_sigterm_stops_like_ctrl_c(tmp_path):
    out = tmp_path / "out"
    proc = _start(tmp_path, out)
    try:
        assert _wait_for(lambda: any((out / "parts" / "runs").rglob("*.parquet"))), "no chunk finished in time"
        kids = _descendants(proc.pid)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    text = err.decode()
    assert proc.returncode == 143, text
    assert "interrupted" in text and "Traceback" not in text and "leaked" not in text
    assert json.loads((out / "manifest.json").read_text())["status"] == "interrupted"
    assert _wait_for(lambda: not any(_alive(k) for k in kids), 10), [k for k in kids if _alive(k)]


@posix
def test_no_worker_outlives_a_killed_parent(tmp_path):
    out = tmp_path / "out"
    proc = _start(tmp_path, out)
    try:
        # the pool is up: the driver has a forkserver and two workers below it
        assert _wait_for(lambda: len(_descendants(proc.pid)) >= 3), "the worker pool did not start"
        assert _wait_for(lambda: any((out / "parts" / "runs").rglob("*.parquet")))
        kids = _descendants(proc.pid)
        proc.kill()
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert _wait_for(lambda: not any(_alive(k) for k in kids), 15), [k for k in kids if _alive(k)]


@posix
def test_sigterm_stops_a_sizing_run_with_143_and_writes_nothing(tmp_path):
    # the sizing keeps nothing part-way (its folder is written whole at the end): SIGTERM exits 143 like a fleet run
    from fleetsim.paths import EXPERIMENTS_DIR

    out = tmp_path / "out"
    code = "import sys; from fleetsim.cli import main; sys.exit(main())"
    proc = subprocess.Popen([sys.executable, "-c", code, "run", str(EXPERIMENTS_DIR / "series_hybrid_vineyard.yaml"),
                             "--out", str(out), "--workers", "2", "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        assert _wait_for(lambda: len(_descendants(proc.pid)) >= 3), "the worker pool did not start"
        time.sleep(1.0)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    text = err.decode()
    assert proc.returncode == 143, text
    assert "interrupted" in text and "Traceback" not in text
    assert not out.exists()
