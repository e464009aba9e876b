"""examples/quickstart.py runs (in a temporary folder) and does what it says: a variant in code, 5 seasons, a figure."""

from __future__ import annotations

import runpy
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd
import pytest

import fleetsim
from fleetsim.exceptions import ConfigError
from fleetsim.paths import EXPERIMENTS_DIR, REPO_ROOT

QUICKSTART = REPO_ROOT / "examples" / "quickstart.py"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_quickstart_runs_and_draws(tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, str(QUICKSTART), str(tmp_path / "qs")], cwd=tmp_path,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    figure = tmp_path / "qs" / "t_d_distribution.png"
    assert figure.read_bytes()[:8] == PNG_MAGIC
    res = fleetsim.Results.open(tmp_path / "qs" / "results")
    assert res.systems == ("CC", "CC-100kW")
    assert len(res.runs) == 10 and set(res.runs["season"]) == {"1", "2", "3", "4", "5"}
    assert (res.runs["status"] == "ok").all()
    # the variant is what the code made: the copy has the 100 kW charger, the rest of CC unchanged
    assert "CC-100kW: T_D mean" in done.stdout and len(res.summary()) == 2
    assert res.manifest["experiment"]["name"] == "quickstart_cc_charger"


def test_model_copy_validates_and_the_api_tables(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    exp = fleetsim.load_experiment(EXPERIMENTS_DIR / "uppsala_base.yaml")
    with pytest.raises(ConfigError, match="replicates"):
        exp.model_copy(update={"replicates": 0})
    with pytest.raises(KeyError, match="no system 'X'"):
        exp.system("X")
    diesel = exp.model_copy(update={"systems": (exp.system("Diesel-24"),)})
    assert exp.spec.systems[0].name == "CC" and [s.name for s in diesel.spec.systems] == ["Diesel-24"]
    res = fleetsim.run(diesel, seasons="1-2", workers=1, out=tmp_path / "out")
    assert isinstance(res, fleetsim.Results) and res.out_dir == tmp_path / "out"
    for table in (res.runs, res.vehicles, res.tasks, res.states):
        assert isinstance(table, pd.DataFrame) and len(table) > 0
    assert list(res.vehicles["vehicle"].unique()) == [0, 1]
    assert list(res.summary()["system"]) == ["Diesel-24"]
    # without out: a new temporary folder (here under tmp_path); the same experiment gives the same runs table
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    again = fleetsim.run(exp.model_copy(update={"systems": (exp.system("Diesel-24"),)}), seasons="1-2", workers=1)
    assert again.out_dir.parent == tmp_path and again.out_dir.name.startswith("fleetsim-")
    pd.testing.assert_frame_equal(again.runs, res.runs)


def test_quickstart_is_importable_without_running() -> None:
    module = runpy.run_path(str(QUICKSTART), run_name="not_main")
    assert callable(module["main"])
