"""The output records: one frozen record type per result table (SPEC §13.1), the one place a column is declared.

Every field of :class:`RunRecord`, :class:`VehicleRecord`, :class:`TaskRecord` and :class:`StateRecord` carries
its column's Arrow type, unit and one-line description (:class:`Column`, in the field's metadata). From them come

- the Arrow schemas of the stored tables (:func:`arrow_fields`, used by :mod:`fleetsim.batch.worker`),
- the DES's output: ``fleetsim.sim.scenario`` builds the records (:meth:`Record.from_mapping` refuses an unknown or
  a missing field, so no metric is added or dropped silently),
- the column tables of ``docs/batch.md`` (:func:`markdown_table`; ``python -m fleetsim.records`` prints them,
  ``python -m fleetsim.records --write docs/batch.md`` rewrites them in place; a test checks the doc).

Every stored table starts with the key columns (``system``, one per swept path, ``season``, ``replicate``), which
the batch adds (they depend on the experiment, not on the DES); :data:`KEY_COLUMNS` documents them.

Adding a column is adding a field here (and its value where the DES builds the record): see
``tests/batch/test_add_column_example.py``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re
import sys
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import pyarrow as pa

#: The vehicle states, in the ledger's order (SPEC §9): a vehicle is in exactly one of them at any time.
STATES: tuple[str, ...] = ("idle", "rest", "weather", "transport", "field_work", "charge_queue", "charge")


@dataclass(frozen=True)
class Column:
    """What a record field is as a stored column.

    Attributes
    ----------
    arrow : its Arrow type (the stored Parquet type).
    unit : its unit (``"h"``, ``"kWh"``, …), ``""`` for text, flags and counts.
    description : one line: what it holds.
    """

    arrow: pa.DataType
    unit: str
    description: str


def column(arrow: pa.DataType, unit: str, description: str, **field_options: Any) -> Any:
    """A record field with its column declaration (:class:`Column`) in the field's metadata."""
    return dataclasses.field(metadata={"column": Column(arrow, unit, description)}, **field_options)


def _f64(unit: str, description: str, **options: Any) -> Any:
    return column(pa.float64(), unit, description, **options)


def _i64(description: str, **options: Any) -> Any:
    return column(pa.int64(), "", description, **options)


def _str(description: str, **options: Any) -> Any:
    return column(pa.string(), "", description, **options)


def _bool(description: str, **options: Any) -> Any:
    return column(pa.bool_(), "", description, **options)


class RecordFieldError(ValueError):
    """A record built from a mapping with unknown or missing fields (a metric would be added or dropped silently)."""


@dataclass(frozen=True)
class Record:
    """Base of the output records: column declarations and mapping-style reading (``record["t_d_days"]``)."""

    #: the stored table's name (``runs`` → ``runs.parquet``)
    table: ClassVar[str] = ""

    @classmethod
    def columns(cls) -> tuple[tuple[str, Column], ...]:
        """``(name, Column)`` of every field, in the stored order."""
        return tuple((f.name, f.metadata["column"]) for f in dataclasses.fields(cls))

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return _field_names(cls)[0]

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]):  # -> Self
        """The record of ``values``; raises :class:`RecordFieldError` naming any unknown or missing field."""
        names, known, required = _field_names(cls)
        if len(values) == len(names) and all(k in known for k in values):  # every field given, none unknown
            return cls(**values)
        unknown = [k for k in values if k not in known]
        missing = [n for n in names if n in required and n not in values]
        if unknown or missing:
            raise RecordFieldError(
                f"{cls.__name__}: " + "; ".join(
                    ([f"unknown field(s) {unknown} (declare a column in fleetsim/records.py)"] if unknown else [])
                    + ([f"missing field(s) {missing}"] if missing else [])
                )
            )
        return cls(**values)

    def __getitem__(self, name: str) -> Any:
        if name not in self.names():
            raise KeyError(name)
        return getattr(self, name)

    def as_dict(self) -> dict[str, Any]:
        """The record's fields in column order (shallow)."""
        return {n: getattr(self, n) for n in self.names()}


@functools.cache
def _field_names(cls: type[Record]) -> tuple[tuple[str, ...], frozenset[str], frozenset[str]]:
    """A record class's field names in order, as a set, and those without a default (read once per class)."""
    fields = dataclasses.fields(cls)
    names = tuple(f.name for f in fields)
    required = frozenset(f.name for f in fields
                         if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING)
    return names, frozenset(names), required


