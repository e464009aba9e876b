"""The soil water balance of the top soil layer (SPEC §4.3; L2020 §2.4, Eq. 3).

L2020 Eq. 3 is the hourly balance of a uniform 300-mm top layer (Whitney 1988; Nilsson & Bernesson 2009)::

    m_a = m_p + Q_p − Q_r − Q_d − Q_e                                           (L2020 Eq. 3)

with the runoff, drainage and evapotranspiration terms and constants of the authors' model as SPEC §4.3
writes them. Every flux function here is pure and vectorised (numpy arrays or scalars in, arrays out); the
sequential recursion is :func:`soil_water_balance`, which precomputes everything that does not depend on
the moisture with numpy and runs a tight scalar loop for the rest.

Soil constants are percent by weight; a percentage becomes millimetres of water in the layer as
``mm = % × depth_mm / 100 × bulk density [g/cm³]`` (× 3.3 for the 300-mm clay loam of density 1.1).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
import pandas as pd

from fleetsim.exceptions import ConfigError, DataError, PhysicsError, WaterBalanceError
from fleetsim.paths import DATA_DIR

if TYPE_CHECKING:
    from fleetsim.weather.dataset import WeatherSeason

NegativeTemperatureEt = Literal["zero", "signed"]

#: The bundled soil table (SPEC §4.3).
SOILS_FILE: Path = DATA_DIR / "soils.csv"

#: Columns of the soil table, in order; ``depth_mm`` may be omitted (then :data:`DEFAULT_DEPTH_MM`).
SOIL_COLUMNS: tuple[str, ...] = (
    "name",
    "bulk_density_g_cm3",
    "field_capacity_pct",
    "saturation_pct",
    "wilting_point_pct",
    "plastic_limit_pct",
    "k_fc_mm_per_d",
    "k_sat_mm_per_d",
    "depth_mm",
)

#: Depth of the uniform top layer the balance describes [mm] (SPEC §4.3).
DEFAULT_DEPTH_MM = 300.0

#: Allowed values of ``negative_temperature_et`` (SPEC §4.3, §16).
NEGATIVE_TEMPERATURE_ET_MODES: tuple[str, ...] = ("zero", "signed")

# Coefficients of the runoff equation (SPEC §4.3, Whitney 1988):
# Q_r = [Q_p − Q_p (A − B I_m) / (Q_p + C − D I_m)] / 24.
_RUNOFF_A = 615.0
_RUNOFF_B = 2.85
_RUNOFF_C = 529.0
_RUNOFF_D = 2.44
#: Above this storage index I_m [mm] the runoff equation's retention term (615 − 2.85 I_m) is ≤ 0: the layer
#: holds no more water and all precipitation runs off (see :func:`runoff_mm_per_h`).
RUNOFF_RETENTION_LIMIT_MM = _RUNOFF_A / _RUNOFF_B

# Thornthwaite exponent β = (0.675 I³ − 77.1 I² + 17 900 I + 492 000) × 10⁻⁶ as SPEC §4.3 writes it.
_BETA_COEFFICIENTS = (0.675e-6, -77.1e-6, 17900e-6, 492000e-6)

HOURS_PER_DAY = 24.0
#: Thornthwaite's E_p is per 30-day month; SPEC §4.3 spreads it as E_p / 30 / 24 per hour.
DAYS_PER_THORNTHWAITE_MONTH = 30.0

#: K_d: above this relative available water F the moisture does not limit ET (SPEC §4.3).
_KD_FREE_FRACTION = 0.8
_KD_SLOPE = 1.25
#: K_s = 1 − 0.005 × crop stage (SPEC §4.3).
_KS_SLOPE_PER_STAGE = 0.005


# ====================================================================================== soil parameters
@dataclass(frozen=True)
class SoilParameters:
    """Constants of one soil (SPEC §4.3 table; percentages by weight).

    Attributes
    ----------
    name : the soil's name in ``data/soils.csv`` (``clay_loam``, ``loam``, ``sandy_loam``).
    bulk_density_g_cm3 : dry bulk density [g/cm³].
    field_capacity_pct : field capacity FC [% by weight].
    saturation_pct : saturation SAT [% by weight].
    wilting_point_pct : permanent wilting point PWP [% by weight].
    plastic_limit_pct : plastic limit [% by weight].
    k_fc_mm_per_d : drainage rate at field capacity K_FC [mm/d].
    k_sat_mm_per_d : drainage rate at saturation K_SAT [mm/d].
    depth_mm : depth of the uniform top layer [mm].
    """

    name: str
    bulk_density_g_cm3: float
    field_capacity_pct: float
    saturation_pct: float
    wilting_point_pct: float
    plastic_limit_pct: float
    k_fc_mm_per_d: float
    k_sat_mm_per_d: float
    depth_mm: float = DEFAULT_DEPTH_MM

    def __post_init__(self) -> None:
        problem = _soil_problem({f: getattr(self, f) for f in SOIL_COLUMNS[1:]})
        if problem is not None:
            field, value, what = problem
            raise ValueError(f"soil {self.name!r}: {field} = {value!r}: {what}")

    def pct_to_mm(self, pct: float) -> float:
        """Water in the layer [mm] for a content in percent by weight: % × depth/100 × density."""
        return pct * self.depth_mm / 100.0 * self.bulk_density_g_cm3

    @property
    def field_capacity_mm(self) -> float:
        """FC [mm] (89.76 for clay loam)."""
        return self.pct_to_mm(self.field_capacity_pct)

    @property
    def saturation_mm(self) -> float:
        """SAT [mm] (151.8 for clay loam)."""
        return self.pct_to_mm(self.saturation_pct)

    @property
    def wilting_point_mm(self) -> float:
        """PWP [mm] (56.1 for clay loam)."""
        return self.pct_to_mm(self.wilting_point_pct)

    @property
    def plastic_limit_mm(self) -> float:
        """Plastic limit [mm] (93.39 for clay loam)."""
        return self.pct_to_mm(self.plastic_limit_pct)

    @property
    def drainage_exponent(self) -> float:
        """b = ln(K_SAT / K_FC) / ln(SAT / FC) [-] (SPEC §4.3; 7.14 for clay loam).

        With this b the drainage law passes through both K_FC at FC and K_SAT at SAT.
        """
        return math.log(self.k_sat_mm_per_d / self.k_fc_mm_per_d) / math.log(
            self.saturation_pct / self.field_capacity_pct
        )


def _soil_problem(values: dict[str, float]) -> tuple[str, float, str] | None:
    """The first inconsistent constant of a soil as (field, value, what is allowed), or None."""
    for field in SOIL_COLUMNS[1:]:
        value = values[field]
        if isinstance(value, bool) or not (
            isinstance(value, (int, float)) and math.isfinite(value) and value > 0
        ):
            return field, value, "must be a positive finite number"
    pwp, fc, sat = values["wilting_point_pct"], values["field_capacity_pct"], values["saturation_pct"]
    if not pwp < fc < sat:
        return "field_capacity_pct", fc, f"must lie between wilting_point_pct ({pwp}) and saturation_pct ({sat})"
    if not values["k_fc_mm_per_d"] < values["k_sat_mm_per_d"]:
        return (
            "k_sat_mm_per_d",
            values["k_sat_mm_per_d"],
            f"must exceed k_fc_mm_per_d ({values['k_fc_mm_per_d']})",
        )
    return None


def _normalise_soil_name(name: str) -> str:
    return str(name).strip().lower().replace("-", "_").replace(" ", "_")


def load_soils(path: str | Path = SOILS_FILE) -> dict[str, SoilParameters]:
    """Read a soil table (``data/soils.csv`` by default) into ``{name: SoilParameters}``.

    Names are normalised to lower case with underscores (``"Clay loam"`` → ``clay_loam``). A missing
    ``depth_mm`` column means :data:`DEFAULT_DEPTH_MM` for every soil.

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
        name = _normalise_soil_name(row["name"])
        if not name:
            raise DataError(file, f"{line}, column name", row["name"], "empty soil name")
        if name in soils:
            raise DataError(file, f"{line}, column name", row["name"], "duplicate soil name")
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
        problem = _soil_problem(values)
        if problem is not None:
            field, value, what = problem
            raise DataError(file, f"{line} ({name}), column {field}", value, what)
        soils[name] = SoilParameters(name=name, **values)
    if not soils:
        raise DataError(file, "rows", 0, "the soil table holds no soil")
    return tuple(soils.items())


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
    key = _normalise_soil_name(name)
    if key not in soils:
        raise ConfigError(path if file is None else file, "soil", name, f"one of {sorted(soils)}")
    return soils[key]


