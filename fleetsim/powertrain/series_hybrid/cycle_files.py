"""Duty cycles on disk: the CSV format with columns time_s, speed_m_s, traction_kw, pto_kw, hydraulic_kw,
operation (one row per step)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from fleetsim.exceptions import DataError
from fleetsim.powertrain.series_hybrid.model import DutyCycle

CYCLE_COLUMNS: tuple[str, ...] = ("time_s", "speed_m_s", "traction_kw", "pto_kw", "hydraulic_kw", "operation")


def read_duty_cycle_csv(path: Path | str) -> DutyCycle:
    """Read a cycle file with columns time_s, speed_m_s, traction_kw, pto_kw, hydraulic_kw, operation.

    The step is the (constant) spacing of ``time_s``.

    Raises
    ------
    DataError
        The file cannot be read, a column is missing (named), values are not numeric, or the step is not constant.
    """
    path = Path(path)
    try:
        frame = pd.read_csv(path, dtype={"operation": str})
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise DataError(path, "file", None, f"cannot be read: {exc}") from exc
    for column in CYCLE_COLUMNS:
        if column not in frame.columns:
            raise DataError(path, f"column '{column}'", None, "missing")
    numeric = {}
    for column in CYCLE_COLUMNS[:-1]:
        values = pd.to_numeric(frame[column], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(np.isnan(values))
        if bad.size:
            raise DataError(path, f"column '{column}', row {bad[0] + 2}", frame[column].iloc[bad[0]], "not a number")
        numeric[column] = values
    time_s = numeric["time_s"]
    steps = np.diff(time_s)
    if time_s.size < 1 or (steps.size and not np.allclose(steps, steps[0])) or (steps.size and steps[0] <= 0):
        raise DataError(path, "column 'time_s'", None, "must be increasing with a constant step")
    dt_s = float(steps[0]) if steps.size else 1.0
    return DutyCycle(
        time_s=time_s,
        speed_m_s=numeric["speed_m_s"],
        traction_kw=numeric["traction_kw"],
        pto_kw=numeric["pto_kw"],
        hydraulic_kw=numeric["hydraulic_kw"],
        operation=frame["operation"].fillna("").to_numpy(dtype=str),
        dt_s=dt_s,
        source=str(path),
    )


def write_duty_cycle_csv(cycle: DutyCycle, path: Path | str) -> Path:
    """Write a cycle in the format :func:`read_duty_cycle_csv` reads; returns the path."""
    path = Path(path)
    frame = pd.DataFrame({column: getattr(cycle, column) for column in CYCLE_COLUMNS})
    frame.to_csv(path, index=False, float_format="%.10g")
    return path