# ---------------------------------------------------------------------------------------------------------- runs
def _state_days(state: str) -> str:
    return f"mean over the vehicles of the days spent in state {state}"


@dataclass(frozen=True, kw_only=True)
class RunRecord(Record):
    """One scenario-year: a row of ``runs.parquet`` after its key columns (SPEC §11, §13.1).

    The DES sets every metric; ``status`` and ``error`` are set by the batch (``error`` rows: :meth:`failed`).
    """

    table: ClassVar[str] = "runs"

    status: str = _str("`ok`, or `error` when the scenario-year raised", default="ok")
    error: str | None = _str("the exception of an `error` row, `\"<ExceptionType>: <message>\"`; null when ok",
                             default=None)
    complete: bool = _bool("every field-task was completed within the season")
    t_d_days: float = _f64("d", "T_D: season start to the last task's completion, less the idle gaps between periods")
    t_spring_days: float = _f64("d", "T_spring: spring opening to the completion of its own tasks (NaN if unfinished)")
    t_summer_days: float = _f64("d", "the summer period's opening to the completion of its tasks (NaN if none)")
    t_autumn_days: float = _f64("d", "the autumn period's opening to the completion of its tasks (NaN if none)")
    first_workable_h: float = _f64("h", "the first hour the soil is workable for tillage (inf: never)")
    grid_energy_kwh: float = _f64("kWh", "electricity bought from the grid")
    diesel_l: float = _f64("L", "diesel burnt by the fleet")
    wheel_energy_kwh: float = _f64("kWh", "energy at the wheels, road and field, of the fleet")
    charges: int | None = _i64("conductive charging sessions of the fleet")
    swaps: int | None = _i64("battery swaps of the fleet")
    refuels: int | None = _i64("refuellings of the fleet")
    queue_wait_h_mean: float = _f64("h", "mean wait for a charger, swap or pump, over the replenishments")
    queue_length_max: int | None = _i64("most vehicles waiting at once for the energy supply")
    hours_per_ha: float = _f64("h/ha", "field-work and transport hours of the fleet per hectare of the farm")
    unfinished_ha: float = _f64("ha", "area left unworked at the end of the season")
    field_work_days: float = _f64("d", _state_days("field_work"))
    transport_days: float = _f64("d", _state_days("transport"))
    charge_days: float = _f64("d", _state_days("charge"))
    charge_queue_days: float = _f64("d", _state_days("charge_queue"))
    weather_days: float = _f64("d", _state_days("weather"))
    rest_days: float = _f64("d", _state_days("rest"))
    idle_days: float = _f64("d", _state_days("idle"))
    workable_fraction_tillage: float = _f64("1", "fraction of the season's hours workable for tillage")
    workable_fraction_ploughing: float = _f64("1", "fraction of the season's hours workable for ploughing")
    workable_fraction_tillage_spring: float = _f64("1", "the same for tillage, spring hours only")
    workable_fraction_ploughing_spring: float = _f64("1", "the same for ploughing, spring hours only")

    @classmethod
    def failed(cls, message: str) -> RunRecord:
        """The row of a scenario-year that raised: ``status: error``, NaN metrics, null counts, not complete."""
        values: dict[str, Any] = {}
        for name, col in cls.columns():
            if name in ("status", "error", "complete"):
                continue
            values[name] = math.nan if pa.types.is_floating(col.arrow) else None
        return cls(status="error", error=message, complete=False, **values)


@dataclass(frozen=True, kw_only=True)
class CostRecord(Record):
    """The cost of one scenario-year (issue 13, docs/economics.md): the columns ``runs.parquet`` gets after the run
    record's when the experiment names a price book (``prices:``); a failed run's are NaN."""

    table: ClassVar[str] = "runs"

    cost_capital_eur: float = _f64("EUR", "annualised capital: vehicles, spare batteries and their replacements, "
                                          "chargers and grid connection, less resale; housing and insurance")
    cost_energy_eur: float = _f64("EUR", "grid electricity and diesel (with lubricant) of the season")
    cost_maintenance_eur: float = _f64("EUR", "repair and maintenance for the season's hours (ASABE, A2024 Eq. 35-36)")
    cost_labour_eur: float = _f64("EUR", "drivers of a manned fleet; supervision of an autonomous one")
    cost_timeliness_eur: float = _f64("EUR", "yield lost by sowing after the price book's reference dates")
    cost_total_eur: float = _f64("EUR", "the sum of the five costs")
    cost_total_eur_per_ha: float = _f64("EUR/ha", "the total per hectare of the farm")
    co2_kg: float = _f64("kg", "CO2 of the season: diesel, grid electricity and battery manufacture annualised "
                                "(B2022 IV-E factors of the price book)")


