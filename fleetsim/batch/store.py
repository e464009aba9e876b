"""The results store (SPEC §13.1, §14): Parquet parts written as scenario-years finish, consolidated tables.

Layout under the output folder::

    parts/config.json                               the config hash the parts belong to
    parts/<table>/system=<name>/<first>-<last>.parquet   one part per finished chunk and table
    runs.parquet vehicles.parquet tasks.parquet states.parquet summary.csv manifest.json

A part holds the scenario-years ``first…last`` of the canonical order (all of one system), written to a hidden
temporary name and renamed (``os.replace``), so a part is either whole or absent. The ``runs`` part of a chunk is
written last: it marks the chunk done. On resume, parts of other tables without their ``runs`` part (a run killed
between the two writes) are deleted and their scenario-years run again, so no row is lost or duplicated.

The final tables are rebuilt from the parts in canonical order, streamed part by part, in row groups of a fixed
number of rows: the files depend only on the rows, not on how the work was chunked or which executor ran it.
"""

from __future__ import annotations

import json
import os
import re
import shutil
from collections.abc import Iterable, Sequence
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: no folder lock
    fcntl = None  # type: ignore[assignment]

from fleetsim.batch.worker import ORDER_COLUMN, TABLES, ChunkResult
from fleetsim.exceptions import ConfigError, FleetsimError

#: Rows per row group of the consolidated tables.
ROW_GROUP_ROWS = 262_144

_PART = re.compile(r"^(\d{9})-(\d{9})\.parquet$")


def partition_name(system: str) -> str:
    """``system=<name>``, with characters unsafe in a file name replaced by ``_``."""
    return "system=" + re.sub(r"[^A-Za-z0-9._+-]", "_", system)


def write_atomic_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def write_table_atomic(table: pa.Table, path: Path, *, row_group_rows: int = ROW_GROUP_ROWS, **options: object) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    pq.write_table(table, tmp, row_group_size=row_group_rows, **options)  # type: ignore[arg-type]
    os.replace(tmp, path)