# ====================================================================================== flux equations
def runoff_mm_per_h(
    precipitation_mm_per_h: np.ndarray | float,
    moisture_mm: np.ndarray | float,
    wilting_point_pct: float,
    *,
    depth_mm: float = DEFAULT_DEPTH_MM,
) -> np.ndarray:
    """Surface runoff Q_r in an hour (SPEC §4.3; Whitney 1988, the Q_r of L2020 Eq. 3).

    .. math::

        Q_p = 24 P, \\qquad I_m = m - \\frac{d}{100}\\,\\mathrm{PWP\\%}

        Q_r = \\max\\left(0,\\ \\frac{1}{24}\\left[Q_p - Q_p\\,
              \\frac{\\max(615 - 2.85 I_m,\\ 0)}{Q_p + 529 - 2.44 I_m}\\right]\\right)

    I_m uses 3 × PWP% for the 300-mm layer with no bulk-density factor, exactly as the published model
    (SPEC §4.3 notes it). Negative runoff (dry soil, I_m small) is clipped to 0 as SPEC's ``max(Q_r, 0)``.

    The clip of the retention term 615 − 2.85 I_m at 0 is fleetsim's: past I_m = 615/2.85 = 215.8 mm
    (m ≥ 266.8 mm for clay loam, 1.76 × saturation) the literal formula would give runoff larger than the
    rain and then, where its denominator crosses zero, a pole. There all the rain runs off (Q_r = P), which
    joins the literal formula continuously at I_m = 215.8 mm and leaves every state below it unchanged.

    Parameters
    ----------
    precipitation_mm_per_h : precipitation P in the hour [mm/h], ≥ 0.
    moisture_mm : soil moisture m of the layer [mm].
    wilting_point_pct : permanent wilting point PWP [% by weight].
    depth_mm : layer depth d [mm]; 300 gives SPEC's factor 3.

    Returns
    -------
    Q_r [mm/h], 0 ≤ Q_r ≤ P.
    """
    p = np.asarray(precipitation_mm_per_h, dtype=float)
    m = np.asarray(moisture_mm, dtype=float)
    q_p = HOURS_PER_DAY * p
    storage_index_mm = m - depth_mm / 100.0 * wilting_point_pct
    retention = np.maximum(_RUNOFF_A - _RUNOFF_B * storage_index_mm, 0.0)
    denominator = q_p + _RUNOFF_C - _RUNOFF_D * storage_index_mm
    # Where the retention is positive the denominator is > q_p + 2.5 > 0; elsewhere the ratio is 0.
    ratio = np.divide(
        retention, denominator, out=np.zeros(np.broadcast(retention, denominator).shape), where=retention > 0
    )
    q_r = (q_p - q_p * ratio) / HOURS_PER_DAY
    return np.maximum(q_r, 0.0)


