"""Implement sets ``data/implements/*.csv`` (SPEC §5; columns in data/implements/README.md): read and checked."""

from __future__ import annotations

import csv
import math
from pathlib import Path

from fleetsim.exceptions import DataError
from fleetsim.paths import DATA_DIR
from fleetsim.physics.fieldwork import ASAE_MODELS, DEFAULT_TOOL_SPACING_M, IMPLEMENT_MODELS, ImplementSpec

#: The shipped implement sets (SPEC §5).
IMPLEMENTS_DIR: Path = DATA_DIR / "implements"
LAGNELOV_MODEL_IMPLEMENTS: Path = IMPLEMENTS_DIR / "lagnelov_model.csv"
LAGNELOV2020_TABLE_A2_IMPLEMENTS: Path = IMPLEMENTS_DIR / "lagnelov2020_table_a2.csv"

_REQUIRED_COLUMNS: tuple[str, ...] = (
    "operation", "name", "model", "a", "b", "c", "depth_cm", "uses_soil_factor", "power_kw_per_m",
    "width_m", "max_width_m", "tool_spacing_m", "draft_range_pct",
)
_OPTIONAL_COLUMNS: tuple[str, ...] = ("source",)
_TRUE = {"true", "yes", "1"}
_FALSE = {"false", "no", "0"}


def implements_file(name: str | Path) -> Path:
    """The file of an implement set named in a farm (``implements: lagnelov_model.csv``).

    An absolute path, or a path that exists from the working folder, is taken as it is; any other name is looked
    up in :data:`IMPLEMENTS_DIR`. The file need not exist (the caller reports that).
    """
    p = Path(name)
    return p if p.is_absolute() or p.exists() else IMPLEMENTS_DIR / p


def load_implements(path: str | Path) -> dict[str, ImplementSpec]:
    """Read an implement set (``data/implements/*.csv``, columns in data/implements/README.md).

    Parameters
    ----------
    path : the CSV file

    Returns
    -------
    operation name → :class:`~fleetsim.physics.fieldwork.ImplementSpec`, in file order.

    Raises
    ------
    DataError
        naming the file, the line and column, and the value: missing or unknown column, unknown model, a
        parameter missing for the model or given where the model does not use it, a non-number, a negative
        number, a zero width, a listed width above W_max, a duplicate operation.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise DataError(path, "file", str(path), f"cannot read the implement set: {exc.strerror}") from exc
    reader = csv.DictReader(text.splitlines())
    header = [h.strip() for h in (reader.fieldnames or [])]
    missing = [c for c in _REQUIRED_COLUMNS if c not in header]
    if missing:
        raise DataError(path, "line 1 (header)", ", ".join(missing), f"missing column(s); required: "
                        f"{', '.join(_REQUIRED_COLUMNS)}")
    unknown = [c for c in header if c not in _REQUIRED_COLUMNS + _OPTIONAL_COLUMNS]
    if unknown:
        raise DataError(path, "line 1 (header)", ", ".join(unknown), "unknown column(s); allowed: "
                        f"{', '.join(_REQUIRED_COLUMNS + _OPTIONAL_COLUMNS)}")
    reader.fieldnames = header
    specs: dict[str, ImplementSpec] = {}
    first_line: dict[str, int] = {}
    for row in reader:
        line = reader.line_num
        spec = _parse_implement_row(_Row(path, line, {k: (v or "").strip() for k, v in row.items() if k is not None}))
        if spec.operation in specs:
            raise DataError(path, f"line {line}, column 'operation'", spec.operation,
                            f"duplicate operation (first on line {first_line[spec.operation]})")
        specs[spec.operation] = spec
        first_line[spec.operation] = line
    if not specs:
        raise DataError(path, "file", "", "the implement set has no rows")
    return specs


class _Row:
    """One row of an implement set with the checks of its cells; every error names file, line, column, value."""

    def __init__(self, path: Path, line: int, cells: dict[str, str]) -> None:
        self.path, self.line, self.cells = path, line, cells
        self.model = ""  # set once the model column is checked; the messages name it

    def get(self, column: str) -> str:
        return self.cells.get(column, "")

    def error(self, column: str, value: object, what: str) -> DataError:
        return DataError(self.path, f"line {self.line}, column '{column}'", value, what)

    def number(self, column: str, *, required: bool, positive: bool = False) -> float | None:
        """The cell as a finite number ≥ 0 (> 0 with ``positive``); None when empty and not ``required``."""
        raw = self.get(column)
        if raw == "":
            if required:
                raise self.error(column, raw, f"missing parameter for model '{self.model}'")
            return None
        try:
            value = float(raw)
        except ValueError:
            raise self.error(column, raw, "not a number") from None
        if not math.isfinite(value):
            raise self.error(column, raw, "not a finite number")
        if value < 0:
            raise self.error(column, raw, "negative; must be ≥ 0")
        if positive and value == 0:
            raise self.error(column, raw, "must be > 0")
        return value

    def unused(self, column: str, users: str) -> None:
        """Reject a value in a column the row's model does not use."""
        if self.get(column) != "":
            raise self.error(column, self.cells[column], f"not used by model '{self.model}' (only by {users}); leave it empty")


