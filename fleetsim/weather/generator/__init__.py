"""The synthetic weather generator (SPEC §4.2; docs/generator.md): its parameters, their file, and generation.

- :mod:`~fleetsim.weather.generator.parameters` — the frozen parameter types and their YAML layout;
- :mod:`~fleetsim.weather.generator.parameter_file` — reading and checking ``generator.yaml``;
- :mod:`~fleetsim.weather.generator.sampling` — deterministic seasons from the parameters and a seed.

The parameters are fitted by :mod:`fleetsim.weather.fit`, which imports this package (never the other way round).
This ``__all__`` is the package's public surface.
"""

from __future__ import annotations

from fleetsim.weather.generator.parameter_file import load_parameters, parse_parameters
from fleetsim.weather.generator.parameters import (
    AMOUNT_RESOLUTION_MM,
    BUNDLED_PARAMETER_FILE,
    BUNDLED_SEED,
    GENERATOR_NAME,
    GENERATOR_VERSION,
    MAX_SEASON_HOURS,
    SCHEMA,
    SPELL_RESOLUTION_H,
    GeneratorParameters,
    HeatIndexModel,
    MonthlyClimate,
    MonthPrecipitation,
    PrecipitationVariability,
)
from fleetsim.weather.generator.sampling import (
    generate,
    generate_season,
    month_of_hour,
    synthetic_metadata,
)

__all__ = [
    "AMOUNT_RESOLUTION_MM",
    "BUNDLED_PARAMETER_FILE",
    "BUNDLED_SEED",
    "GENERATOR_NAME",
    "GENERATOR_VERSION",
    "MAX_SEASON_HOURS",
    "SCHEMA",
    "SPELL_RESOLUTION_H",
    "GeneratorParameters",
    "HeatIndexModel",
    "MonthPrecipitation",
    "MonthlyClimate",
    "PrecipitationVariability",
    "generate",
    "generate_season",
    "load_parameters",
    "month_of_hour",
    "parse_parameters",
    "synthetic_metadata",
]