def drainage_mm_per_h(moisture_mm: np.ndarray | float, soil: SoilParameters) -> np.ndarray:
    """Drainage Q_d out of the layer in an hour (SPEC §4.3; the Q_d of L2020 Eq. 3).

    .. math:: Q_d = \\frac{K_{FC}}{24}\\left(\\frac{m}{FC}\\right)^{b}, \\qquad
              b = \\frac{\\ln(K_{SAT}/K_{FC})}{\\ln(SAT/FC)}

    Parameters
    ----------
    moisture_mm : soil moisture m [mm], ≥ 0 (negative values are treated as 0).
    soil : the soil (FC [mm], K_FC [mm/d], b [-]).

    Returns
    -------
    Q_d [mm/h]: K_FC/24 at field capacity, K_SAT/24 at saturation.
    """
    m = np.maximum(np.asarray(moisture_mm, dtype=float), 0.0)
    return soil.k_fc_mm_per_d / HOURS_PER_DAY * (m / soil.field_capacity_mm) ** soil.drainage_exponent


def thornthwaite_exponent(heat_index: float) -> float:
    """Thornthwaite's exponent β = (0.675 I³ − 77.1 I² + 17 900 I + 492 000) × 10⁻⁶ [-] (SPEC §4.3).

    SPEC's (the authors' model's) rounding of Thornthwaite's 1.792 × 10⁻² and 0.49239.
    """
    c3, c2, c1, c0 = _BETA_COEFFICIENTS
    i = float(heat_index)
    return ((c3 * i + c2) * i + c1) * i + c0