# ---------------------------------------------------------------------------------------------------------- vehicles
def _state_hours(state: str) -> str:
    return f"hours in state {state}"


@dataclass(frozen=True, kw_only=True)
class VehicleRecord(Record):
    """One vehicle of one scenario-year: a row of ``vehicles.parquet`` after its key columns."""

    table: ClassVar[str] = "vehicles"

    vehicle: int = _i64("the vehicle's number in its fleet, from 0; a mobile exchange's service vehicles are −1, −2, …")
    idle_h: float = _f64("h", _state_hours("idle"))
    rest_h: float = _f64("h", _state_hours("rest"))
    weather_h: float = _f64("h", _state_hours("weather"))
    transport_h: float = _f64("h", _state_hours("transport"))
    field_work_h: float = _f64("h", _state_hours("field_work"))
    charge_queue_h: float = _f64("h", _state_hours("charge_queue"))
    charge_h: float = _f64("h", _state_hours("charge"))
    runs: int = _i64("field runs (trips out to a field and back)")
    charges: int = _i64("conductive charging sessions")
    swaps: int = _i64("battery swaps")
    refuels: int = _i64("refuellings")
    field_area_ha: float = _f64("ha", "area worked")
    wheel_road_kwh: float = _f64("kWh", "energy at the wheels on the road")
    wheel_field_kwh: float = _f64("kWh", "energy at the wheels in the field")
    battery_drawn_kwh: float = _f64("kWh", "energy drawn from the battery")
    diesel_l: float = _f64("L", "diesel burnt")


# ---------------------------------------------------------------------------------------------------------- tasks
@dataclass(frozen=True, kw_only=True)
class TaskRecord(Record):
    """One field-task (a crop's operation on one field) of one scenario-year: a row of ``tasks.parquet``."""

    table: ClassVar[str] = "tasks"

    task: int = _i64("the task's index in the season's task list")
    period: str = _str("the farm's period the slot belongs to (e.g. spring, summer, autumn)")
    slot: int = _i64("the slot of the farm's slot table (work order), from 1")
    field: int = _i64("the field's number on the farm")
    crop: str = _str("the field's crop")
    operation: str = _str("the field operation (implement)")
    extra: bool = _bool("the period-end re-entry task of `period_end_task`")
    area_ha: float = _f64("ha", "area to work")
    distance_km: float = _f64("km", "road distance from the farmstead to the field")
    width_m: float = _f64("m", "working width of the implement")
    field_power_kw: float = _f64("kW", "power at the wheels while working the field")
    work_rate_ha_per_h: float = _f64("ha/h", "effective field capacity")
    opened_h: float = _f64("h", "when the task could first be worked (NaN: never)")
    completed_h: float = _f64("h", "when the task was completed (NaN: not within the season)")
    unfinished_ha: float = _f64("ha", "area left unworked at the end of the season")


# ---------------------------------------------------------------------------------------------------------- states
@dataclass(frozen=True, kw_only=True)
class StateRecord(Record):
    """One state change of one vehicle: a row of ``states.parquet``.

    The DES hands these over as columns (one array per field, :meth:`check_columns`), not as one object per row:
    a scenario-year has thousands of them.
    """

    table: ClassVar[str] = "states"

    vehicle: int = _i64("the vehicle's number in its fleet, from 0; a mobile exchange's service vehicles are −1, −2, …")
    state: str = _str("the state entered: " + ", ".join(f"`{s}`" for s in STATES))
    start_h: float = _f64("h", "when the vehicle entered the state, from the season start")
    end_h: float = _f64("h", "when it left it")

    @classmethod
    def check_columns(cls, columns: Mapping[str, Sequence[Any]]) -> None:
        """Raise :class:`RecordFieldError` unless ``columns`` has exactly this record's fields, of equal length."""
        names = cls.names()
        if tuple(columns) != names:
            raise RecordFieldError(f"StateRecord: columns {list(columns)}, expected exactly {list(names)}")
        lengths = {len(v) for v in columns.values()}
        if len(lengths) > 1:
            raise RecordFieldError(f"StateRecord: columns of unequal length {sorted(lengths)}")


#: The output records, by table, in the store's order.
RECORDS: dict[str, type[Record]] = {r.table: r for r in (RunRecord, VehicleRecord, TaskRecord, StateRecord)}