def _parse_implement_row(row: _Row) -> ImplementSpec:
    """One :class:`ImplementSpec` from a row, its cells checked in column order of the README."""
    operation = row.get("operation")
    if not operation:
        raise row.error("operation", operation, "missing operation name")
    model = row.model = row.get("model")
    if model not in IMPLEMENT_MODELS:
        raise row.error("model", model, f"unknown model; allowed: {', '.join(IMPLEMENT_MODELS)}")
    asae = model in ASAE_MODELS
    a = row.number("a", required=asae)
    b = row.number("b", required=asae)
    c = row.number("c", required=asae)
    depth_cm = row.number("depth_cm", required=asae, positive=True)
    power_kw_per_m = row.number("power_kw_per_m", required=not asae)
    if asae:
        row.unused("power_kw_per_m", "empirical")
    else:
        for column in ("a", "b", "c", "depth_cm"):
            row.unused(column, ", ".join(ASAE_MODELS))
    tool_spacing_m = _tool_spacing_m(row)
    uses_soil_factor = _uses_soil_factor(row, asae)
    max_width_m = row.number("max_width_m", required=True, positive=True)
    assert max_width_m is not None
    width_m = row.number("width_m", required=False, positive=True)
    if width_m is not None and width_m > max_width_m:
        raise row.error("width_m", row.cells["width_m"], f"above max_width_m = {max_width_m:g} m")
    draft_range_pct = row.number("draft_range_pct", required=False)
    if draft_range_pct is not None and draft_range_pct > 100:
        raise row.error("draft_range_pct", row.cells["draft_range_pct"], "must be within 0…100 %")
    return ImplementSpec(
        operation=operation,
        name=row.get("name") or operation,
        model=model,  # type: ignore[arg-type]
        a=a,
        b=b,
        c=c,
        depth_cm=depth_cm,
        uses_soil_factor=uses_soil_factor,
        power_kw_per_m=power_kw_per_m,
        width_m=width_m,
        max_width_m=max_width_m,
        tool_spacing_m=tool_spacing_m,
        draft_range_pct=draft_range_pct,
    )


def _tool_spacing_m(row: _Row) -> float:
    """Width per tool or row [m]: given or the default for per-tool/per-row models, empty for the others."""
    if row.model in ("asae_per_tool", "asae_per_row"):
        spacing = row.number("tool_spacing_m", required=False, positive=True)
        return DEFAULT_TOOL_SPACING_M if spacing is None else spacing
    row.unused("tool_spacing_m", "asae_per_tool, asae_per_row")
    return DEFAULT_TOOL_SPACING_M


def _uses_soil_factor(row: _Row, asae: bool) -> bool:
    """``uses_soil_factor`` as a bool: true/false (yes/no, 1/0); empty means false for empirical implements."""
    raw = row.get("uses_soil_factor").lower()
    if raw in _TRUE:
        uses = True
    elif raw in _FALSE or (raw == "" and not asae):
        uses = False
    else:
        raise row.error("uses_soil_factor", row.get("uses_soil_factor"), "must be true or false")
    if uses and not asae:
        raise row.error("uses_soil_factor", row.cells["uses_soil_factor"],
                        "an empirical implement has no soil factor; use false")
    return uses