def thornthwaite_potential_et_mm_per_month(
    air_temperature_c: np.ndarray | float,
    heat_index: float,
    negative_temperature_et: NegativeTemperatureEt = "zero",
) -> np.ndarray:
    """Thornthwaite's monthly potential evapotranspiration E_p (SPEC §4.3), no day-length correction.

    .. math:: E_p = 16 \\left(\\frac{10\\,T_a}{I}\\right)^{\\beta}

    For T_a ≤ 0 °C: ``"zero"`` gives E_p = 0 (fleetsim's default); ``"signed"`` reproduces the published
    model, which raises the negative base to the power β as a signed power,
    E_p = −16 (10 |T_a| / I)^β, so that a frost month adds water (SPEC §16).

    Parameters
    ----------
    air_temperature_c : monthly mean air temperature T_a [°C].
    heat_index : annual Thornthwaite heat index I [-], > 0.
    negative_temperature_et : ``"zero"`` or ``"signed"``.

    Returns
    -------
    E_p [mm/month] (per 30-day month of 12-h days).
    """
    mode = _check_negative_temperature_et(negative_temperature_et)
    if not (math.isfinite(heat_index) and heat_index > 0):
        raise PhysicsError(f"the Thornthwaite heat index must be positive and finite, got {heat_index!r}")
    beta = thornthwaite_exponent(heat_index)
    x = 10.0 * np.asarray(air_temperature_c, dtype=float) / heat_index
    magnitude = 16.0 * np.abs(x) ** beta
    if mode == "zero":
        return np.where(x > 0, magnitude, 0.0)
    return np.sign(x) * magnitude


def crop_stage_factor(crop_stage: float = 15.0) -> float:
    """Crop factor K_s = 1 − 0.005 × crop stage [-] (SPEC §4.3: stage 15 → 0.925)."""
    return 1.0 - _KS_SLOPE_PER_STAGE * crop_stage


def moisture_factor(moisture_mm: np.ndarray | float, soil: SoilParameters) -> np.ndarray:
    """Soil-moisture factor of ET, K_d (SPEC §4.3).

    .. math:: F = \\frac{\\max(m - PWP, 0)}{SAT - PWP}, \\qquad
              K_d = 1 \\text{ if } F > 0.8 \\text{ else } 1.25 F

    Parameters
    ----------
    moisture_mm : soil moisture m [mm].
    soil : the soil (PWP, SAT [mm]).

    Returns
    -------
    K_d [-], 0…1.
    """
    pwp = soil.wilting_point_mm
    f = np.maximum(np.asarray(moisture_mm, dtype=float) - pwp, 0.0) / (soil.saturation_mm - pwp)
    return np.where(f > _KD_FREE_FRACTION, 1.0, _KD_SLOPE * f)


