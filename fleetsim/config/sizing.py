"""The schema of a series-hybrid sizing experiment (``kind: series_hybrid_sizing``; SPEC §12.3, §13).

A sizing file names the duty cycle (a seed of the generator, or a CSV file), the SoC grid of the DP, the sizing
grid, overrides of ``data/series_hybrid/parameters.yaml`` and an optional one-at-a-time sensitivity ``sweep:``.
This module only says what a valid file looks like; what needs the powertrain's own data (that a SoC step
divides the DP's SoC window, that a ``params:``/``sweep:`` name is a numeric field of the parameters) is checked
when the batch plans the experiment (fleetsim.batch.kinds.sizing), with the same kind of ConfigError.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

#: The sweep inputs of PE2024's sensitivity study (documentation; any numeric field of the parameters is accepted).
PAPER_SWEEP: dict[str, list[float]] = {
    "fuel_cost_eur_per_l": [0.2, 0.6, 1.0, 1.4, 1.8, 2.2],
    "electricity_cost_eur_per_kwh": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
    "grid_emission_factor_g_per_kwh": [0, 100, 200, 300, 400, 500],
    "white_certificate_cost_eur_per_t": [0, 50, 100, 150],
    "battery_cost_eur_per_kwh": [50, 100, 150, 200, 250],
}


class SizingGridSpec(BaseModel):
    """Candidate sizes; a missing list takes the one of ``parameters.yaml`` (PE2024 §4.1)."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    ice_kw: list[float] | None = Field(default=None, min_length=1)
    generator_kw: list[float] | None = Field(default=None, min_length=1)
    battery_kwh: list[float] | None = Field(default=None, min_length=1)
    gear_ratio: list[float] | None = Field(default=None, min_length=1)

    @field_validator("ice_kw", "generator_kw", "battery_kwh", "gear_ratio")
    @classmethod
    def _positive(cls, v: list[float] | None) -> list[float] | None:
        if v is not None and any(not (x > 0 and math.isfinite(x)) for x in v):
            raise ValueError("every size must be a finite number > 0")
        return v


class SizingSweepSpec(BaseModel):
    """One-at-a-time sweep of parameters (PE2024's sensitivity study), each point re-running the sizing."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    #: SoC grid step of the sweep's DP [-] (checked against the DP's SoC window when planned)
    soc_step: float = 0.05
    parameters: dict[str, list[float]] = Field(min_length=1)

    @field_validator("parameters")
    @classmethod
    def _values(cls, v: dict[str, list[float]]) -> dict[str, list[float]]:
        for name, values in v.items():
            if not values:
                raise ValueError(f"{name}: give at least one value")
        return v


class SizingExperimentSpec(BaseModel):
    """The schema of a ``kind: series_hybrid_sizing`` experiment file."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    kind: Literal["series_hybrid_sizing"]
    name: str = Field(min_length=1)
    description: str = ""
    #: seed of the vineyard-day generator (SPEC §12.4), unless ``duty_cycle_csv`` is given
    seed: int = Field(default=2024, ge=0)
    duty_cycle_csv: str | None = None
    parameters_file: str | None = None
    #: SoC grid step of the DP [-]
    soc_step: float = 0.01
    grid: SizingGridSpec = SizingGridSpec()
    #: overrides of numeric fields of the parameters
    params: dict[str, float] = Field(default_factory=dict)
    sweep: SizingSweepSpec | None = None
    out: str | None = None
