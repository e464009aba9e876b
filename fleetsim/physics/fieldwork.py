"""Field work: implement draft and power, work rate, implement width (SPEC §5, L2020 §2.6, Eq. 9–13).

Pure, vectorised functions (scalars or numpy arrays) and the implement data type; the forces on the vehicle are
in :mod:`fleetsim.physics.forces`, the reader of the implement sets (``data/implements/*.csv``) in
:mod:`fleetsim.refdata.implements`. Equation numbers are those of Lagnelöv et al. (2020), "L2020"; where SPEC §16
resolves a typo or ambiguity of the paper, the SPEC choice is implemented and named in the docstring.

Units: force [N], power [kW], speed [km/h] (converted to v [m/s] inside force × speed), width [m], area [ha].
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from fleetsim.exceptions import PhysicsError
from fleetsim.physics.constants import (
    AIR_DENSITY_KG_M3,
    DRAFT_CORRECTION,
    DRAG_COEFFICIENT,
    FIELD_EFFICIENCY,
    FIELD_GRADIENT_DEG,
    FIELD_SPEED_KMH,
    FRONTAL_AREA_M2,
    G_M_S2,
    MOTION_RESISTANCE_BN,
    ROLLING_RESISTANCE_FIELD,
    SLIP,
    SOIL_TEXTURE_FACTOR_CLAY_LOAM,
    TOOL_SPACING_M,
)
from fleetsim.physics.forces import force_power_kw, no_task_force_n

ArrayLike = npt.ArrayLike
FloatOrArray = float | np.ndarray

ImplementModel = Literal["asae_per_m", "asae_per_tool", "asae_per_row", "empirical"]
WidthRule = Literal["power_limited", "fixed"]

IMPLEMENT_MODELS: tuple[str, ...] = ("asae_per_m", "asae_per_tool", "asae_per_row", "empirical")
ASAE_MODELS: tuple[str, ...] = ("asae_per_m", "asae_per_tool", "asae_per_row")
WIDTH_RULES: tuple[str, ...] = ("power_limited", "fixed")
#: Width per tool or row of a per-tool/per-row ASAE implement when its row gives none [m] (SPEC §5; the value is
#: :data:`fleetsim.physics.constants.TOOL_SPACING_M`).
DEFAULT_TOOL_SPACING_M = TOOL_SPACING_M


def _out(x: np.ndarray | float) -> FloatOrArray:
    """Return a Python float for 0-d results, the array otherwise."""
    arr = np.asarray(x, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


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


def work_rate_ha_per_h(
    width_m: ArrayLike, speed_kmh: ArrayLike, field_efficiency: ArrayLike = FIELD_EFFICIENCY
) -> FloatOrArray:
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
# Implements (one row of data/implements/*.csv each)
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
    tool_spacing_m: float = DEFAULT_TOOL_SPACING_M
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
    speed_kmh: ArrayLike = FIELD_SPEED_KMH,
    soil_factor: ArrayLike = SOIL_TEXTURE_FACTOR_CLAY_LOAM,
    draft_correction: ArrayLike = DRAFT_CORRECTION,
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
    speed_kmh: ArrayLike = FIELD_SPEED_KMH,
    soil_factor: ArrayLike = SOIL_TEXTURE_FACTOR_CLAY_LOAM,
    draft_correction: ArrayLike = DRAFT_CORRECTION,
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


# Long only by its docstring and keyword list (every constant of SPEC §5 with its unit); the code is 30 lines.
def field_operation(
    spec: ImplementSpec,
    *,
    vehicle_power_kw: float,
    mass_kg: float,
    width_rule: WidthRule = "power_limited",
    soil_factor: float = SOIL_TEXTURE_FACTOR_CLAY_LOAM,
    draft_correction: float = DRAFT_CORRECTION,
    speed_kmh: float = FIELD_SPEED_KMH,
    field_efficiency: float = FIELD_EFFICIENCY,
    rolling_resistance: float = ROLLING_RESISTANCE_FIELD,
    bn: float = MOTION_RESISTANCE_BN,
    slip: float = SLIP,
    gradient_deg: float = FIELD_GRADIENT_DEG,
    drag_coefficient: float = DRAG_COEFFICIENT,
    frontal_area_m2: float = FRONTAL_AREA_M2,
    air_density_kg_m3: float = AIR_DENSITY_KG_M3,
    g_m_s2: float = G_M_S2,
) -> FieldOperation:
    """Width, powers and work rate of one operation for one vehicle (SPEC §5; L2020 Eq. 9–13).

    ``width_rule``: ``"power_limited"`` uses :func:`power_limited_width_m`; ``"fixed"`` uses the listed width
    (``spec.fixed_width_m``) and rejects P_field > P_V. The defaults are the study's constants of SPEC §5
    (:mod:`fleetsim.physics.constants`); :func:`fleetsim.refdata.physics_defaults.field_constants` gives them as
    these keywords.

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
    width = _operation_width_m(spec, width_rule, vehicle_power_kw, nt_power, speed_kmh, soil_factor, draft_correction)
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


def _operation_width_m(
    spec: ImplementSpec,
    width_rule: str,
    vehicle_power_kw: float,
    no_task_power_kw: float,
    speed_kmh: float,
    soil_factor: float,
    draft_correction: float,
) -> float:
    """The implement width [m] of :func:`field_operation` under its ``width_rule`` (SPEC §5)."""
    if width_rule == "power_limited":
        return float(power_limited_width_m(spec, vehicle_power_kw, no_task_power_kw, speed_kmh, soil_factor,
                                           draft_correction))
    if width_rule == "fixed":
        return spec.fixed_width_m
    raise ValueError(f"width_rule {width_rule!r}: allowed are {', '.join(WIDTH_RULES)}")


def soil_texture_factor(texture: str, factors: Mapping[str, float]) -> float:
    """ASAE soil texture factor f_i of a soil (SPEC §5): clay loam 1.0, loam 0.85, sandy loam 0.65.

    Parameters
    ----------
    texture : soil name as in data/soils.csv ("clay_loam", "loam", "sandy_loam"); case, spaces and hyphens for
        underscores are accepted ("Clay loam", "Clay-Loam")
    factors : soil name → f_i [-], e.g. :data:`fleetsim.physics.constants.SOIL_TEXTURE_FACTOR`
        (:func:`fleetsim.refdata.physics_defaults.soil_texture_factors`)

    Raises
    ------
    KeyError
        for a soil without a factor; the message lists the known soils.
    """
    try:
        return float(factors[texture.strip().lower().replace(" ", "_").replace("-", "_")])
    except KeyError:
        raise KeyError(f"no soil texture factor for {texture!r}; known: {', '.join(factors)}") from None