def wetness_factor(
    precipitation_mm_per_h: np.ndarray | float, *, k_w_wet: float = 0.5, k_w_dry: float = 1.6
) -> np.ndarray:
    """Weather factor of ET, K_w [-] (SPEC §4.3): ``k_w_wet`` (0.5) in an hour with precipitation, else ``k_w_dry``
    (1.6)."""
    return np.where(np.asarray(precipitation_mm_per_h, dtype=float) > 0, k_w_wet, k_w_dry)


def evapotranspiration_mm_per_h(
    moisture_mm: np.ndarray | float,
    potential_et_mm_per_month: np.ndarray | float,
    sunshine_factor: np.ndarray | float,
    precipitation_mm_per_h: np.ndarray | float,
    soil: SoilParameters,
    *,
    k_g: float = 0.5,
    crop_stage: float = 15.0,
    k_w_wet: float = 0.5,
    k_w_dry: float = 1.6,
) -> np.ndarray:
    """Evapotranspiration Q_e in an hour (SPEC §4.3; Nilsson & Bernesson 2009, the Q_e of L2020 Eq. 3).

    .. math:: Q_e = \\frac{E_p}{30 \\cdot 24}\\,K_g\\,K_s\\,K_d\\,K_l\\,K_w

    with K_g = ``k_g`` (0.5), K_s = :func:`crop_stage_factor` (0.925 at stage 15), K_d =
    :func:`moisture_factor`, K_l the month's sunshine factor and K_w = :func:`wetness_factor`.

    Parameters
    ----------
    moisture_mm : soil moisture m [mm].
    potential_et_mm_per_month : Thornthwaite E_p of the month [mm/month].
    sunshine_factor : K_l of the month [-] (mean daily sunshine hours / 12 h).
    precipitation_mm_per_h : precipitation in the hour [mm/h] (only whether it is > 0 matters).
    soil : the soil.
    k_g, crop_stage, k_w_wet, k_w_dry : the constants of SPEC §4.3.

    Returns
    -------
    Q_e [mm/h] (negative when E_p is, with ``negative_temperature_et="signed"``).
    """
    hourly_potential = np.asarray(potential_et_mm_per_month, dtype=float) / (
        DAYS_PER_THORNTHWAITE_MONTH * HOURS_PER_DAY
    )
    return (
        hourly_potential
        * k_g
        * crop_stage_factor(crop_stage)
        * moisture_factor(moisture_mm, soil)
        * np.asarray(sunshine_factor, dtype=float)
        * wetness_factor(precipitation_mm_per_h, k_w_wet=k_w_wet, k_w_dry=k_w_dry)
    )


def _check_negative_temperature_et(mode: str) -> str:
    if mode not in NEGATIVE_TEMPERATURE_ET_MODES:
        raise ConfigError("soil model", "negative_temperature_et", mode, "one of 'zero', 'signed'")
    return mode


