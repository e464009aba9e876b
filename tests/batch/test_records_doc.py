"""The output records are the one place the columns are declared: docs/batch.md and the stored tables follow them."""

from __future__ import annotations

from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from fleetsim.batch import run_experiment
from fleetsim.paths import REPO_ROOT
from fleetsim.records import (
    RECORDS,
    RecordFieldError,
    RunRecord,
    StateRecord,
    TaskRecord,
    VehicleRecord,
    arrow_fields,
    parse_doc_tables,
    render_doc,
    type_name,
)

from .batch_helpers import write_experiment

DOC = REPO_ROOT / "docs" / "batch.md"


def test_doc_column_tables_match_the_records_exactly() -> None:
    tables = parse_doc_tables(DOC.read_text(encoding="utf-8"))
    assert list(tables) == ["runs", "vehicles", "tasks", "states"]
    for name, record in RECORDS.items():
        expected = [(n, type_name(c.arrow), c.unit, c.description) for n, c in record.columns()]
        assert tables[name] == expected, f"docs/batch.md's {name} table differs: python -m fleetsim.records --write docs/batch.md"


def test_doc_is_the_rendered_one() -> None:
    text = DOC.read_text(encoding="utf-8")
    assert render_doc(text) == text, "docs/batch.md is stale: python -m fleetsim.records --write docs/batch.md"


def test_parse_sees_a_changed_description_unit_and_order() -> None:
    text = DOC.read_text(encoding="utf-8")
    good = parse_doc_tables(text)["vehicles"]
    changed = text.replace("| `idle_h` | float64 | h | hours in state idle |", "| `idle_h` | float64 | s | hours idle |")
    assert parse_doc_tables(changed)["vehicles"][1] == ("idle_h", "float64", "s", "hours idle") != good[1]
    swapped = text.replace("| `runs` | int64 |", "| `RUNS` | int64 |")
    assert [r[0] for r in parse_doc_tables(swapped)["vehicles"]] != [r[0] for r in good]


def test_every_field_declares_type_unit_and_description() -> None:
    for record in RECORDS.values():
        for name, col in record.columns():
            assert isinstance(col.arrow, pa.DataType) and col.description, (record.__name__, name)
            if pa.types.is_floating(col.arrow):
                assert col.unit, f"{record.__name__}.{name}: a number needs its unit"


def test_a_run_record_refuses_unknown_and_missing_fields() -> None:
    good = {n: 0.0 for n, c in RunRecord.columns() if n not in ("status", "error")}
    good["complete"] = True
    RunRecord.from_mapping(good)
    with pytest.raises(RecordFieldError, match=r"unknown field\(s\) \['simulated_h'\]"):
        RunRecord.from_mapping({**good, "simulated_h": 1.0})
    without = dict(good)
    del without["idle_days"]
    with pytest.raises(RecordFieldError, match=r"missing field\(s\) \['idle_days'\]"):
        RunRecord.from_mapping(without)
    with pytest.raises(RecordFieldError):
        StateRecord.check_columns({"vehicle": [0], "state": ["idle"], "start_h": [0.0]})


def test_failed_run_record() -> None:
    r = RunRecord.failed("InvariantError: x")
    assert (r.status, r.error, r.complete, r.charges) == ("error", "InvariantError: x", False, None)
    assert r.t_d_days != r.t_d_days  # NaN


def test_stored_tables_have_the_records_columns(tmp_path: Path, tiny_weather: Path) -> None:
    exp = write_experiment(tmp_path / "exp", tiny_weather, "seasons: [2001]\n")
    out = run_experiment(exp, out=tmp_path / "out", executor="serial").out_dir
    keys = ["system", "season", "replicate"]
    for name, record in RECORDS.items():
        schema = pq.read_schema(out / f"{name}.parquet")
        assert schema.names == keys + list(record.names())
        assert [f.type for f in schema][len(keys):] == [f.type for f in arrow_fields(record)]
    assert VehicleRecord.table == "vehicles" and TaskRecord.table == "tasks"


def test_summary_and_report_read_only_declared_columns() -> None:
    from fleetsim.batch.summary import DISTRIBUTED, MEANS
    from fleetsim.batch.worker import RUN_METRICS, TABLES
    from fleetsim.report.tables import ACTIVE_STATES, IDLE_STATE

    runs = set(RunRecord.names())
    assert set(DISTRIBUTED) | set(MEANS) <= runs
    assert {c for c, _ in ACTIVE_STATES} | {IDLE_STATE} <= runs
    assert TABLES == ("runs", "vehicles", "tasks", "states")
    assert [n for n, _ in RUN_METRICS] == list(RunRecord.names())
