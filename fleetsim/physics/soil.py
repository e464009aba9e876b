"""The soil water balance of the top soil layer (SPEC §4.3; L2020 §2.4, Eq. 3).

L2020 Eq. 3 is the hourly balance of a uniform 300-mm top layer (Whitney 1988; Nilsson & Bernesson 2009)::

    m_a = m_p + Q_p − Q_r − Q_d − Q_e                                           (L2020 Eq. 3)

with the runoff, drainage and evapotranspiration terms of :mod:`fleetsim.physics.soil_fluxes` and the soil
constants of :mod:`fleetsim.physics.soil_parameters`. The sequential recursion is :func:`soil_water_balance`,
which precomputes everything that does not depend on the moisture with numpy and runs a tight scalar loop for
the rest. It takes hourly arrays; :func:`fleetsim.inputs.soil.season_water_balance` feeds it a weather season.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fleetsim.exceptions import ConfigError, WaterBalanceError
from fleetsim.physics.constants import ET_CROP_STAGE, ET_K_G, ET_K_W_DRY, ET_K_W_WET, SOIL_SUBSTEPS_PER_HOUR
from fleetsim.physics.soil_fluxes import (
    DAYS_PER_THORNTHWAITE_MONTH,
    HOURS_PER_DAY,
    KD_FREE_FRACTION,
    KD_SLOPE,
    RUNOFF_A,
    RUNOFF_B,
    RUNOFF_C,
    RUNOFF_D,
    NegativeTemperatureEt,
    check_negative_temperature_et,
    crop_stage_factor,
    thornthwaite_potential_et_mm_per_month,
    wetness_factor,
)
from fleetsim.physics.soil_parameters import SoilParameters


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


# Long only by its docstring (the recursion and every argument with its unit); the code is 30 lines.
def soil_water_balance(
    precipitation_mm: np.ndarray,
    air_temperature_c: np.ndarray,
    sunshine_factor: np.ndarray,
    heat_index: float,
    soil: SoilParameters,
    *,
    substeps_per_hour: int = SOIL_SUBSTEPS_PER_HOUR,
    initial_moisture_mm: float | str | None = None,
    negative_temperature_et: NegativeTemperatureEt = "zero",
    k_g: float = ET_K_G,
    crop_stage: float = ET_CROP_STAGE,
    k_w_wet: float = ET_K_W_WET,
    k_w_dry: float = ET_K_W_DRY,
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
    soil : the soil (:func:`fleetsim.refdata.soils.get_soil` reads one from ``data/soils.csv``).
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
    check_negative_temperature_et(negative_temperature_et)
    k = _substeps(substeps_per_hour)
    m0 = _initial_moisture(initial_moisture_mm, soil)
    p, t, k_l = _hourly_inputs(precipitation_mm, air_temperature_c, sunshine_factor)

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


def _substeps(substeps_per_hour: object) -> int:
    """k of :func:`soil_water_balance`: a whole number ≥ 1, else a ConfigError."""
    if isinstance(substeps_per_hour, bool) or not isinstance(substeps_per_hour, (int, np.integer)):
        raise ConfigError("soil model", "substeps_per_hour", substeps_per_hour, "a whole number ≥ 1")
    if substeps_per_hour < 1:
        raise ConfigError("soil model", "substeps_per_hour", substeps_per_hour, "a whole number ≥ 1")
    return int(substeps_per_hour)


def _hourly_inputs(
    precipitation_mm: np.ndarray, air_temperature_c: np.ndarray, sunshine_factor: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three hourly series as float arrays, checked: 1-D, one length, finite, precipitation ≥ 0."""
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
    return p, t, k_l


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

    About 60 lines because it is the one hot loop of the soil model: the constants are hoisted into locals and the
    wet and dry hours are written out separately so that a season of 6000 h × 20 substeps runs in milliseconds.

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
    ra, rb, rc, rd = RUNOFF_A, RUNOFF_B, RUNOFF_C, RUNOFF_D
    kd_free, kd_slope = KD_FREE_FRACTION, KD_SLOPE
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