# ====================================================================================== the balance
@dataclass(frozen=True, eq=False)
class SoilWaterBalance:
    """The moisture series of one season and its water totals (SPEC §4.3).

    Attributes
    ----------
    moisture_mm : moisture at the start of every hour [mm], length n_hours + 1; the last entry is the
        moisture at the end of the season.
    precipitation_total_mm : water added by precipitation [mm]: k × Σ P with k substeps per hour, because
        every substep adds the full hourly amount (the published model's behaviour, see docs/soil.md).
    runoff_total_mm, drainage_total_mm, evapotranspiration_total_mm : water removed [mm] (ET is negative
        where frost months add water with ``negative_temperature_et="signed"``).
    clipped_total_mm : water the clamp m ← max(0, ·) added back [mm].
    substeps_per_hour : k.
    soil_name : the soil's name.
    """

    moisture_mm: np.ndarray
    precipitation_total_mm: float
    runoff_total_mm: float
    drainage_total_mm: float
    evapotranspiration_total_mm: float
    clipped_total_mm: float
    substeps_per_hour: int
    soil_name: str

    def __post_init__(self) -> None:
        m = np.array(self.moisture_mm, dtype=float)
        m.setflags(write=False)
        object.__setattr__(self, "moisture_mm", m)

    @property
    def n_hours(self) -> int:
        return int(self.moisture_mm.size - 1)

    @property
    def moisture_start_of_hour_mm(self) -> np.ndarray:
        """Moisture at the start of hours 0…n−1 [mm] (what decides workability, SPEC §4.4)."""
        return self.moisture_mm[:-1]

    @property
    def storage_change_mm(self) -> float:
        """m_end − m_0 [mm]."""
        return float(self.moisture_mm[-1] - self.moisture_mm[0])

    @property
    def closure_error_mm(self) -> float:
        """(P − Q_r − Q_d − Q_e + clipped) − (m_end − m_0) [mm]; ≈ 0 by construction."""
        return (
            self.precipitation_total_mm
            - self.runoff_total_mm
            - self.drainage_total_mm
            - self.evapotranspiration_total_mm
            + self.clipped_total_mm
        ) - self.storage_change_mm


#: Relative tolerance of the closure check (SPEC §4.3).
CLOSURE_RELATIVE_TOLERANCE = 1e-9


