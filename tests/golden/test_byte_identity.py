"""Issue 10 (step 7): the restructuring changes no number. Each experiment's result tables must digest to the
references made on the commit the work started from (``reference.json`` names it): every column, dtype and value
bit for bit. A failure here means a refactor changed a result — find the change, do not regenerate."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from .tables import EXPERIMENTS, REFERENCE, run_experiment

_REFERENCE = json.loads(REFERENCE.read_text())


@pytest.mark.parametrize("name", sorted(EXPERIMENTS))
def test_result_tables_are_byte_identical(name: str, tmp_path: Path) -> None:
    expected = _REFERENCE["tables"][name]
    got = run_experiment(name, tmp_path / name)
    assert sorted(got) == sorted(expected), f"{name}: tables written differ"
    changed = [table for table in expected if got[table] != expected[table]]
    assert not changed, f"{name}: {changed} differ from the references of commit {_REFERENCE['commit'][:10]}"
