"""Field work: forces, implement draft and power, work rate, implement width (SPEC §5, L2020 §2.6).

Pure, vectorised functions (scalars or numpy arrays) plus the implement-set data type and its loader.
Equation numbers are those of Lagnelöv et al. (2020), "L2020"; where SPEC §16 resolves a typo or ambiguity of
the paper, the SPEC choice is implemented and named in the docstring.

Units: force [N], power [kW], speed [km/h] (converted to v [m/s] inside force × speed), width [m], area [ha].
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import yaml

from fleetsim.exceptions import DataError, PhysicsError
from fleetsim.paths import DATA_DIR

ArrayLike = npt.ArrayLike
FloatOrArray = float | np.ndarray

#: Default file of the vehicle, road and field constants (SPEC §5–§8).
PHYSICS_DEFAULTS_PATH: Path = DATA_DIR / "physics_defaults.yaml"
#: The shipped implement sets (SPEC §5).
IMPLEMENTS_DIR: Path = DATA_DIR / "implements"
LAGNELOV_MODEL_IMPLEMENTS: Path = IMPLEMENTS_DIR / "lagnelov_model.csv"
LAGNELOV2020_TABLE_A2_IMPLEMENTS: Path = IMPLEMENTS_DIR / "lagnelov2020_table_a2.csv"

#: km/h → m/s
KMH_PER_M_S = 3.6

ImplementModel = Literal["asae_per_m", "asae_per_tool", "asae_per_row", "empirical"]
WidthRule = Literal["power_limited", "fixed"]

IMPLEMENT_MODELS: tuple[str, ...] = ("asae_per_m", "asae_per_tool", "asae_per_row", "empirical")
ASAE_MODELS: tuple[str, ...] = ("asae_per_m", "asae_per_tool", "asae_per_row")
WIDTH_RULES: tuple[str, ...] = ("power_limited", "fixed")


def _out(x: np.ndarray | float) -> FloatOrArray:
    """Return a Python float for 0-d results, the array otherwise."""
    arr = np.asarray(x, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


# --------------------------------------------------------------------------------------------------------------
# Forces on the vehicle without the implement (Eq. 4–8, 10, 12)
# --------------------------------------------------------------------------------------------------------------


def motion_resistance_ratio(bn: ArrayLike, slip: ArrayLike) -> FloatOrArray:
    """ASAE D497 motion-resistance ratio 1/B_n + 0.04 + 0.5 s/√B_n [-] (L2020 Eq. 12, SPEC §16).

    L2020 Eq. 12 prints 0.05 s; ASAE D497 and the authors' model use 0.5 s, and so does fleetsim (SPEC §16).
    Eq. 12's division by 1000 only converts N to kN and is not applied here (this module works in N).

    Parameters
    ----------
    bn : mobility number B_n [-]
    slip : wheel slip s [decimal]
    """
    bn_ = np.asarray(bn, dtype=float)
    return _out(1.0 / bn_ + 0.04 + 0.5 * np.asarray(slip, dtype=float) / np.sqrt(bn_))


def drag_force_n(
    speed_kmh: ArrayLike, *, drag_coefficient: float, frontal_area_m2: float, air_density_kg_m3: float
) -> FloatOrArray:
    """Aerodynamic drag ½ ρ v² C_D A [N] (L2020 Eq. 7), v = speed / 3.6 [m/s], still air.

    Parameters
    ----------
    speed_kmh : vehicle speed [km/h]
    drag_coefficient : C_D [-]
    frontal_area_m2 : A [m^2]
    air_density_kg_m3 : ρ_air [kg/m^3]
    """
    v = np.asarray(speed_kmh, dtype=float) / KMH_PER_M_S
    return _out(0.5 * air_density_kg_m3 * v**2 * drag_coefficient * frontal_area_m2)


def no_task_force_n(
    mass_kg: ArrayLike,
    speed_kmh: ArrayLike,
    *,
    rolling_resistance: float = 0.1,
    bn: float = 55.0,
    slip: float = 0.2,
    gradient_deg: float = 1.0,
    drag_coefficient: float = 0.9,
    frontal_area_m2: float = 2.0,
    air_density_kg_m3: float = 1.225,
    g_m_s2: float = 9.81,
) -> FloatOrArray:
    """Force on the vehicle in the field besides the implement, F_nt [N] (L2020 Eq. 10 without F_D, Eq. 12).

    F_nt = F_rr + F_MR + F_grad + F_drag with, for F_N = m g,
    F_rr = C_rr F_N (Eq. 8), F_MR = F_N (1/B_n + 0.04 + 0.5 s/√B_n) (Eq. 12 as SPEC §16),
    F_grad = F_N sin(α) (Eq. 6), F_drag = ½ ρ v² C_D A (Eq. 7); no acceleration in the field (F_a = 0).
    L2020 Eq. 11 adds F_MR to the draft; here it belongs to the vehicle, which gives the same P_field.

    Parameters
    ----------
    mass_kg : vehicle mass m [kg]
    speed_kmh : field speed S [km/h]
    rolling_resistance : C_rr in the field [-]
    bn : ASAE mobility number B_n [-]
    slip : wheel slip s [decimal]
    gradient_deg : field gradient α [°]
    drag_coefficient : C_D [-]
    frontal_area_m2 : A [m^2]
    air_density_kg_m3 : ρ_air [kg/m^3]
    g_m_s2 : gravitational acceleration [m/s^2]

    Returns
    -------
    F_nt [N]; 5938.9 N for 3200 kg at 5 km/h with the defaults (8.25 kW).
    """
    normal_force_n = np.asarray(mass_kg, dtype=float) * g_m_s2
    rolling = rolling_resistance * normal_force_n
    motion = normal_force_n * motion_resistance_ratio(bn, slip)
    gradient = normal_force_n * math.sin(math.radians(gradient_deg))
    drag = drag_force_n(
        speed_kmh,
        drag_coefficient=drag_coefficient,
        frontal_area_m2=frontal_area_m2,
        air_density_kg_m3=air_density_kg_m3,
    )
    return _out(rolling + motion + gradient + drag)


def force_power_kw(force_n: ArrayLike, speed_kmh: ArrayLike) -> FloatOrArray:
    """Power of a force at a speed, F v / 1000 [kW] (L2020 Eq. 9), v = speed / 3.6 [m/s].

    Parameters
    ----------
    force_n : force [N]
    speed_kmh : speed [km/h]
    """
    return _out(np.asarray(force_n, dtype=float) * np.asarray(speed_kmh, dtype=float) / KMH_PER_M_S / 1000.0)


def no_task_power_kw(mass_kg: ArrayLike, speed_kmh: ArrayLike, **constants: float) -> FloatOrArray:
    """Power of the no-task force, F_nt v [kW] (L2020 Eq. 9–10); ``constants`` as :func:`no_task_force_n`."""
    return force_power_kw(no_task_force_n(mass_kg, speed_kmh, **constants), speed_kmh)


# --------------------------------------------------------------------------------------------------------------
# Implement draft and power (Eq. 11), work rate (Eq. 13)
# --------------------------------------------------------------------------------------------------------------


def asae_draft_n(
    a: ArrayLike,
    b: ArrayLike,
    c: ArrayLike,
    speed_kmh: ArrayLike,
    soil_factor: ArrayLike,
    units: ArrayLike,
    depth_cm: ArrayLike = 1.0,
) -> FloatOrArray:
    """ASAE D497 implement draft F_D = (A + B S + C S²) f_i × units × T [N] (L2020 Eq. 11 without F_MR).

    T is the tillage depth in cm for primary tillage (Eq. 11's 100 D_T with D_T in m) and 1 for the others.

    Parameters
    ----------
    a, b, c : ASAE machine parameters A [N], B [N h/km], C [N h²/km²] per unit (and per cm of depth)
    speed_kmh : field speed S [km/h]
    soil_factor : soil texture adjustment f_i [-]
    units : working width [m] or number of tools/rows [-]
    depth_cm : tillage depth T [cm], 1 for non-tillage implements
    """
    s = np.asarray(speed_kmh, dtype=float)
    per_unit = np.asarray(a, dtype=float) + np.asarray(b, dtype=float) * s + np.asarray(c, dtype=float) * s**2
    return _out(per_unit * np.asarray(soil_factor, dtype=float) * np.asarray(units, dtype=float)
                * np.asarray(depth_cm, dtype=float))


def work_rate_ha_per_h(width_m: ArrayLike, speed_kmh: ArrayLike, field_efficiency: ArrayLike = 0.8) -> FloatOrArray:
    """Overall rate of work C_o = W S η_field / 10 [ha/h] (L2020 Eq. 13).

    Parameters
    ----------
    width_m : implement width W [m]
    speed_kmh : field speed S [km/h]
    field_efficiency : η_field [decimal]
    """
    return _out(np.asarray(width_m, dtype=float) * np.asarray(speed_kmh, dtype=float)
                * np.asarray(field_efficiency, dtype=float) / 10.0)


def field_power_kw(no_task_force_n: ArrayLike, speed_kmh: ArrayLike, implement_power_kw: ArrayLike) -> FloatOrArray:
    """Total field power P_field = F_nt v + P_implement [kW] (L2020 Eq. 9–10).

    Parameters
    ----------
    no_task_force_n : F_nt of :func:`no_task_force_n` [N]
    speed_kmh : field speed S [km/h]
    implement_power_kw : implement power [kW]
    """
    return _out(np.asarray(force_power_kw(no_task_force_n, speed_kmh)) + np.asarray(implement_power_kw, dtype=float))


# --------------------------------------------------------------------------------------------------------------
# Implement sets (data/implements/*.csv)
# --------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ImplementSpec:
    """One row of an implement set: the implement used for one operation (SPEC §5).

    Attributes
    ----------
    operation : the operation it performs ("cultivate", "harrow", "fertilise", "sow", "roll", "plough", "spray")
    name : the implement ("field cultivator", ...)
    model : "asae_per_m" | "asae_per_tool" | "asae_per_row" (ASAE D497 draft, Eq. 11) or "empirical" (kW per m)
    a, b, c : ASAE parameters per unit [N], [N h/km], [N h²/km²]; None for empirical implements
    depth_cm : tillage depth T [cm] (1 for non-tillage ASAE implements); None for empirical implements
    uses_soil_factor : whether f_i applies (False: f_i = 1 whatever the soil)
    power_kw_per_m : implement power per metre of width [kW/m], empirical implements only
    width_m : the listed width for ``width_rule: fixed`` [m]; None means ``max_width_m``
    max_width_m : the largest implement available, W_max [m]
    tool_spacing_m : width per tool or row for ASAE per-tool/per-row implements [m]
    draft_range_pct : the ASAE ± range of draft [%], data for stochastic runs; None when none is published
    """

    operation: str
    name: str
    model: ImplementModel
    a: float | None
    b: float | None
    c: float | None
    depth_cm: float | None
    uses_soil_factor: bool
    power_kw_per_m: float | None
    width_m: float | None
    max_width_m: float
    tool_spacing_m: float = 0.2
    draft_range_pct: float | None = None

    @property
    def fixed_width_m(self) -> float:
        """The width used by ``width_rule: fixed`` [m]: the listed width, or W_max when none is listed."""
        return self.width_m if self.width_m is not None else self.max_width_m

    def units(self, width_m: ArrayLike) -> FloatOrArray:
        """ASAE ``units`` of Eq. 11 for a width: the width [m], or tools/rows = width / tool spacing [-]."""
        w = np.asarray(width_m, dtype=float)
        if self.model in ("asae_per_tool", "asae_per_row"):
            return _out(w / self.tool_spacing_m)
        return _out(w)


def implement_power_kw(
    spec: ImplementSpec,
    width_m: ArrayLike,
    speed_kmh: ArrayLike = 5.0,
    soil_factor: ArrayLike = 1.0,
    draft_correction: ArrayLike = 1.0,
) -> FloatOrArray:
    """Power drawn by an implement [kW] (L2020 Eq. 9, 11; empirical rows of Table A.2).

    ASAE implements: F_D v with F_D of :func:`asae_draft_n`, units = width (per m) or width / tool spacing (per
    tool, per row; not rounded to whole tools). Empirical implements: power_kw_per_m × width, independent of
    speed (measured at the working speed). ``draft_correction`` scales both kinds. f_i is 1 for implements with
    ``uses_soil_factor`` False.

    Parameters
    ----------
    spec : the implement
    width_m : working width W [m]
    speed_kmh : field speed S [km/h]
    soil_factor : f_i [-]
    draft_correction : multiplier on implement draft [-]

    Returns
    -------
    implement power [kW]; Table A.2 cultivator at 2.6 m, 5 km/h: 33.6 kW.
    """
    corr = np.asarray(draft_correction, dtype=float)
    if spec.model == "empirical":
        assert spec.power_kw_per_m is not None
        return _out(spec.power_kw_per_m * np.asarray(width_m, dtype=float) * corr)
    assert spec.a is not None and spec.b is not None and spec.c is not None and spec.depth_cm is not None
    f_i = soil_factor if spec.uses_soil_factor else 1.0
    draft = asae_draft_n(spec.a, spec.b, spec.c, speed_kmh, f_i, spec.units(width_m), spec.depth_cm)
    return _out(np.asarray(force_power_kw(draft, speed_kmh)) * corr)


def power_limited_width_m(
    spec: ImplementSpec,
    vehicle_power_kw: ArrayLike,
    no_task_power_kw: ArrayLike,
    speed_kmh: ArrayLike = 5.0,
    soil_factor: ArrayLike = 1.0,
    draft_correction: ArrayLike = 1.0,
) -> FloatOrArray:
    """Widest implement the vehicle's power allows, W = min(W_max, W: P_field(W) = P_V) [m] (SPEC §5).

    Every shipped model is linear in W through the origin (P_implement = p W), so
    W = (P_V − P_nt) / p, capped at W_max; with p = 0 the width is W_max.

    Parameters
    ----------
    spec : the implement
    vehicle_power_kw : P_V at the wheels [kW]
    no_task_power_kw : F_nt v [kW]
    speed_kmh, soil_factor, draft_correction : as :func:`implement_power_kw`

    Raises
    ------
    PhysicsError
        when the vehicle cannot even move itself in the field (P_nt ≥ P_V).
    """
    spare_kw = np.asarray(vehicle_power_kw, dtype=float) - np.asarray(no_task_power_kw, dtype=float)
    if np.any(spare_kw <= 0):
        raise PhysicsError(
            f"operation '{spec.operation}': the no-task power {np.max(no_task_power_kw):.2f} kW leaves no power "
            f"for the implement within the vehicle power {np.min(vehicle_power_kw):.2f} kW"
        )
    per_m_kw = np.asarray(implement_power_kw(spec, 1.0, speed_kmh, soil_factor, draft_correction))
    with np.errstate(divide="ignore"):
        width = np.where(per_m_kw > 0, spare_kw / np.where(per_m_kw > 0, per_m_kw, 1.0), np.inf)
    return _out(np.minimum(width, spec.max_width_m))


@dataclass(frozen=True)
class FieldOperation:
    """The result of matching an implement to a vehicle for one operation (SPEC §5).

    Attributes
    ----------
    operation : operation name
    width_m : implement width W [m]
    implement_power_kw : implement power [kW]
    no_task_power_kw : F_nt v [kW]
    field_power_kw : P_field = F_nt v + P_implement [kW]
    work_rate_ha_per_h : C_o [ha/h]
    """

    operation: str
    width_m: float
    implement_power_kw: float
    no_task_power_kw: float
    field_power_kw: float
    work_rate_ha_per_h: float


def field_operation(
    spec: ImplementSpec,
    *,
    vehicle_power_kw: float,
    mass_kg: float,
    width_rule: WidthRule = "power_limited",
    soil_factor: float = 1.0,
    draft_correction: float = 1.0,
    speed_kmh: float = 5.0,
    field_efficiency: float = 0.8,
    rolling_resistance: float = 0.1,
    bn: float = 55.0,
    slip: float = 0.2,
    gradient_deg: float = 1.0,
    drag_coefficient: float = 0.9,
    frontal_area_m2: float = 2.0,
    air_density_kg_m3: float = 1.225,
    g_m_s2: float = 9.81,
) -> FieldOperation:
    """Width, powers and work rate of one operation for one vehicle (SPEC §5; L2020 Eq. 9–13).

    ``width_rule``: ``"power_limited"`` uses :func:`power_limited_width_m`; ``"fixed"`` uses the listed width
    (``spec.fixed_width_m``) and rejects P_field > P_V. Defaults mirror SPEC §5 / data/physics_defaults.yaml;
    :func:`field_constants` turns that file into these keywords.

    Parameters
    ----------
    spec : the implement
    vehicle_power_kw : P_V at the wheels [kW]
    mass_kg : vehicle mass [kg]
    width_rule : "power_limited" | "fixed"
    soil_factor : f_i [-]
    draft_correction : multiplier on implement draft [-]
    speed_kmh : field speed S [km/h]
    field_efficiency : η_field [decimal]
    rolling_resistance, bn, slip, gradient_deg, drag_coefficient, frontal_area_m2, air_density_kg_m3, g_m_s2 :
        as :func:`no_task_force_n`

    Raises
    ------
    PhysicsError
        with ``fixed`` when P_field exceeds P_V, or when P_nt ≥ P_V.
    ValueError
        for an unknown ``width_rule``.
    """
    nt_force = no_task_force_n(
        mass_kg,
        speed_kmh,
        rolling_resistance=rolling_resistance,
        bn=bn,
        slip=slip,
        gradient_deg=gradient_deg,
        drag_coefficient=drag_coefficient,
        frontal_area_m2=frontal_area_m2,
        air_density_kg_m3=air_density_kg_m3,
        g_m_s2=g_m_s2,
    )
    nt_power = float(force_power_kw(nt_force, speed_kmh))
    if width_rule == "power_limited":
        width = float(power_limited_width_m(spec, vehicle_power_kw, nt_power, speed_kmh, soil_factor,
                                            draft_correction))
    elif width_rule == "fixed":
        width = spec.fixed_width_m
    else:
        raise ValueError(f"width_rule {width_rule!r}: allowed are {', '.join(WIDTH_RULES)}")
    impl_power = float(implement_power_kw(spec, width, speed_kmh, soil_factor, draft_correction))
    total = nt_power + impl_power
    # Power-limited widths meet P_V to rounding; only a listed width can genuinely exceed it.
    if width_rule == "fixed" and total > vehicle_power_kw * (1.0 + 1e-12):
        raise PhysicsError(
            f"operation '{spec.operation}' ({spec.name}, fixed width {width:g} m): field power {total:.2f} kW "
            f"exceeds the vehicle power limit {vehicle_power_kw:.2f} kW"
        )
    return FieldOperation(
        operation=spec.operation,
        width_m=width,
        implement_power_kw=impl_power,
        no_task_power_kw=nt_power,
        field_power_kw=total,
        work_rate_ha_per_h=float(work_rate_ha_per_h(width, speed_kmh, field_efficiency)),
    )


# --------------------------------------------------------------------------------------------------------------
# Loaders: implement sets, physics defaults
# --------------------------------------------------------------------------------------------------------------

_REQUIRED_COLUMNS: tuple[str, ...] = (
    "operation", "name", "model", "a", "b", "c", "depth_cm", "uses_soil_factor", "power_kw_per_m",
    "width_m", "max_width_m", "tool_spacing_m", "draft_range_pct",
)
_OPTIONAL_COLUMNS: tuple[str, ...] = ("source",)
_TRUE = {"true", "yes", "1"}
_FALSE = {"false", "no", "0"}
DEFAULT_TOOL_SPACING_M = 0.2


def load_implements(path: str | Path) -> dict[str, ImplementSpec]:
    """Read an implement set (``data/implements/*.csv``, columns in data/implements/README.md).

    Parameters
    ----------
    path : the CSV file

    Returns
    -------
    operation name → :class:`ImplementSpec`, in file order.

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
        spec = _parse_implement_row(path, line, {k: (v or "").strip() for k, v in row.items() if k is not None})
        if spec.operation in specs:
            raise DataError(path, f"line {line}, column 'operation'", spec.operation,
                            f"duplicate operation (first on line {first_line[spec.operation]})")
        specs[spec.operation] = spec
        first_line[spec.operation] = line
    if not specs:
        raise DataError(path, "file", "", "the implement set has no rows")
    return specs


def _parse_implement_row(path: Path, line: int, row: dict[str, str]) -> ImplementSpec:
    def where(column: str) -> str:
        return f"line {line}, column '{column}'"

    def number(column: str, *, required: bool, positive: bool = False) -> float | None:
        raw = row.get(column, "")
        if raw == "":
            if required:
                raise DataError(path, where(column), raw, f"missing parameter for model '{model}'")
            return None
        try:
            value = float(raw)
        except ValueError:
            raise DataError(path, where(column), raw, "not a number") from None
        if not math.isfinite(value):
            raise DataError(path, where(column), raw, "not a finite number")
        if value < 0:
            raise DataError(path, where(column), raw, "negative; must be ≥ 0")
        if positive and value == 0:
            raise DataError(path, where(column), raw, "must be > 0")
        return value

    def unused(column: str, users: str) -> None:
        if row.get(column, "") != "":
            raise DataError(path, where(column), row[column],
                            f"not used by model '{model}' (only by {users}); leave it empty")

    operation = row.get("operation", "")
    if not operation:
        raise DataError(path, where("operation"), operation, "missing operation name")
    model = row.get("model", "")
    if model not in IMPLEMENT_MODELS:
        raise DataError(path, where("model"), model, f"unknown model; allowed: {', '.join(IMPLEMENT_MODELS)}")
    asae = model in ASAE_MODELS
    a = number("a", required=asae)
    b = number("b", required=asae)
    c = number("c", required=asae)
    depth_cm = number("depth_cm", required=asae, positive=True)
    power_kw_per_m = number("power_kw_per_m", required=not asae)
    if asae:
        unused("power_kw_per_m", "empirical")
    else:
        for column in ("a", "b", "c", "depth_cm"):
            unused(column, ", ".join(ASAE_MODELS))
    if model in ("asae_per_tool", "asae_per_row"):
        spacing = number("tool_spacing_m", required=False, positive=True)
        tool_spacing_m = DEFAULT_TOOL_SPACING_M if spacing is None else spacing
    else:
        unused("tool_spacing_m", "asae_per_tool, asae_per_row")
        tool_spacing_m = DEFAULT_TOOL_SPACING_M
    raw_soil = row.get("uses_soil_factor", "").lower()
    if raw_soil in _TRUE:
        uses_soil_factor = True
    elif raw_soil in _FALSE or (raw_soil == "" and not asae):
        uses_soil_factor = False
    else:
        raise DataError(path, where("uses_soil_factor"), row.get("uses_soil_factor", ""),
                        "must be true or false")
    if uses_soil_factor and not asae:
        raise DataError(path, where("uses_soil_factor"), row["uses_soil_factor"],
                        "an empirical implement has no soil factor; use false")
    max_width_m = number("max_width_m", required=True, positive=True)
    assert max_width_m is not None
    width_m = number("width_m", required=False, positive=True)
    if width_m is not None and width_m > max_width_m:
        raise DataError(path, where("width_m"), row["width_m"], f"above max_width_m = {max_width_m:g} m")
    draft_range_pct = number("draft_range_pct", required=False)
    if draft_range_pct is not None and draft_range_pct > 100:
        raise DataError(path, where("draft_range_pct"), row["draft_range_pct"], "must be within 0…100 %")
    return ImplementSpec(
        operation=operation,
        name=row.get("name", "") or operation,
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


def load_physics_defaults(path: str | Path = PHYSICS_DEFAULTS_PATH) -> dict[str, Any]:
    """Read the vehicle, road and field constants (``data/physics_defaults.yaml``, SPEC §5–§8).

    Raises
    ------
    DataError
        when the file is not a mapping, or a constant is not a finite non-negative number.
    """
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise DataError(path, "file", str(path), f"cannot read the physics defaults: {exc}") from exc
    if not isinstance(data, dict):
        raise DataError(path, "top level", type(data).__name__, "must be a mapping of constant name → value")
    for key, value in data.items():
        values = value.items() if isinstance(value, dict) else [(None, value)]
        for sub, v in values:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                location = f"key '{key}'" + (f" → '{sub}'" if sub is not None else "")
                raise DataError(path, location, v, "must be a finite number ≥ 0")
    return data


@lru_cache(maxsize=1)
def _default_soil_texture_factors() -> Mapping[str, float]:
    return MappingProxyType(dict(load_physics_defaults()["soil_texture_factor"]))


def soil_texture_factor(texture: str, defaults: Mapping[str, Any] | None = None) -> float:
    """ASAE soil texture factor f_i for a soil name (SPEC §5): clay loam 1.0, loam 0.85, sandy loam 0.65.

    Parameters
    ----------
    texture : soil name as in data/soils.csv ("clay_loam", "loam", "sandy_loam"); case, spaces and hyphens for
        underscores are accepted ("Clay loam", "Clay-Loam")
    defaults : the physics defaults; read from data/physics_defaults.yaml when None

    Raises
    ------
    KeyError
        for a soil without a factor; the message lists the known soils.
    """
    table = defaults["soil_texture_factor"] if defaults is not None else _default_soil_texture_factors()
    try:
        return float(table[texture.strip().lower().replace(" ", "_").replace("-", "_")])
    except KeyError:
        raise KeyError(f"no soil texture factor for {texture!r}; known: {', '.join(table)}") from None


#: physics_defaults.yaml key → keyword of :func:`field_operation`.
FIELD_CONSTANT_KEYS: dict[str, str] = {
    "field_speed_kmh": "speed_kmh",
    "field_efficiency": "field_efficiency",
    "rolling_resistance_field": "rolling_resistance",
    "motion_resistance_bn": "bn",
    "slip": "slip",
    "field_gradient_deg": "gradient_deg",
    "drag_coefficient": "drag_coefficient",
    "frontal_area_m2": "frontal_area_m2",
    "air_density_kg_m3": "air_density_kg_m3",
    "g_m_s2": "g_m_s2",
}


def field_constants(defaults: Mapping[str, Any] | None = None) -> dict[str, float]:
    """The keywords of :func:`field_operation` taken from the physics defaults (see FIELD_CONSTANT_KEYS)."""
    d = defaults if defaults is not None else load_physics_defaults()
    return {kw: float(d[key]) for key, kw in FIELD_CONSTANT_KEYS.items()}
