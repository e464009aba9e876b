"""Reading and checking the generator's parameter file (``weather/uppsala/generator.yaml``; docs/generator.md).

The file's layout is a frozen pydantic model (unknown keys refused); an error names the file, the field path, the
value and what is allowed, worded as every other fleetsim file error (:mod:`fleetsim.validation`). Checks that
relate one field to another (every quantile table as long as ``probabilities``, the climate's vectors and matrix
sized by its months) are made after the model, so that they too name the field.
"""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    Strict,
    field_validator,
)

from fleetsim.exceptions import ConfigError
from fleetsim.validation import validate
from fleetsim.weather.dataset import NOMINAL_YEAR
from fleetsim.weather.generator.parameters import (
    GeneratorParameters,
    HeatIndexModel,
    MonthlyClimate,
    MonthPrecipitation,
    PrecipitationVariability,
)

__all__ = ["ParameterFile", "load_parameters", "parse_parameters"]

#: A finite number; true/false and quoted numbers are refused.
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]
NonNegative = Annotated[Number, Field(ge=0.0)]
Share = Annotated[Number, Field(ge=0.0, le=1.0)]
Correlation = Annotated[Number, Field(ge=-1.0, le=1.0)]
#: sd of a log-normal factor [-]: 5 is far beyond any climate's spread.
Spread = Annotated[Number, Field(ge=0.0, le=5.0)]
Scale = Annotated[Number, Field(ge=1e-3, le=1e3)]
Month = Annotated[int, Strict(), Field(ge=1, le=12)]
#: A month key of ``precipitation.months`` (YAML writes it as a number; "5" is accepted too).
MonthKey = Annotated[int, Field(ge=1, le=12)]


def _text(value: Any) -> Any:
    """A version written as a bare number (``1.0``) is the text "1.0"."""
    return str(value) if isinstance(value, int | float) and not isinstance(value, bool) else value


