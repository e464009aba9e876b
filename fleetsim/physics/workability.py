"""Soil workability from the moisture series (SPEC §4.4; L2020 §2.4; de Toro & Hansson 2004).

An operation is workable in hour h when the soil moisture at the START of hour h is at or below its
threshold: m(h) ≤ threshold. The threshold criteria of SPEC §4.4 are ``0.85*FC`` (76.3 mm on clay loam,
every operation but ploughing), ``1.10*FC`` (98.7 mm, ploughing), a number of mm (``92.4``, ``69.3``:
Mueller trafficability), ``plastic_limit`` and ``FC``.

Per weather year and threshold the hourly mask and a "next workable hour" index are precomputed, so a
DES process waits for workable soil with one ``timeout(next_workable_time_h(t) − t)``, never by polling.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from fleetsim.exceptions import ConfigError
from fleetsim.physics.soil_parameters import SoilParameters

#: What a workability criterion may be (for error messages).
ALLOWED_CRITERIA = (
    "'<factor>*FC' (e.g. '0.85*FC', '1.10*FC'), 'FC' or 'field_capacity', 'plastic_limit', "
    "or a moisture in mm > 0 (e.g. 92.4, '69.3 mm')"
)

_NUMBER = r"[0-9]+(?:\.[0-9]*)?|\.[0-9]+"
_FACTOR_FC = re.compile(rf"^({_NUMBER})\s*[*×x]\s*(?:fc|field_capacity)$")
_MM = re.compile(rf"^({_NUMBER})\s*(?:mm)?$")
_NAMED = {"fc": "field_capacity_mm", "field_capacity": "field_capacity_mm", "plastic_limit": "plastic_limit_mm"}


def threshold_mm(
    criterion: str | float,
    soil: SoilParameters,
    *,
    file: Any = "<workability criteria>",
    field: str = "threshold",
) -> float:
    """The moisture threshold [mm] of a workability criterion on a soil (SPEC §4.4).

    Parameters
    ----------
    criterion : ``"0.85*FC"`` (any factor times FC, also ``"0.85 × FC"``), ``"FC"`` / ``"field_capacity"``,
        ``"plastic_limit"``, or a moisture in mm (``92.4``, ``"92.4"``, ``"92.4 mm"``). Case-insensitive.
    soil : the soil whose FC and plastic limit the criterion refers to.
    file, field : where the criterion came from, for the error message.

    Returns
    -------
    threshold [mm], > 0; e.g. 0.85 × 89.76 = 76.296 mm for ``"0.85*FC"`` on clay loam.

    Raises
    ------
    ConfigError : the criterion is none of the above, or not a positive finite moisture.
    """
    value: float | None = None
    if isinstance(criterion, bool):
        value = None
    elif isinstance(criterion, (int, float, np.integer, np.floating)):
        value = float(criterion)
    elif isinstance(criterion, str):
        text = criterion.strip().lower()
        if text in _NAMED:
            value = float(getattr(soil, _NAMED[text]))
        elif (match := _FACTOR_FC.match(text)) is not None:
            value = float(match.group(1)) * soil.field_capacity_mm
        elif (match := _MM.match(text)) is not None:
            value = float(match.group(1))
    if value is None or not (math.isfinite(value) and value > 0):
        raise ConfigError(file, field, criterion, ALLOWED_CRITERIA)
    return value


def workable_mask(moisture_start_of_hour_mm: np.ndarray, threshold_mm: float) -> np.ndarray:
    """Hourly workability: hour h is workable when the moisture at its start is ≤ the threshold (SPEC §4.4).

    Parameters
    ----------
    moisture_start_of_hour_mm : moisture at the start of hours 0…n−1 [mm] (``SoilWaterBalance.moisture_mm[:-1]``).
    threshold_mm : the operation's threshold [mm].

    Returns
    -------
    bool array of length n.
    """
    return np.asarray(moisture_start_of_hour_mm, dtype=float) <= threshold_mm


def next_workable_hour(mask: np.ndarray) -> np.ndarray:
    """For every hour h (0…n) the first hour ≥ h that is workable, n when there is none.

    Parameters
    ----------
    mask : bool array of length n (:func:`workable_mask`).

    Returns
    -------
    int64 array of length n + 1; entry n is n (the end of the record).
    """
    mask = np.asarray(mask, dtype=bool)
    n = mask.size
    candidate = np.where(mask, np.arange(n, dtype=np.int64), np.int64(n))
    out = np.empty(n + 1, dtype=np.int64)
    out[n] = n
    # A suffix minimum: the reversed running minimum of the reversed candidates.
    out[:n] = np.minimum.accumulate(candidate[::-1])[::-1]
    return out


@dataclass(frozen=True, eq=False)
class Workability:
    """The precomputed workability of one threshold over one weather season (SPEC §4.4).

    Attributes
    ----------
    threshold_mm : the threshold [mm].
    mask : hour h workable [bool], length n.
    next_hour : first workable hour ≥ h, n when none [h], length n + 1 (:func:`next_workable_hour`).
    """

    threshold_mm: float
    mask: np.ndarray
    next_hour: np.ndarray

    def __post_init__(self) -> None:
        mask = np.array(self.mask, dtype=bool)
        next_hour = np.array(self.next_hour, dtype=np.int64)
        if mask.ndim != 1 or next_hour.shape != (mask.size + 1,):
            raise ValueError(
                f"mask must be 1-D and next_hour one longer, got shapes {mask.shape} and {next_hour.shape}"
            )
        mask.setflags(write=False)
        next_hour.setflags(write=False)
        object.__setattr__(self, "mask", mask)
        object.__setattr__(self, "next_hour", next_hour)
        object.__setattr__(self, "threshold_mm", float(self.threshold_mm))

    @functools.cached_property
    def next_hour_list(self) -> list[int]:
        """:attr:`next_hour` as a plain list, made once (the DES indexes it on every departure)."""
        return self.next_hour.tolist()

    @classmethod
    def from_moisture(cls, moisture_start_of_hour_mm: np.ndarray, threshold_mm: float) -> Workability:
        """Build from the moisture at the start of every hour [mm] and a threshold [mm]."""
        mask = workable_mask(moisture_start_of_hour_mm, threshold_mm)
        return cls(threshold_mm=threshold_mm, mask=mask, next_hour=next_workable_hour(mask))

    @property
    def n_hours(self) -> int:
        return int(self.mask.size)

    def _hour(self, t_h: float) -> int:
        if not t_h >= 0:  # also rejects NaN
            raise ValueError(f"time must be ≥ 0 h from the season start, got {t_h!r}")
        return math.floor(t_h)

    def workable_at(self, t_h: float) -> bool:
        """Whether the hour containing time ``t_h`` [h] is workable; False beyond the record."""
        h = self._hour(t_h)
        return h < self.n_hours and bool(self.mask[h])

    def next_workable_time_h(self, t_h: float) -> float:
        """The earliest time ≥ ``t_h`` [h] at which the soil is workable.

        ``t_h`` itself when hour floor(t_h) is workable, else the start of the next workable hour;
        ``math.inf`` when no hour from floor(t_h) to the end of the record is workable.
        """
        h = self._hour(t_h)
        if h >= self.n_hours:
            return math.inf
        nxt = int(self.next_hour[h])
        if nxt == h:
            return float(t_h)
        if nxt >= self.n_hours:
            return math.inf
        return float(nxt)

    def workable_fraction(self, start_h: int = 0, end_h: int | None = None) -> float:
        """Fraction [-] of hours start_h…end_h−1 that are workable (end_h None → the end of the record)."""
        end = self.n_hours if end_h is None else int(end_h)
        start = int(start_h)
        if not 0 <= start < end <= self.n_hours:
            raise ValueError(f"need 0 ≤ start_h < end_h ≤ {self.n_hours}, got start_h={start_h}, end_h={end_h}")
        return float(np.count_nonzero(self.mask[start:end])) / (end - start)
