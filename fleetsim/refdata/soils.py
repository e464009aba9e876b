"""The soil table ``data/soils.csv`` (SPEC §4.3): read, checked, looked up by name."""

from __future__ import annotations

import functools
from pathlib import Path

import pandas as pd

from fleetsim.exceptions import ConfigError, DataError
from fleetsim.paths import DATA_DIR
from fleetsim.physics.soil_parameters import (
    DEFAULT_DEPTH_MM,
    SOIL_COLUMNS,
    SoilParameters,
    normalise_soil_name,
    soil_problem,
)

#: The bundled soil table (SPEC §4.3).
SOILS_FILE: Path = DATA_DIR / "soils.csv"


def load_soils(path: str | Path = SOILS_FILE) -> dict[str, SoilParameters]:
    """Read a soil table (``data/soils.csv`` by default) into ``{name: SoilParameters}``.

    Names are normalised to lower case with underscores (``"Clay loam"`` → ``clay_loam``). A missing
    ``depth_mm`` column means :data:`~fleetsim.physics.soil_parameters.DEFAULT_DEPTH_MM` for every soil.

    Raises
    ------
    DataError : the file is missing, lacks a column, or a row holds a non-numeric or inconsistent value.
    """
    return dict(_load_soils_cached(str(Path(path).resolve())))


@functools.lru_cache(maxsize=8)
def _load_soils_cached(path: str) -> tuple[tuple[str, SoilParameters], ...]:
    file = Path(path)
    if not file.is_file():
        raise DataError(file, "file", str(file), "soil table not found")
    frame = pd.read_csv(file, dtype=str, keep_default_na=False)
    frame.columns = [c.strip() for c in frame.columns]
    missing = [c for c in SOIL_COLUMNS if c not in frame.columns and c != "depth_mm"]
    if missing:
        raise DataError(file, "header", list(frame.columns), f"missing column(s) {missing}")
    soils: dict[str, SoilParameters] = {}
    for i, row in enumerate(frame.to_dict("records")):
        line = f"row {i + 2}"  # header is line 1
        name = normalise_soil_name(row["name"])
        if not name:
            raise DataError(file, f"{line}, column name", row["name"], "empty soil name")
        if name in soils:
            raise DataError(file, f"{line}, column name", row["name"], "duplicate soil name")
        values = _soil_values(file, line, name, row)
        problem = soil_problem(values)
        if problem is not None:
            field, value, what = problem
            raise DataError(file, f"{line} ({name}), column {field}", value, what)
        soils[name] = SoilParameters(name=name, **values)
    if not soils:
        raise DataError(file, "rows", 0, "the soil table holds no soil")
    return tuple(soils.items())


def _soil_values(file: Path, line: str, name: str, row: dict[str, str]) -> dict[str, float]:
    """The numeric columns of one row; an empty ``depth_mm`` is the default depth."""
    values: dict[str, float] = {}
    for column in SOIL_COLUMNS[1:]:
        raw = row.get(column, "")
        if column == "depth_mm" and str(raw).strip() == "":
            values[column] = DEFAULT_DEPTH_MM
            continue
        try:
            values[column] = float(raw)
        except ValueError:
            raise DataError(file, f"{line} ({name}), column {column}", raw, "not a number") from None
    return values


def get_soil(
    name: str | SoilParameters, path: str | Path = SOILS_FILE, *, file: str | Path | None = None
) -> SoilParameters:
    """The soil called ``name`` in the soil table (``"clay loam"``, ``"clay_loam"`` and ``"Clay-Loam"`` alike).

    A :class:`SoilParameters` passes through unchanged. ``file`` names the configuration file the name came
    from, for the error message (default: the soil table).

    Raises
    ------
    ConfigError : the name is not in the table (the message lists the allowed names).
    """
    if isinstance(name, SoilParameters):
        return name
    soils = load_soils(path)
    key = normalise_soil_name(name)
    if key not in soils:
        raise ConfigError(path if file is None else file, "soil", name, f"one of {sorted(soils)}")
    return soils[key]
