"""The look and the words of the report's figures: names, symbols and units of swept paths, colours, notes."""

from __future__ import annotations

import math
import re
import textwrap
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from fleetsim.report.results import Results

#: Readable names and units of the config paths the study sweeps; other paths get a name from their last part.
PATH_LABELS: dict[str, tuple[str, str, str]] = {
    # path: (name, symbol, unit)
    "vehicles.count": ("vehicles per system", r"$N_\mathrm{V}$", "-"),
    "vehicles.power_kw": ("vehicle power", r"$P_\mathrm{V}$", "kW"),
    "vehicles.battery.rated_kwh": ("battery capacity", r"$E_\mathrm{R}$", "kWh"),
    "energy_supply.charger_power_kw": ("charger power", r"$P_\mathrm{C}$", "kW"),
    "energy_supply.chargers": ("chargers", r"$N_\mathrm{C}$", "-"),
    "energy_supply.additional_batteries": ("additional batteries", r"$N_\mathrm{B}$", "-"),
    "farm.fields.distance_km": ("field distance", r"$D_\mathrm{F}$", "km"),
}
#: Mathtext of the two season lengths (SPEC §11).
TD = r"$T_\mathrm{D}$"
TSPRING = r"$T_\mathrm{spring}$"
#: The order in which swept paths take the roles of the factorial panels (x axis, panel column, line).
PANEL_PRIORITY: tuple[str, ...] = (
    "energy_supply.charger_power_kw",
    "vehicles.battery.rated_kwh",
    "vehicles.count",
    "energy_supply.chargers",
    "energy_supply.additional_batteries",
    "farm.fields.distance_km",
    "vehicles.power_kw",
)
_UNIT_SUFFIXES: tuple[tuple[str, str], ...] = (
    ("_l_per_min", "L/min"), ("_kwh", "kWh"), ("_kw", "kW"), ("_kmh", "km/h"), ("_km", "km"), ("_mm", "mm"),
    ("_ha", "ha"), ("_min", "min"), ("_h", "h"), ("_l", "L"), ("_kg", "kg"), ("_m", "m"),
)
STATE_COLOURS: dict[str, str] = {
    "field_work_days": "#4daf4a",
    "transport_days": "#a6761d",
    "charge_days": "#377eb8",
    "charge_queue_days": "#984ea3",
    "weather_days": "#999999",
    "rest_days": "#e6c98a",
}
SYSTEM_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                   "#bcbd22", "#17becf")
REF_GREYS = ("#333333", "#777777", "#aaaaaa")
REF_STYLES = (":", "-.", "--")
DPI = 150
NOTE_SIZE = 8
# Deterministic jitter of the season points in a box: the golden-ratio sequence, no random numbers.
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


# --------------------------------------------------------------------------- labels
def path_parts(path: str) -> tuple[str, str, str]:
    """(name, symbol, unit) of a config path; unknown paths take the unit from their suffix (``_kw`` → kW)."""
    if path in PATH_LABELS:
        return PATH_LABELS[path]
    last = path.rsplit(".", 1)[-1]
    for suffix, unit in _UNIT_SUFFIXES:
        if last.endswith(suffix):
            name = last[: -len(suffix)].replace("_", " ")
            return name, name, unit
    name = last.replace("_", " ")
    return name, name, "-"


def path_label(path: str) -> str:
    """Axis label of a swept path, e.g. ``charger power P_C [kW]``."""
    name, symbol, unit = path_parts(path)
    return f"{name} {symbol} [{unit}]" if symbol != name else f"{name} [{unit}]"


def value_label(path: str, value: Any) -> str:
    """Legend text of one swept value, e.g. ``N_V = 2`` or ``E_R = 50 kWh``."""
    _, symbol, unit = path_parts(path)
    return f"{symbol} = {fmt_value(value)}" + ("" if unit == "-" else f" {unit}")


def fmt_value(value: Any) -> str:
    if isinstance(value, float | np.floating) and float(value).is_integer():
        return str(int(value))
    if isinstance(value, float | np.floating):
        return f"{float(value):g}"
    return str(value)


def is_numeric(values: Iterable[Any]) -> bool:
    return all(isinstance(v, int | float | np.integer | np.floating) and not isinstance(v, bool | np.bool_) for v in values)


def sorted_values(col: pd.Series) -> list[Any]:
    values = col.dropna().unique().tolist()
    return sorted(values, key=float) if is_numeric(values) else sorted(values, key=str)


def system_colour(res: Results, system: str) -> str:
    return SYSTEM_COLOURS[res.systems.index(system) % len(SYSTEM_COLOURS)]


def file_stem(path: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", path)


def note(fig: Figure, lines: Sequence[str]) -> None:
    """Small text under the axes: what was selected, averaged or excluded."""
    # About 15 characters of 8-pt text per inch of figure width.
    width = int(fig.get_figwidth() * 15)
    text = "\n".join(textwrap.fill(line, width) for line in lines if line)
    if text:
        fig.text(0.0, -0.01, text, ha="left", va="top", fontsize=NOTE_SIZE, color="#333333")


def common_notes(res: Results, used_base: bool) -> list[str]:
    notes = []
    if used_base and res.mode != "none":
        notes.append(f"Sweep: each system at its base point ({base_text(res)}; base from {res.base_source}).")
    if res.n_error:
        notes.append(f"{res.n_error} of {len(res.runs)} scenario-years with status 'error' are excluded.")
    n_open = int((~res.ok["complete"].astype(bool)).sum())
    if n_open and not used_base:
        notes.append(f"{n_open} of the ok scenario-years did not finish all work (complete = False); their stored "
                     f"{TD} is included.")
    if res.runs["replicate"].nunique() > 1:
        notes.append(f"{res.runs['replicate'].nunique()} replicates per season are averaged first.")
    return notes


def base_text(res: Results) -> str:
    parts = []
    for system in res.systems:
        point = res.base.get(system, {})
        items = [value_label(p, point[p]) if p in point else f"{path_parts(p)[1]} as configured"
                 for p in res.applying.get(system, ())]
        if items:
            parts.append(f"{system}: " + ", ".join(items))
    return "; ".join(parts) if parts else "no swept value applies"

