"""Parameters of the synthetic weather generator (SPEC §4.2): their types and how they are written as YAML.

The file is read back, and checked, by :mod:`fleetsim.weather.generator.parameter_file`; the seasons are drawn by
:mod:`fleetsim.weather.generator.sampling`; the values are fitted by :mod:`fleetsim.weather.fit`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from fleetsim.paths import WEATHER_DIR

#: The name of the generator recorded in parameter files and synthetic datasets (the package's import path).
GENERATOR_NAME = "fleetsim.weather.generator"
#: Seed of the bundled 30 seasons (weather/uppsala): fixed before any result was looked at — the online publication
#: date of Lagnelöv et al. (2020), 14 April 2020 — and never chosen by whether its seasons pass a criterion.
BUNDLED_SEED = 20200414
#: The parameters of the bundled seasons: fitted to the 30 observed Uppsala seasons (tools/fit_uppsala_weather.py).
BUNDLED_PARAMETER_FILE: Path = WEATHER_DIR / "uppsala" / "generator.yaml"
#: Bumped whenever the same parameters and seed would give different seasons.
GENERATOR_VERSION = "1.0"
SCHEMA = "fleetsim.weather.generator/1"

#: Resolution of the observed series: spells in whole hours, amounts in 0.1 mm.
SPELL_RESOLUTION_H = 1.0
AMOUNT_RESOLUTION_MM = 0.1

#: Longest season the generator lays out (one non-leap year of hours).
MAX_SEASON_HOURS = 8760


@dataclass(frozen=True)
class MonthPrecipitation:
    """Precipitation distributions of one calendar month.

    Attributes
    ----------
    month : calendar month 1…12.
    dry_spell_h : quantiles of the dry-spell length [h] at :attr:`GeneratorParameters.probabilities`
        (continuous extension of the 1-h data: a sample is rounded up to whole hours).
    wet_spell_h : the same for wet spells [h].
    amount_mm : quantiles of the amount in a wet hour [mm] (continuous extension of the 0.1 mm data).
    dry_scale : calibration factor on dry-spell lengths [-] (fitted so the month's wet-hour fraction matches).
    amount_scale : calibration factor on amounts [-] (fitted so the month's mean total matches).
    """

    month: int
    dry_spell_h: tuple[float, ...]
    wet_spell_h: tuple[float, ...]
    amount_mm: tuple[float, ...]
    dry_scale: float = 1.0
    amount_scale: float = 1.0


@dataclass(frozen=True)
class PrecipitationVariability:
    """Standard deviations [-] of the log-normal variability factors (medians 1).

    Attributes
    ----------
    season_occurrence_sd, season_intensity_sd : sd of ln W and ln V of a season.
    season_correlation : correlation of ln W and ln V of a season.
    month_occurrence_sd, month_intensity_sd : sd of the month-level ln factors (independent per month).
    amount_lag1_correlation : φ of the Gaussian AR(1) that links the amounts of consecutive hours of a wet spell
        (through their normal scores, so the month's amount distribution is kept) [-].
    amount_spell_share : a², the share of the amounts' normal-score variance that is common to a whole wet spell
        [-]: score = a S + √(1−a²) AR(1).
    amount_length_correlation : correlation of the spell's common part S with the normal score of the spell's
        length (long spells are the heavy ones) [-].
    """

    season_occurrence_sd: float = 0.0
    season_intensity_sd: float = 0.0
    season_correlation: float = 0.0
    month_occurrence_sd: float = 0.0
    month_intensity_sd: float = 0.0
    amount_lag1_correlation: float = 0.0
    amount_spell_share: float = 0.0
    amount_length_correlation: float = 0.0


@dataclass(frozen=True)
class MonthlyClimate:
    """Joint normal model of monthly mean temperatures and sunshine factors of :attr:`months`.

    Attributes
    ----------
    months : calendar months covered (3…10 for the study's tables).
    temperature_mean_c : mean air temperature per month [°C].
    sunshine_factor_mean : mean K_l per month [-].
    sd : standard deviations, temperatures then sunshine factors (2 × len(months)) [°C, -].
    correlation : correlation matrix of the same vector (rows of a symmetric positive semi-definite matrix).
    sunshine_factor_bounds : K_l draws are clipped to this closed range [-].
    """

    months: tuple[int, ...]
    temperature_mean_c: tuple[float, ...]
    sunshine_factor_mean: tuple[float, ...]
    sd: tuple[float, ...]
    correlation: tuple[tuple[float, ...], ...]
    sunshine_factor_bounds: tuple[float, float] = (0.05, 1.0)


@dataclass(frozen=True)
class HeatIndexModel:
    """Heat index from the monthly temperatures: I = intercept + slope × J + e, e ~ N(0, residual_sd²).

    J = Σ (T_m / 5)^exponent over the model's months with T_m > 0 (the March…October part of the Thornthwaite
    index; SPEC §4.1).
    """

    intercept: float
    slope: float
    residual_sd: float
    exponent: float = 1.514


@dataclass(frozen=True)
class GeneratorParameters:
    """All parameters of the generator (frozen; written by :meth:`to_yaml`, read by :func:`~fleetsim.weather.generator.parameter_file.load_parameters`).

    Attributes
    ----------
    season_start : "MM-DD" of hour 0 of the seasons the parameters were fitted to.
    probabilities : the probability grid of every quantile table (0 … 1, increasing).
    initial_wet_probability : probability that hour 0 of a season is wet [-].
    months : per calendar month precipitation distributions (months without a table use the nearest one).
    variability : spreads of the variability factors.
    climate : monthly temperature and sunshine model.
    heat_index : heat-index model.
    fitted_from : provenance of the fit (description, files and their SHA-256, stations, licence).
    """

    season_start: str
    probabilities: tuple[float, ...]
    initial_wet_probability: float
    months: tuple[MonthPrecipitation, ...]
    variability: PrecipitationVariability
    climate: MonthlyClimate
    heat_index: HeatIndexModel
    fitted_from: Mapping[str, Any] = field(default_factory=dict)
    generator_version: str = GENERATOR_VERSION

    def month(self, month: int) -> MonthPrecipitation:
        """The table of ``month``, or of the nearest month that has one (ties: the earlier month)."""
        known = {m.month: m for m in self.months}
        if month in known:
            return known[month]
        nearest = min(known, key=lambda k: (abs(k - month), k))
        return known[nearest]

    def to_dict(self) -> dict[str, Any]:
        """Plain-Python representation (the YAML layout)."""
        return {
            "schema": SCHEMA,
            "generator": GENERATOR_NAME,
            "generator_version": self.generator_version,
            "season_start": self.season_start,
            "probabilities": [_r(p, 6) for p in self.probabilities],
            "precipitation": {
                "initial_wet_probability": _r(self.initial_wet_probability),
                "variability": {f.name: _r(getattr(self.variability, f.name)) for f in fields(self.variability)},
                "months": {
                    m.month: {
                        "dry_scale": _r(m.dry_scale),
                        "amount_scale": _r(m.amount_scale),
                        "dry_spell_h": [_r(x, 4) for x in m.dry_spell_h],
                        "wet_spell_h": [_r(x, 4) for x in m.wet_spell_h],
                        "amount_mm": [_r(x, 4) for x in m.amount_mm],
                    }
                    for m in self.months
                },
            },
            "monthly_climate": {
                "months": list(self.climate.months),
                "temperature_mean_c": [_r(x) for x in self.climate.temperature_mean_c],
                "sunshine_factor_mean": [_r(x) for x in self.climate.sunshine_factor_mean],
                "sd": [_r(x) for x in self.climate.sd],
                "correlation": [[_r(x, 4) for x in row] for row in self.climate.correlation],
                "sunshine_factor_bounds": [float(x) for x in self.climate.sunshine_factor_bounds],
            },
            "heat_index": {f.name: _r(getattr(self.heat_index, f.name)) for f in fields(self.heat_index)},
            "fitted_from": plain(dict(self.fitted_from)),
        }

    def to_yaml(self, path: str | Path) -> Path:
        """Write the parameter file (a few KB; flow-style lists keep the tables on one line each)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        text = (
            "# Parameters of fleetsim's synthetic weather generator (docs/generator.md).\n"
            "# Written by tools/fit_uppsala_weather.py; fitted statistics only, no observed series.\n"
            + yaml.dump(self.to_dict(), Dumper=_FlowListDumper, sort_keys=False, allow_unicode=True, width=100000)
        )
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
        return path


def _r(x: float, digits: int = 6) -> float:
    """Round to ``digits`` significant digits (keeps the YAML small and readable)."""
    x = float(x)
    if x == 0 or not math.isfinite(x):
        return x
    return float(f"{x:.{digits}g}")


def plain(obj: Any) -> Any:
    """Plain Python (str keys, lists, Python scalars) of a nested mapping, for YAML."""
    if isinstance(obj, Mapping):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


class _FlowListDumper(yaml.SafeDumper):
    """Block mappings, flow (one-line) lists."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)


_FlowListDumper.add_representer(list, _represent_list)
