"""B2022's three tractors and their operations (``data/parallel_hybrid/tractors.yaml``) and the reader.

Frozen records with units in their names; a missing key, a negative power or a share outside (0, 1] is a
DataError naming the file and the field. :func:`default_tractors` is the bundled file, read once per process.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from fleetsim.exceptions import DataError
from fleetsim.paths import DATA_DIR

DEFAULT_TRACTORS_PATH: Path = DATA_DIR / "parallel_hybrid" / "tractors.yaml"


@dataclass(frozen=True)
class OperationLoad:
    """One operation of a tractor: its yearly time share, mean shaft power and fleetsim's trace settings."""

    name: str
    share: float
    mean_kw: float
    speed_ratio: float
    cv: float


@dataclass(frozen=True)
class TractorLoads:
    """One of B2022's tractors (§III): rated power, annual hours, operations, the machine's thermal time constant,
    the conventional tractor's Opex (Table 4) and fleetsim's rated engine speed."""

    name: str
    rated_kw: float
    rated_speed_rpm: float
    hours_per_year: float
    conventional_opex_eur_per_year: float
    tau_s: float
    operations: tuple[OperationLoad, ...]

    @property
    def shares(self) -> tuple[float, ...]:
        """The operations' time shares renormalised to sum to 1 (the heavy tractor's printed shares sum to 0.825)."""
        total = sum(o.share for o in self.operations)
        return tuple(o.share / total for o in self.operations)


@dataclass(frozen=True)
class TractorSet:
    """The file: the generator's seed and settings and the tractors by name."""

    seed: int
    trace_s: int
    correlation_time_s: float
    diesel_eur_per_l: float
    tractors: dict[str, TractorLoads]


def _number(data: dict[str, Any], key: str, where: str, path: Path, low: float = 0.0, high: float = float("inf"),
            low_open: bool = True) -> float:
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise DataError(path, f"field '{where}.{key}'", value, "a number is needed")
    if (value <= low if low_open else value < low) or value > high:
        raise DataError(path, f"field '{where}.{key}'", value, f"must be in {'(' if low_open else '['}{low}, {high}]")
    return float(value)


def read_tractors(path: Path = DEFAULT_TRACTORS_PATH) -> TractorSet:
    """Read and check ``path``."""
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise DataError(path, "(file)", str(path), f"cannot be read ({exc})") from None
    tractors = {}
    for name, t in (data.get("tractors") or {}).items():
        where = f"tractors.{name}"
        ops = []
        for i, o in enumerate(t.get("operations") or []):
            w = f"{where}.operations[{i}]"
            ops.append(OperationLoad(str(o.get("name", "")), _number(o, "share", w, path, high=1.0),
                                     _number(o, "mean_kw", w, path), _number(o, "speed_ratio", w, path, high=1.2),
                                     _number(o, "cv", w, path, low=0.0, low_open=False, high=2.0)))
        if not ops:
            raise DataError(path, f"field '{where}.operations'", [], "a tractor needs its operations")
        tractors[name] = TractorLoads(name, _number(t, "rated_kw", where, path), _number(t, "rated_speed_rpm", where, path),
                                      _number(t, "hours_per_year", where, path, high=8760.0),
                                      _number(t, "conventional_opex_eur_per_year", where, path),
                                      _number(t, "tau_s", where, path), tuple(ops))
    return TractorSet(int(data.get("seed", 0)), int(_number(data, "trace_s", "(top)", path)),
                      _number(data, "correlation_time_s", "(top)", path), _number(data, "diesel_eur_per_l", "(top)", path),
                      tractors)


@functools.cache
def default_tractors() -> TractorSet:
    """The bundled ``data/parallel_hybrid/tractors.yaml``."""
    return read_tractors(DEFAULT_TRACTORS_PATH)


DEFAULT_TABLES_PATH: Path = DATA_DIR / "parallel_hybrid" / "b2022_tables.yaml"


@dataclass(frozen=True)
class PaperTables:
    """B2022's Tables 1, 3 and 4 as printed (``data/parallel_hybrid/b2022_tables.yaml``): per tractor and variant,
    the Opex change and the grid share of each operation [%], and the best variants' specs and costs."""

    opex_change_pct: dict[str, dict[str, dict[str, float]]]
    grid_share_pct: dict[str, dict[str, dict[str, float]]]
    table4: dict[str, dict[str, dict[str, float]]]
    conventional_engine_kw: dict[str, float]


@functools.cache
def paper_tables(path: Path = DEFAULT_TABLES_PATH) -> PaperTables:
    """Read B2022's printed tables (a missing section is a DataError naming it)."""
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise DataError(path, "(file)", str(path), f"cannot be read ({exc})") from None
    for key in ("table1_opex_change_pct", "table3_grid_share_pct", "table4", "conventional_engine_kw"):
        if not isinstance(data.get(key), dict):
            raise DataError(path, f"field '{key}'", data.get(key), "a section of the file is missing")
    return PaperTables(data["table1_opex_change_pct"], data["table3_grid_share_pct"], data["table4"],
                       {k: float(v) for k, v in data["conventional_engine_kw"].items()})
