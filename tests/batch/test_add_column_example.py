"""Worked example (docs/architecture.md, "Add an output column"): a new column of runs.parquet, end to end.

A column is declared in one place, its record in ``fleetsim/records.py``; the DES sets its value where it builds
the record (``run_record`` in ``fleetsim/sim/scenario.py`` for ``runs``). The example adds the grid energy per
hectare, ``grid_energy_kwh_per_ha`` [kWh/ha], in a copy of the package, and shows

1. the field alone (no value from the DES) fails loudly: every scenario-year is an ``error`` row that names the
   missing field — a column is never left empty or dropped silently;
2. with the value, ``runs.parquet`` has the new column (after the others, float64) with the right numbers;
3. ``python -m fleetsim.records --write docs/batch.md`` puts it in the doc's runs table, which the doc test
   (:func:`fleetsim.records.parse_doc_tables` against the records) requires.

The two edits below are the whole change a developer makes (plus the regenerated doc).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq

from fleetsim.paths import REPO_ROOT

from .batch_helpers import write_experiment

#: Edit 1, fleetsim/records.py: the new field of RunRecord, after the last one (the other columns keep their order).
RECORD_ANCHOR = '    workable_fraction_ploughing_spring: float = _f64("1", "the same for ploughing, spring hours only")\n'
RECORD_FIELD = '    grid_energy_kwh_per_ha: float = _f64("kWh/ha", "grid energy per hectare of the farm")\n'

#: Edit 2, fleetsim/sim/scenario.py (run_record): its value, before the record is built.
DES_ANCHOR = "    return RunRecord.from_mapping(run)\n"
DES_VALUE = '    run["grid_energy_kwh_per_ha"] = ledger.grid_kwh / farm.total_area_ha\n'

#: Runs one tiny experiment with the package copy in ``sys.path[0]`` and prints the runs table's columns and rows.
RUN = """
import json, sys
import pyarrow.parquet as pq
import fleetsim.records, fleetsim.batch
assert fleetsim.records.__file__.startswith(sys.argv[3]), fleetsim.records.__file__
out = fleetsim.batch.run_experiment(sys.argv[1], out=sys.argv[2], executor="serial").out_dir
print(json.dumps(pq.read_table(out / "runs.parquet").to_pylist(), default=str))
"""


def _copy_package(root: Path) -> None:
    shutil.copytree(REPO_ROOT / "fleetsim", root / "fleetsim", ignore=shutil.ignore_patterns("__pycache__"))
    (root / "docs").mkdir()
    shutil.copy(REPO_ROOT / "docs" / "batch.md", root / "docs" / "batch.md")
    for folder in ("data", "farms", "experiments", "weather"):  # fleetsim.paths finds them beside the package
        os.symlink(REPO_ROOT / folder, root / folder)


def _edit(path: Path, anchor: str, new: str, *, before: bool) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.count(anchor) == 1, f"{path}: the example's anchor moved; update the walk-through"
    path.write_text(text.replace(anchor, new + anchor if before else anchor + new), encoding="utf-8")


def _run(root: Path, experiment: Path, out: Path) -> list[dict]:
    env = {**os.environ, "PYTHONPATH": str(root)}
    done = subprocess.run([sys.executable, "-c", RUN, str(experiment), str(out), str(root)], cwd=root, env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_add_an_output_column(tmp_path: Path, tiny_weather: Path) -> None:
    root = tmp_path / "copy"
    _copy_package(root)
    experiment = write_experiment(tmp_path / "exp", tiny_weather, "seasons: [2001]\n")

    # 1. the record declares the column, the DES does not set it yet: loud, per scenario-year
    _edit(root / "fleetsim" / "records.py", RECORD_ANCHOR, RECORD_FIELD, before=False)
    rows = _run(root, experiment, tmp_path / "out1")
    assert {r["status"] for r in rows} == {"error"}
    assert all("missing field(s) ['grid_energy_kwh_per_ha']" in r["error"] for r in rows)

    # 2. the DES sets it: a new last column of runs.parquet, float64, grid energy / farm area (7 ha)
    _edit(root / "fleetsim" / "sim" / "scenario.py", DES_ANCHOR, DES_VALUE, before=True)
    rows = _run(root, experiment, tmp_path / "out2")
    assert {r["status"] for r in rows} == {"ok"}
    schema = pq.read_schema(tmp_path / "out2" / "runs.parquet")
    assert schema.names[-2:] == ["workable_fraction_ploughing_spring", "grid_energy_kwh_per_ha"]
    assert str(schema.field("grid_energy_kwh_per_ha").type) == "double"
    for r in rows:
        assert abs(r["grid_energy_kwh_per_ha"] - r["grid_energy_kwh"] / 7.0) < 1e-12
    assert any(r["grid_energy_kwh_per_ha"] > 0 for r in rows)

    # 3. the doc: stale until regenerated, then its runs table ends with the new column
    check = ("import sys; from fleetsim.records import RECORDS, parse_doc_tables\n"
             "doc = parse_doc_tables(open('docs/batch.md').read())['runs']\n"
             "print(doc[-1]); sys.exit(0 if [r[0] for r in doc] == list(RECORDS['runs'].names()) else 1)\n")
    env = {**os.environ, "PYTHONPATH": str(root)}
    stale = subprocess.run([sys.executable, "-c", check], cwd=root, env=env, capture_output=True, text=True)
    assert stale.returncode == 1, stale.stdout + stale.stderr
    subprocess.run([sys.executable, "-m", "fleetsim.records", "--write", "docs/batch.md"], cwd=root, env=env,
                   check=True)
    fresh = subprocess.run([sys.executable, "-c", check], cwd=root, env=env, capture_output=True, text=True)
    assert fresh.returncode == 0, fresh.stdout + fresh.stderr
    assert "('grid_energy_kwh_per_ha', 'float64', 'kWh/ha', 'grid energy per hectare of the farm')" in fresh.stdout