def soil_water_balance(
    precipitation_mm: np.ndarray,
    air_temperature_c: np.ndarray,
    sunshine_factor: np.ndarray,
    heat_index: float,
    soil: SoilParameters | str,
    *,
    substeps_per_hour: int = 20,
    initial_moisture_mm: float | str | None = None,
    negative_temperature_et: NegativeTemperatureEt = "zero",
    k_g: float = 0.5,
    crop_stage: float = 15.0,
    k_w_wet: float = 0.5,
    k_w_dry: float = 1.6,
) -> SoilWaterBalance:
    """Run the season's soil water balance hour by hour (L2020 Eq. 3 as SPEC §4.3 specifies it).

    Every hour h is k = ``substeps_per_hour`` steps, each applying the hour's amounts (the published model
    evaluates its hourly balance at every 0.05-h solver step, k = 20)::

        m ← max(0, m + P_h − max(Q_r(m), 0) − Q_d(m) − Q_e(m))

    with P_h the full precipitation of hour h at every substep and Q_r, Q_d, Q_e the hourly rates of
    :func:`runoff_mm_per_h`, :func:`drainage_mm_per_h` and :func:`evapotranspiration_mm_per_h` at the
    current m. The water balance P − Q_r − Q_d − Q_e + clipped = m_end − m_0 is checked to 1e-9 relative.

    Parameters
    ----------
    precipitation_mm : precipitation of every hour [mm], ≥ 0, hour 0 = season start.
    air_temperature_c : monthly mean air temperature of every hour's month [°C] (already spread per hour).
    sunshine_factor : K_l of every hour's month [-] (already spread per hour).
    heat_index : annual Thornthwaite heat index I [-].
    soil : the soil, or its name in ``data/soils.csv``.
    substeps_per_hour : k ≥ 1 (20: the study's parameter set; SPEC §4.3).
    initial_moisture_mm : moisture at hour 0 [mm]; None or ``"field_capacity"`` → field capacity.
    negative_temperature_et : ``"zero"`` (E_p = 0 for T ≤ 0 °C) or ``"signed"`` (published behaviour).
    k_g, crop_stage, k_w_wet, k_w_dry : ET constants (SPEC §4.3).

    Returns
    -------
    SoilWaterBalance

    Raises
    ------
    WaterBalanceError : the totals do not close.
    ConfigError : ``substeps_per_hour``, ``initial_moisture_mm`` or ``negative_temperature_et`` invalid.
    """
    soil = get_soil(soil)
    _check_negative_temperature_et(negative_temperature_et)
    if isinstance(substeps_per_hour, bool) or not isinstance(substeps_per_hour, (int, np.integer)):
        raise ConfigError("soil model", "substeps_per_hour", substeps_per_hour, "a whole number ≥ 1")
    if substeps_per_hour < 1:
        raise ConfigError("soil model", "substeps_per_hour", substeps_per_hour, "a whole number ≥ 1")
    k = int(substeps_per_hour)
    m0 = _initial_moisture(initial_moisture_mm, soil)

    p = np.asarray(precipitation_mm, dtype=float)
    t = np.asarray(air_temperature_c, dtype=float)
    k_l = np.asarray(sunshine_factor, dtype=float)
    if p.ndim != 1 or t.shape != p.shape or k_l.shape != p.shape:
        raise ValueError(
            f"precipitation, temperature and sunshine factor must be 1-D hourly arrays of one length, got "
            f"shapes {p.shape}, {t.shape}, {k_l.shape}"
        )
    for name, arr in (("precipitation_mm", p), ("air_temperature_c", t), ("sunshine_factor", k_l)):
        if not np.isfinite(arr).all():
            raise ValueError(f"{name} holds NaN or infinite values (hour {int(np.argmin(np.isfinite(arr)))})")
    if (p < 0).any():
        raise ValueError(f"precipitation_mm is negative at hour {int(np.argmax(p < 0))}")

    # Everything that does not depend on m, per hour, with numpy: ET = coef_h × K_d(m).
    potential = thornthwaite_potential_et_mm_per_month(t, heat_index, negative_temperature_et)
    et_coef = (
        potential
        / (DAYS_PER_THORNTHWAITE_MONTH * HOURS_PER_DAY)
        * k_g
        * crop_stage_factor(crop_stage)
        * k_l
        * wetness_factor(p, k_w_wet=k_w_wet, k_w_dry=k_w_dry)
    )
    moisture, runoff, drainage, et, clipped = _integrate(p.tolist(), et_coef.tolist(), m0, k, soil)

    precipitation_total = k * math.fsum(p.tolist())
    result = SoilWaterBalance(
        moisture_mm=np.asarray(moisture),
        precipitation_total_mm=precipitation_total,
        runoff_total_mm=runoff,
        drainage_total_mm=drainage,
        evapotranspiration_total_mm=et,
        clipped_total_mm=clipped,
        substeps_per_hour=k,
        soil_name=soil.name,
    )
    _check_closure(result)
    return result


def _initial_moisture(value: float | str | None, soil: SoilParameters) -> float:
    if value is None or (isinstance(value, str) and value.strip().lower() == "field_capacity"):
        return soil.field_capacity_mm
    if isinstance(value, bool):
        raise ConfigError("soil model", "initial_moisture", value, "'field_capacity' or a moisture ≥ 0 in mm")
    try:
        m0 = float(value)
    except (TypeError, ValueError):
        raise ConfigError(
            "soil model", "initial_moisture", value, "'field_capacity' or a moisture ≥ 0 in mm"
        ) from None
    if not (math.isfinite(m0) and m0 >= 0):
        raise ConfigError("soil model", "initial_moisture", value, "'field_capacity' or a moisture ≥ 0 in mm")
    return m0