class ResultsStore:
    """The output folder of one experiment."""

    def __init__(self, out_dir: str | Path) -> None:
        self.out_dir = Path(out_dir)
        self.parts_dir = self.out_dir / "parts"
        self.config_file = self.parts_dir / "config.json"

    # -------------------------------------------------------------------------------------------- opening
    def stored_hash(self) -> str | None:
        if not self.config_file.is_file():
            return None
        try:
            return str(json.loads(self.config_file.read_text(encoding="utf-8"))["config_hash"])
        except (ValueError, KeyError):
            return None

    def check_resume(self, config_hash: str, resume: bool) -> None:
        """Raise :class:`ConfigError` (before anything is written) when resuming parts of another configuration."""
        if not resume:
            return
        stored = self.stored_hash()
        if stored is None and self.parts_dir.is_dir() and any(self.parts_dir.rglob("*.parquet")):
            stored = "(unknown)"
        if stored is not None and stored != config_hash:
            raise ConfigError(
                self.out_dir, "--resume", stored,
                f"the stored results belong to another configuration (config hash {stored[:12]}, this experiment "
                f"has {config_hash[:12]}): run with --no-resume to start afresh, or choose another --out",
            )

    def lock(self) -> None:
        """Take the folder's lock for this process (released by :meth:`close`): two runs never write one store."""
        self.out_dir.mkdir(parents=True, exist_ok=True)
        if fcntl is None:  # pragma: no cover
            return
        handle = open(self.out_dir / ".lock", "a+")  # noqa: SIM115 - held until close()
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            raise FleetsimError(f"{self.out_dir}: another fleetsim run is writing to this folder") from None
        self._lock = handle

    def close(self) -> None:
        handle = getattr(self, "_lock", None)
        if handle is not None:
            handle.close()
            self._lock = None

    def open(self, config_hash: str, resume: bool) -> None:
        """Lock and create the folder; without ``resume`` delete earlier parts and tables; clean leftovers."""
        self.check_resume(config_hash, resume)
        self.lock()
        if not resume:
            if self.parts_dir.exists():
                shutil.rmtree(self.parts_dir)
            for name in (*(f"{t}.parquet" for t in TABLES), "summary.csv", "manifest.json"):
                (self.out_dir / name).unlink(missing_ok=True)
        self.parts_dir.mkdir(parents=True, exist_ok=True)
        write_atomic_bytes(self.config_file, json.dumps({"config_hash": config_hash}).encode())
        self._clean()

    def _clean(self) -> None:
        for tmp in self.out_dir.rglob(".*.tmp"):
            tmp.unlink(missing_ok=True)
        done = {(p.parent.name, p.name) for p in self._part_files("runs")}
        for table in TABLES[1:]:
            for p in self._part_files(table):
                if (p.parent.name, p.name) not in done:
                    p.unlink()

    # -------------------------------------------------------------------------------------------- parts
    def _part_files(self, table: str) -> list[Path]:
        root = self.parts_dir / table
        if not root.is_dir():
            return []
        files = [p for p in root.glob("system=*/*.parquet") if _PART.match(p.name)]
        return sorted(files, key=lambda p: int(_PART.match(p.name).group(1)))  # type: ignore[union-attr]

    def done_orders(self) -> set[int]:
        """The ``order`` of every scenario-year with a stored ``runs`` part."""
        out: set[int] = set()
        for p in self._part_files("runs"):
            m = _PART.match(p.name)
            assert m is not None
            out.update(range(int(m.group(1)), int(m.group(2)) + 1))
        return out

    def write_chunk(self, system: str, result: ChunkResult) -> None:
        """Store one finished chunk: the other tables first, ``runs`` last (it marks the chunk done)."""
        first, last = min(result.orders), max(result.orders)
        name = f"{first:09d}-{last:09d}.parquet"
        for table in (*TABLES[1:], "runs"):
            t = result.tables[table]
            if t.num_rows == 0 and table != "runs":
                continue
            folder = self.parts_dir / table / partition_name(system)
            folder.mkdir(parents=True, exist_ok=True)
            # parts are temporary: plain encoding (dictionary encoding would double the driver's write time)
            write_table_atomic(t, folder / name, compression="lz4", use_dictionary=False)

    # -------------------------------------------------------------------------------------------- consolidation
    def consolidate(self, schemas: dict[str, pa.Schema]) -> dict[str, int]:
        """Rebuild ``<table>.parquet`` from the parts in canonical order; returns the row count of each table.

        ``schemas`` gives the schema of a table that has no part (e.g. ``vehicles`` when every run failed).
        """
        return {table: self._consolidate(table, schemas[table]) for table in TABLES}

    def _consolidate(self, table: str, empty_schema: pa.Schema) -> int:
        files = self._part_files(table)
        schema = _unified_schema([pq.read_schema(f) for f in files]) if files else empty_schema
        schema = pa.schema([f for f in schema if f.name != ORDER_COLUMN])
        path = self.out_dir / f"{table}.parquet"
        tmp = path.with_name(f".{path.name}.tmp")
        rows = 0
        with pq.ParquetWriter(tmp, schema) as writer:
            for batch in _fixed_batches((_conform(pq.read_table(f), schema) for f in files), ROW_GROUP_ROWS):
                writer.write_table(batch, row_group_size=ROW_GROUP_ROWS)
                rows += batch.num_rows
        os.replace(tmp, path)
        return rows


def _unified_schema(schemas: Sequence[pa.Schema]) -> pa.Schema:
    """Union of the parts' columns in first-seen order; a column typed differently becomes float64 or string."""
    fields: dict[str, pa.Field] = {}
    for s in schemas:
        for f in s:
            have = fields.get(f.name)
            if have is None:
                fields[f.name] = f
            elif have.type != f.type:
                if pa.types.is_null(have.type):
                    fields[f.name] = f
                elif pa.types.is_null(f.type):
                    continue
                elif pa.types.is_string(have.type) or pa.types.is_string(f.type):
                    fields[f.name] = pa.field(f.name, pa.string())
                else:
                    fields[f.name] = pa.field(f.name, pa.float64())
    return pa.schema(list(fields.values()))


def _conform(table: pa.Table, schema: pa.Schema) -> pa.Table:
    if ORDER_COLUMN in table.column_names:
        table = table.sort_by(ORDER_COLUMN)
    cols = []
    for f in schema:
        if f.name in table.column_names:
            c = table.column(f.name)
            cols.append(c if c.type == f.type else c.cast(f.type))
        else:
            cols.append(pa.nulls(table.num_rows, f.type))
    return pa.Table.from_arrays(cols, schema=schema)


def _fixed_batches(tables: Iterable[pa.Table], rows: int) -> Iterable[pa.Table]:
    """Re-slice a stream of tables into tables of exactly ``rows`` rows (the last one shorter)."""
    buffer: list[pa.Table] = []
    n = 0
    for t in tables:
        buffer.append(t)
        n += t.num_rows
        while n >= rows:
            whole = pa.concat_tables(buffer)
            yield whole.slice(0, rows).combine_chunks()
            rest = whole.slice(rows)
            buffer, n = [rest], rest.num_rows
    if n:
        yield pa.concat_tables(buffer).combine_chunks()