#: The key columns every stored table starts with (added by the batch): name, type, description.
KEY_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("system", "string", "the system's name"),
    ("<swept path>", "int64/float64/bool/string", "one column per swept config path, e.g. `vehicles.count`; null "
     "where the path is not varied at that point"),
    ("season", "string", "the weather season's label"),
    ("replicate", "int64", "the Monte Carlo replicate, from 0"),
)


# ---------------------------------------------------------------------------------------------------------- Arrow
def arrow_fields(record: type[Record]) -> list[pa.Field]:
    """The Arrow fields of ``record``'s columns, in order."""
    return [pa.field(name, col.arrow) for name, col in record.columns()]


def _arrow_value(v: Any, t: pa.DataType) -> Any:
    if v is None:
        return None
    if pa.types.is_integer(t):
        return None if isinstance(v, float) and math.isnan(v) else int(v)
    if pa.types.is_floating(t):
        return float(v)
    if pa.types.is_boolean(t):
        return bool(v)
    return str(v)


def arrow_columns(record: type[Record], rows: Sequence[Record]) -> dict[str, pa.Array]:
    """The columns of ``rows`` (records of type ``record``) as Arrow arrays of the declared types."""
    out: dict[str, pa.Array] = {}
    for name, col in record.columns():
        out[name] = pa.array([_arrow_value(getattr(r, name), col.arrow) for r in rows], type=col.arrow)
    return out


# ---------------------------------------------------------------------------------------------------------- docs
#: What the doc tables show for a column without a unit (text, flags, counts).
_NO_UNIT = "–"

_ARROW_NAMES = {pa.float64(): "float64", pa.int64(): "int64", pa.string(): "string", pa.bool_(): "bool"}


def type_name(t: pa.DataType) -> str:
    """The name the doc tables give an Arrow type (``float64``, ``int64``, ``string``, ``bool``)."""
    return _ARROW_NAMES.get(t, str(t))


def markdown_table(record: type[Record]) -> str:
    """The column table of ``record`` for docs/batch.md: ``| column | type | unit | description |``."""
    lines = ["| column | type | unit | description |", "|---|---|---|---|"]
    for name, col in record.columns():
        lines.append(f"| `{name}` | {type_name(col.arrow)} | {col.unit or _NO_UNIT} | {col.description} |")
    return "\n".join(lines)


def _markers(table: str) -> tuple[str, str]:
    return f"<!-- records:{table} (generated by `python -m fleetsim.records --write docs/batch.md`) -->", \
        f"<!-- /records:{table} -->"


def render_doc(text: str, records: Iterable[type[Record]] | None = None) -> str:
    """``text`` (a markdown document) with the block between each table's markers replaced by its column table.

    Raises :class:`ValueError` when a record's markers are absent.
    """
    for record in records if records is not None else RECORDS.values():
        start, end = _markers(record.table)
        pattern = re.compile(re.escape(start) + r"\n.*?" + re.escape(end), re.S)
        if not pattern.search(text):
            raise ValueError(f"no `{start}` … `{end}` block for the {record.table} table")
        text = pattern.sub(lambda _m: f"{start}\n{markdown_table(record)}\n{end}", text)
    return text


def parse_doc_tables(text: str) -> dict[str, list[tuple[str, str, str, str]]]:
    """The column tables of a document written by :func:`render_doc`: per table, ``(column, type, unit,
    description)`` rows as they stand in the text (for the test that the doc matches the records)."""
    out: dict[str, list[tuple[str, str, str, str]]] = {}
    for m in re.finditer(r"<!-- records:(\w+) .*?-->\n(.*?)\n<!-- /records:\1 -->", text, re.S):
        rows = []
        for line in m.group(2).splitlines()[2:]:
            cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
            unit = "" if cells[2] == _NO_UNIT else cells[2]
            rows.append((cells[0].strip("`"), cells[1], unit, " | ".join(cells[3:])))
        out[m.group(1)] = rows
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m fleetsim.records``: print the column tables; ``--write FILE``: rewrite FILE's tables in place."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args[:1] == ["--write"] and len(args) == 2:
        path = Path(args[1])
        path.write_text(render_doc(path.read_text(encoding="utf-8")), encoding="utf-8")
        return 0
    if args:
        sys.stderr.write("usage: python -m fleetsim.records [--write docs/batch.md]\n")
        return 2
    for table, record in RECORDS.items():
        sys.stdout.write(f"{table}.parquet (after the key columns):\n\n{markdown_table(record)}\n\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
