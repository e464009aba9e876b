"""Planning a sizing experiment: the checks, the inputs and the DP units, resolved before anything is written.

:func:`plan` validates the file (the checks that need the powertrain's data: the DP's SoC window, the parameters'
numeric fields), resolves the parameters, the sizing grid and the duty cycle, and lists the DP units of the base
parameters and of every sweep point that needs DP results of its own (a point of a DP-independent parameter on the
base's SoC grid reuses the base's, as :func:`fleetsim.powertrain.series_hybrid.sizing.run_sweep` does).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fleetsim.batch.kinds.base import PlanOptions, refuse_weather_options
from fleetsim.batch.kinds.sizing.units import SizingContext
from fleetsim.batch.outdir import check_out_dir
from fleetsim.config.experiment import resolve_path
from fleetsim.config.load import read_yaml
from fleetsim.config.sizing import SizingExperimentSpec
from fleetsim.exceptions import ConfigError
from fleetsim.powertrain.series_hybrid import duty_cycle as dc
from fleetsim.powertrain.series_hybrid.dp import soc_grid
from fleetsim.powertrain.series_hybrid.model import (
    DutyCycle,
    SeriesHybridConfig,
    SeriesHybridParameters,
    load_parameters,
)
from fleetsim.powertrain.series_hybrid.sizing import (
    DP_INDEPENDENT_FIELDS,
    SizingGrid,
    sweep_points,
    violated_rules,
)
from fleetsim.validation import shown_value

#: The numeric fields of ``parameters.yaml`` a ``params:`` or ``sweep:`` entry may name.
NUMERIC_FIELDS: frozenset[str] = frozenset(
    f.name for f in dataclasses.fields(SeriesHybridParameters) if f.type in ("float", float)
)
_SOC_STEPS = "allowed: 0.001 … 0.1 dividing 0.85 (e.g. 0.05, 0.01, 0.005, 0.001)"


# ------------------------------------------------------------------------------------------------------ the plan
@dataclass(frozen=True)
class SweepPointPlan:
    """One sweep point: the parameter, its value, its parameter set (index into the context) and whether it reuses
    the DP outcomes of the base parameters (a DP-independent parameter on the base's SoC grid)."""

    name: str
    value: float
    variant: int
    reuse_base: bool


@dataclass(frozen=True)
class SizingPlan:
    """A validated sizing experiment with its parameters, cycle, grid and DP units resolved; nothing written yet."""

    path: Path
    spec: SizingExperimentSpec
    params: SeriesHybridParameters
    cycle: DutyCycle
    grid: SizingGrid
    config_hash: str
    out_dir: Path
    soc_step: float
    sweep: tuple[SweepPointPlan, ...]
    context: SizingContext
    force: bool = False
    warnings: tuple[str, ...] = ()

    @property
    def kind(self) -> str:
        return "series_hybrid_sizing"

    @property
    def name(self) -> str:
        return self.spec.name


def check_soc_step(value: float, file: Any, field_name: str) -> float:
    """A SoC step the DP accepts (it divides the SoC window), else a ConfigError naming ``field_name``."""
    try:
        soc_grid(value)
    except ValueError as exc:
        raise ConfigError(file, field_name, value, f"{exc}; {_SOC_STEPS}") from None
    return value


def _check_names(names: Sequence[str], file: Any, field_name: str, shown: Any) -> None:
    for name in names:
        if name not in NUMERIC_FIELDS:
            raise ConfigError(file, field_name, shown_value(shown),
                              f"unknown parameter {name!r}; allowed: numeric fields of parameters.yaml")


def _check_spec(spec: SizingExperimentSpec, data: dict[str, Any], path: Path) -> None:
    """The checks that need the powertrain's data (the DP's SoC window, the parameters' numeric fields)."""
    check_soc_step(data.get("soc_step", spec.soc_step), path, "soc_step")
    _check_names(list(spec.params), path, "params", data.get("params"))
    if spec.sweep is not None:
        raw = data.get("sweep") or {}
        check_soc_step(raw.get("soc_step", spec.sweep.soc_step), path, "sweep.soc_step")
        _check_names(list(spec.sweep.parameters), path, "sweep.parameters", raw.get("parameters"))


def _resolve(value: str, relative_to: Path) -> Path:
    """A path in the file, found as :func:`~fleetsim.config.experiment.resolve_path` finds it; one found nowhere
    is taken relative to the file's folder (where the error message says it was looked for)."""
    found = resolve_path(value, relative_to, must_exist=False)
    return found if found.is_absolute() or found.exists() else relative_to.parent / found


def _inputs(spec: SizingExperimentSpec, path: Path) -> tuple[SeriesHybridParameters, SizingGrid, DutyCycle]:
    """The parameters (file and overrides), the sizing grid and the duty cycle of the experiment."""
    if spec.parameters_file is not None:
        pfile = _resolve(spec.parameters_file, path)
        if not pfile.is_file():
            raise ConfigError(path, "parameters_file", spec.parameters_file, f"file not found (looked for {pfile})")
        params = load_parameters(pfile)
    else:
        params = load_parameters()
    if spec.params:
        params = dataclasses.replace(params, **{k: float(v) for k, v in spec.params.items()})
    g = spec.grid
    base = SizingGrid.from_parameters(params)
    grid = SizingGrid(
        tuple(g.ice_kw) if g.ice_kw else base.ice_kw,
        tuple(g.generator_kw) if g.generator_kw else base.generator_kw,
        tuple(g.battery_kwh) if g.battery_kwh else base.battery_kwh,
        tuple(g.gear_ratio) if g.gear_ratio else base.gear_ratio,
    )
    if spec.duty_cycle_csv is not None:
        csv = _resolve(spec.duty_cycle_csv, path)
        if not csv.is_file():
            raise ConfigError(path, "duty_cycle_csv", spec.duty_cycle_csv, f"file not found (looked for {csv})")
        cycle = dc.read_duty_cycle_csv(csv)
    else:
        cycle = dc.generate_vineyard_day(spec.seed, params)
    return params, grid, cycle


def _feasible(grid: SizingGrid, params: SeriesHybridParameters) -> list[SeriesHybridConfig]:
    """The grid's configurations that pass the rules under ``params``, in grid order (those the DP solves)."""
    return [c for c in grid.configurations(params.em_rated_kw) if not violated_rules(c, params)]


def _units(spec: SizingExperimentSpec, params: SeriesHybridParameters, grid: SizingGrid, cycle: DutyCycle,
           step: float) -> tuple[SizingContext, tuple[SweepPointPlan, ...]]:  # fmt: skip
    """The DP units of the base and of every sweep point, as run_sizing and run_sweep would solve them."""
    variants, steps = [params], [step]
    units: list[tuple[int, SeriesHybridConfig]] = [(0, c) for c in _feasible(grid, params)]
    base_solved = {c for _, c in units}
    points: list[SweepPointPlan] = []
    if spec.sweep is not None:
        sweep_step = spec.sweep.soc_step
        same_grid = math.isclose(sweep_step, step)
        for name, value in sweep_points(spec.sweep.parameters):
            p = dataclasses.replace(params, **{name: value})
            reuse = same_grid and name in DP_INDEPENDENT_FIELDS
            variants.append(p)
            steps.append(sweep_step)
            k = len(variants) - 1
            units += [(k, c) for c in _feasible(grid, p) if not (reuse and c in base_solved)]
            points.append(SweepPointPlan(name, value, k, reuse))
    return SizingContext(cycle, tuple(variants), tuple(steps), tuple(units)), tuple(points)


def plan(path: Path, spec: SizingExperimentSpec, options: PlanOptions) -> SizingPlan:
    """Validate a sizing experiment and resolve its inputs and DP units; write nothing.

    Raises
    ------
    ConfigError
        Naming the file (or the command line), the field, the value and what is allowed.
    """
    refuse_weather_options(options, "series_hybrid_sizing", "it runs one duty cycle")
    data = read_yaml(path)
    _check_spec(spec, data, path)
    params, grid, cycle = _inputs(spec, path)
    digest = hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]
    if options.out is not None:
        out_dir = Path(options.out)
    else:
        out_dir = Path(spec.out) if spec.out else Path("results") / spec.name
    check_out_dir(out_dir, force=options.force, file=path if options.out is None else "command line")
    context, points = _units(spec, params, grid, cycle, spec.soc_step)
    return SizingPlan(path, spec, params, cycle, grid, digest, out_dir, spec.soc_step, points, context, options.force)
