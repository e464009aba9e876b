"""Global sensitivity analysis of an experiment (issue 13, part 4): ``analysis: {method: sobol | morris, …}``.

The section names config paths with ranges (any path a sweep may vary: ``vehicles.count``,
``energy_supply.charger_power_kw``, ``farm.fields.distance_km``, ``model.<option>``); SALib draws the sample
(Saltelli/Sobol' sequences for ``sobol``, Morris trajectories for ``morris``) and every sample row becomes a sweep
point of the experiment (:func:`fleetsim.config.experiment.expand_points`), so the runs go through the normal batch
engine (store, resume, progress, Dask). The report computes the indices from the stored runs
(:mod:`fleetsim.report.sensitivity`). The sample is deterministic: it is drawn again from this spec wherever it is
needed (the manifest keeps the spec).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from fleetsim.config.schema import Spec

#: The run metrics an analysis may take as outputs (columns of runs.parquet).
DEFAULT_OUTPUTS: tuple[str, ...] = ("t_d_days", "t_spring_days", "grid_energy_kwh", "diesel_l")


class AnalysisParameter(Spec):
    """One input of the analysis: a config path drawn uniformly in [``low``, ``high``] (rounded for a whole-number
    field, ``integer: true``), on the systems named (default: every system that has the path)."""

    low: float
    high: float
    integer: bool = False
    systems: tuple[str, ...] | None = None

    @model_validator(mode="after")
    def _range(self) -> AnalysisParameter:
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        return self


class AnalysisSpec(Spec):
    """``analysis:`` of an experiment file."""

    method: Literal["sobol", "morris"]
    #: Sobol': N, giving N (D + 2) runs per system (a power of 2); Morris: the number of trajectories, N (D + 1) runs
    samples: Annotated[int, Field(ge=2, le=1_000_000, strict=True)] = 64
    seed: Annotated[int, Field(ge=0, strict=True)] = 20240101
    #: Morris: the grid levels of each input
    levels: Annotated[int, Field(ge=2, le=100, strict=True)] = 4
    outputs: tuple[str, ...] = Field(default=DEFAULT_OUTPUTS, min_length=1)
    parameters: dict[str, AnalysisParameter] = Field(min_length=1)

    def problem(self) -> dict[str, Any]:
        """The SALib problem: the parameter paths and their bounds."""
        return {"num_vars": len(self.parameters), "names": list(self.parameters),
                "bounds": [[p.low, p.high] for p in self.parameters.values()]}


def analysis_sample(spec: AnalysisSpec) -> np.ndarray:
    """The sample matrix (rows × parameters, in the spec's order), drawn by SALib with the spec's seed; whole-number
    inputs rounded."""
    if spec.method == "sobol":
        from SALib.sample import sobol

        x = sobol.sample(spec.problem(), spec.samples, calc_second_order=False, seed=spec.seed)
    else:
        from SALib.sample import morris

        x = morris.sample(spec.problem(), spec.samples, num_levels=spec.levels, seed=spec.seed)
    for j, p in enumerate(spec.parameters.values()):
        if p.integer:
            x[:, j] = np.round(x[:, j])
    return x


def sample_values(spec: AnalysisSpec, row: np.ndarray) -> tuple[tuple[str, Any], ...]:
    """One sample row as sweep values ``((path, value), …)`` (whole-number inputs as ``int``)."""
    return tuple((path, int(v) if p.integer else float(v)) for (path, p), v in zip(spec.parameters.items(), row,
                                                                                 strict=True))