class _Section(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class VariabilitySection(_Section):
    """``precipitation.variability``: see :class:`~fleetsim.weather.generator.parameters.PrecipitationVariability`."""

    season_occurrence_sd: Spread
    season_intensity_sd: Spread
    season_correlation: Correlation
    month_occurrence_sd: Spread
    month_intensity_sd: Spread
    amount_lag1_correlation: Share
    amount_spell_share: Share
    amount_length_correlation: Correlation


class MonthSection(_Section):
    """``precipitation.months.<m>``: quantile tables [h, mm] at ``probabilities`` and calibration scales [-]."""

    dry_scale: Scale
    amount_scale: Scale
    dry_spell_h: tuple[NonNegative, ...]
    wet_spell_h: tuple[NonNegative, ...]
    amount_mm: tuple[NonNegative, ...]

    @field_validator("dry_spell_h", "wet_spell_h", "amount_mm")
    @classmethod
    def _quantiles(cls, values: tuple[float, ...]) -> tuple[float, ...]:
        if np.any(np.diff(values) < 0):
            raise ValueError("quantiles must not decrease along the list")
        if not values or values[-1] <= 0:
            raise ValueError("quantiles with a positive maximum")
        return values


class PrecipitationSection(_Section):
    initial_wet_probability: Share
    variability: VariabilitySection
    months: Annotated[dict[MonthKey, MonthSection], Field(min_length=1)]


class ClimateSection(_Section):
    """``monthly_climate``: see :class:`~fleetsim.weather.generator.parameters.MonthlyClimate`."""

    months: Annotated[tuple[Month, ...], Field(min_length=1)]
    temperature_mean_c: tuple[Number, ...]
    sunshine_factor_mean: tuple[Number, ...]
    sd: tuple[NonNegative, ...]
    correlation: tuple[tuple[Correlation, ...], ...]
    sunshine_factor_bounds: tuple[NonNegative, NonNegative] = (0.05, 1.0)

    @field_validator("months")
    @classmethod
    def _distinct(cls, months: tuple[int, ...]) -> tuple[int, ...]:
        if len(set(months)) != len(months):
            raise ValueError("a list of distinct calendar months 1…12")
        return months

    @field_validator("sunshine_factor_bounds")
    @classmethod
    def _bounds(cls, bounds: tuple[float, float]) -> tuple[float, float]:
        if bounds[0] >= bounds[1] or bounds[1] > 1.5:
            raise ValueError("0 ≤ low < high ≤ 1.5")
        return bounds


class HeatIndexSection(_Section):
    intercept: Number
    slope: Number
    residual_sd: NonNegative
    exponent: NonNegative = 1.514


class ParameterFile(_Section):
    """The whole parameter file, as :meth:`GeneratorParameters.to_dict` writes it."""

    schema_id: Literal["fleetsim.weather.generator/1"] = Field(alias="schema")  # = parameters.SCHEMA
    generator: str | None = None
    generator_version: Annotated[str, BeforeValidator(_text)]
    season_start: str
    probabilities: tuple[NonNegative, ...]
    precipitation: PrecipitationSection
    monthly_climate: ClimateSection
    heat_index: HeatIndexSection
    fitted_from: dict[Any, Any] | None = None

    @field_validator("season_start")
    @classmethod
    def _date(cls, season_start: str) -> str:
        try:
            month, day = season_start.split("-")
            dt.date(NOMINAL_YEAR, int(month), int(day))
        except ValueError:
            raise ValueError("a date 'MM-DD'") from None
        return season_start

    @field_validator("probabilities")
    @classmethod
    def _grid(cls, probs: tuple[float, ...]) -> tuple[float, ...]:
        if len(probs) < 2 or probs[0] != 0.0 or probs[-1] != 1.0 or np.any(np.diff(probs) <= 0):
            raise ValueError("an increasing list from 0 to 1")
        return probs


def _check_shapes(f: ParameterFile, file: str) -> None:
    """The checks that relate fields: table lengths, the climate's vector and matrix sizes, the matrix itself."""
    n = len(f.probabilities)
    for month, tables in f.precipitation.months.items():
        for name in ("dry_spell_h", "wet_spell_h", "amount_mm"):
            values = getattr(tables, name)
            if len(values) != n:
                raise ConfigError(file, f"precipitation.months.{month}.{name}", f"{len(values)} values",
                                  f"exactly {n} values (one per probability)")
    c = f.monthly_climate
    k = len(c.months)
    for name, size in (("temperature_mean_c", k), ("sunshine_factor_mean", k), ("sd", 2 * k)):
        values = getattr(c, name)
        if len(values) != size:
            raise ConfigError(file, f"monthly_climate.{name}", f"{len(values)} values", f"exactly {size} values")
    if len(c.correlation) != 2 * k or any(len(row) != 2 * k for row in c.correlation):
        raise ConfigError(file, "monthly_climate.correlation", f"{len(c.correlation)} rows",
                          f"a {2 * k}×{2 * k} matrix (list of rows)")
    m = np.array(c.correlation)
    if not np.allclose(m, m.T, atol=1e-6) or not np.allclose(np.diag(m), 1.0, atol=1e-6):
        raise ConfigError(file, "monthly_climate.correlation", "matrix", "a symmetric matrix with unit diagonal")
    if np.linalg.eigvalsh((m + m.T) / 2).min() < -1e-6:
        raise ConfigError(file, "monthly_climate.correlation", "matrix", "a positive semi-definite matrix")


def parse_parameters(data: Any, file: str | Path = "<parameters>") -> GeneratorParameters:
    """Validate the YAML layout and build the parameters; raises :class:`ConfigError` naming file and field."""
    f = validate(ParameterFile, data, file)
    _check_shapes(f, str(file))
    p, c, h = f.precipitation, f.monthly_climate, f.heat_index
    months = tuple(
        MonthPrecipitation(
            month=month,
            dry_spell_h=t.dry_spell_h,
            wet_spell_h=t.wet_spell_h,
            amount_mm=t.amount_mm,
            dry_scale=t.dry_scale,
            amount_scale=t.amount_scale,
        )
        for month, t in sorted(p.months.items())
    )
    return GeneratorParameters(
        season_start=f.season_start,
        probabilities=f.probabilities,
        initial_wet_probability=p.initial_wet_probability,
        months=months,
        variability=PrecipitationVariability(**p.variability.model_dump()),
        climate=MonthlyClimate(
            months=c.months,
            temperature_mean_c=c.temperature_mean_c,
            sunshine_factor_mean=c.sunshine_factor_mean,
            sd=c.sd,
            correlation=c.correlation,
            sunshine_factor_bounds=c.sunshine_factor_bounds,
        ),
        heat_index=HeatIndexModel(**h.model_dump()),
        fitted_from=dict(f.fitted_from or {}),
        generator_version=f.generator_version,
    )


def load_parameters(path: str | Path) -> GeneratorParameters:
    """Read and validate a generator parameter file (``weather/uppsala/generator.yaml``).

    Raises
    ------
    ConfigError : the file is missing, not YAML, or a field is missing or invalid (the message names the file and
        the field path).
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(path, "<file>", str(path), "a generator parameter file (YAML) that exists")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise ConfigError(path, "<file>", None, f"valid YAML ({exc})") from exc
    return parse_parameters(data, path)