def _integrate(
    precipitation: list[float], et_coef: list[float], m: float, k: int, soil: SoilParameters
) -> tuple[list[float], float, float, float, float]:
    """The sequential recursion: k substeps per hour, each applying the hour's fluxes at the current m.

    The same equations as :func:`runoff_mm_per_h`, :func:`drainage_mm_per_h` and :func:`moisture_factor`,
    unrolled in scalar ``math`` because numpy's per-call overhead dominates one-element arithmetic
    (tests/physics/test_soil.py checks this loop against those functions step by step).
    """
    fc = soil.field_capacity_mm
    inv_fc = 1.0 / fc
    b = soil.drainage_exponent
    k_fc_h = soil.k_fc_mm_per_d / HOURS_PER_DAY
    pwp = soil.wilting_point_mm
    inv_span = 1.0 / (soil.saturation_mm - pwp)
    index_offset = soil.depth_mm / 100.0 * soil.wilting_point_pct
    ra, rb, rc, rd = _RUNOFF_A, _RUNOFF_B, _RUNOFF_C, _RUNOFF_D
    kd_free, kd_slope = _KD_FREE_FRACTION, _KD_SLOPE
    per_day = HOURS_PER_DAY
    substeps = range(k)

    out = [0.0] * (len(precipitation) + 1)
    tot_r = tot_d = tot_e = tot_clip = 0.0
    for h, (p, ec) in enumerate(zip(precipitation, et_coef)):
        out[h] = m
        if p > 0.0:
            q_p = per_day * p
            for _ in substeps:
                im = m - index_offset
                retention = ra - rb * im
                if retention > 0.0:
                    r = (q_p - q_p * retention / (q_p + rc - rd * im)) / per_day
                    if r < 0.0:
                        r = 0.0
                else:
                    r = p
                d = k_fc_h * (m * inv_fc) ** b
                f = (m - pwp) * inv_span
                e = ec if f > kd_free else (ec * kd_slope * f if f > 0.0 else 0.0)
                m = m + p - r - d - e
                tot_r += r
                tot_d += d
                tot_e += e
                if m < 0.0:
                    tot_clip -= m
                    m = 0.0
        else:
            for _ in substeps:
                d = k_fc_h * (m * inv_fc) ** b
                f = (m - pwp) * inv_span
                e = ec if f > kd_free else (ec * kd_slope * f if f > 0.0 else 0.0)
                m = m - d - e
                tot_d += d
                tot_e += e
                if m < 0.0:
                    tot_clip -= m
                    m = 0.0
    out[-1] = m
    return out, tot_r, tot_d, tot_e, tot_clip


def _check_closure(result: SoilWaterBalance) -> None:
    scale = (
        abs(result.precipitation_total_mm)
        + abs(result.runoff_total_mm)
        + abs(result.drainage_total_mm)
        + abs(result.evapotranspiration_total_mm)
        + abs(result.clipped_total_mm)
        + abs(float(result.moisture_mm[0]))
        + abs(float(result.moisture_mm[-1]))
    )
    error = result.closure_error_mm
    if not (abs(error) <= CLOSURE_RELATIVE_TOLERANCE * max(scale, 1.0)):
        raise WaterBalanceError(
            f"soil water balance ({result.soil_name}, k={result.substeps_per_hour}) does not close: "
            f"P {result.precipitation_total_mm!r} − runoff {result.runoff_total_mm!r} − drainage "
            f"{result.drainage_total_mm!r} − ET {result.evapotranspiration_total_mm!r} + clipped "
            f"{result.clipped_total_mm!r} ≠ Δ storage {result.storage_change_mm!r} mm "
            f"(error {error!r} mm, tolerance {CLOSURE_RELATIVE_TOLERANCE} × {scale!r} mm)"
        )


def season_water_balance(season: WeatherSeason, soil: SoilParameters | str, **kw: object) -> SoilWaterBalance:
    """:func:`soil_water_balance` of one weather season (monthly T_a and K_l spread over its hours).

    Months without monthly data take the nearest month's value (``WeatherSeason.hourly_monthly``): the
    study's tables cover March…October, so November and December use October's.
    """
    return soil_water_balance(
        season.precipitation_mm,
        season.hourly_monthly(season.air_temperature_c),
        season.hourly_monthly(season.sunshine_factor),
        season.heat_index,
        soil,
        **kw,  # type: ignore[arg-type]
    )
