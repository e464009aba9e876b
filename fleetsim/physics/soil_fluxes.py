"""The water fluxes of the top soil layer: runoff, drainage, evapotranspiration (SPEC §4.3; L2020 Eq. 3).

The Q_r, Q_d and Q_e of L2020 Eq. 3 with the constants of the authors' model as SPEC §4.3 writes them
(Whitney 1988; Nilsson & Bernesson 2009). Every function is pure and vectorised (numpy arrays or scalars in,
arrays out); the hour-by-hour recursion that uses them is :func:`fleetsim.physics.soil.soil_water_balance`.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from fleetsim.exceptions import ConfigError, PhysicsError
from fleetsim.physics.constants import ET_CROP_STAGE, ET_K_G, ET_K_W_DRY, ET_K_W_WET
from fleetsim.physics.soil_parameters import DEFAULT_DEPTH_MM, SoilParameters

NegativeTemperatureEt = Literal["zero", "signed"]

#: Allowed values of ``negative_temperature_et`` (SPEC §4.3, §16).
NEGATIVE_TEMPERATURE_ET_MODES: tuple[str, ...] = ("zero", "signed")

# Coefficients of the runoff equation (SPEC §4.3, Whitney 1988):
# Q_r = [Q_p − Q_p (A − B I_m) / (Q_p + C − D I_m)] / 24.
RUNOFF_A = 615.0
RUNOFF_B = 2.85
RUNOFF_C = 529.0
RUNOFF_D = 2.44
#: Above this storage index I_m [mm] the runoff equation's retention term (615 − 2.85 I_m) is ≤ 0: the layer
#: holds no more water and all precipitation runs off (see :func:`runoff_mm_per_h`).
RUNOFF_RETENTION_LIMIT_MM = RUNOFF_A / RUNOFF_B

# Thornthwaite exponent β = (0.675 I³ − 77.1 I² + 17 900 I + 492 000) × 10⁻⁶ as SPEC §4.3 writes it.
BETA_COEFFICIENTS = (0.675e-6, -77.1e-6, 17900e-6, 492000e-6)

HOURS_PER_DAY = 24.0
#: Thornthwaite's E_p is per 30-day month; SPEC §4.3 spreads it as E_p / 30 / 24 per hour.
DAYS_PER_THORNTHWAITE_MONTH = 30.0

#: K_d: above this relative available water F the moisture does not limit ET (SPEC §4.3).
KD_FREE_FRACTION = 0.8
KD_SLOPE = 1.25
#: K_s = 1 − 0.005 × crop stage (SPEC §4.3).
KS_SLOPE_PER_STAGE = 0.005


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
    retention = np.maximum(RUNOFF_A - RUNOFF_B * storage_index_mm, 0.0)
    denominator = q_p + RUNOFF_C - RUNOFF_D * storage_index_mm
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
    c3, c2, c1, c0 = BETA_COEFFICIENTS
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
    mode = check_negative_temperature_et(negative_temperature_et)
    if not (math.isfinite(heat_index) and heat_index > 0):
        raise PhysicsError(f"the Thornthwaite heat index must be positive and finite, got {heat_index!r}")
    beta = thornthwaite_exponent(heat_index)
    x = 10.0 * np.asarray(air_temperature_c, dtype=float) / heat_index
    magnitude = 16.0 * np.abs(x) ** beta
    if mode == "zero":
        return np.where(x > 0, magnitude, 0.0)
    return np.sign(x) * magnitude


def crop_stage_factor(crop_stage: float = ET_CROP_STAGE) -> float:
    """Crop factor K_s = 1 − 0.005 × crop stage [-] (SPEC §4.3: stage 15 → 0.925)."""
    return 1.0 - KS_SLOPE_PER_STAGE * crop_stage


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
    return np.where(f > KD_FREE_FRACTION, 1.0, KD_SLOPE * f)


def wetness_factor(
    precipitation_mm_per_h: np.ndarray | float, *, k_w_wet: float = ET_K_W_WET, k_w_dry: float = ET_K_W_DRY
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
    k_g: float = ET_K_G,
    crop_stage: float = ET_CROP_STAGE,
    k_w_wet: float = ET_K_W_WET,
    k_w_dry: float = ET_K_W_DRY,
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


def check_negative_temperature_et(mode: str) -> str:
    """``mode`` if it is one of :data:`NEGATIVE_TEMPERATURE_ET_MODES`; else a ConfigError naming the allowed modes."""
    if mode not in NEGATIVE_TEMPERATURE_ET_MODES:
        raise ConfigError("soil model", "negative_temperature_et", mode, "one of 'zero', 'signed'")
    return mode
