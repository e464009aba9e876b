"""The series-hybrid sizing experiment (``kind: series_hybrid_sizing``; SPEC §12.3, §13, §13.1).

An experiment YAML names the duty cycle (a seed of the generator, or a CSV file), the SoC grid, the sizing
grid, parameter overrides and an optional one-at-a-time sweep. :func:`run_sizing_experiment` runs PE2024's
two-level optimisation and writes ``configurations.parquet``, ``summary.json``, ``trajectory.parquet``
(1-s rows of the optimum), ``sweep.parquet`` (with a sweep), ``figures/*.png`` and ``manifest.json`` into a
temporary folder that is renamed to the output folder only when everything is written.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import shutil
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field, field_validator

from fleetsim._version import __version__
from fleetsim.config.load import read_yaml, validate
from fleetsim.exceptions import ConfigError
from fleetsim.powertrain.series_hybrid import duty_cycle as dc
from fleetsim.powertrain.series_hybrid.dp import DPResult, soc_grid
from fleetsim.powertrain.series_hybrid.model import (
    DutyCycle,
    SeriesHybridConfig,
    SeriesHybridParameters,
    load_parameters,
)
from fleetsim.powertrain.series_hybrid.sizing import (
    SizingGrid,
    SizingResult,
    reference_rows,
    run_sizing,
    run_sweep,
    solve_configuration,
)

#: The numeric fields of ``parameters.yaml`` a ``params:`` or ``sweep:`` entry may name.
_NUMERIC_FIELDS: frozenset[str] = frozenset(
    f.name for f in dataclasses.fields(SeriesHybridParameters) if f.type in ("float", float)
)
#: The sweep inputs of PE2024's sensitivity study (documentation; any numeric field is accepted).
PAPER_SWEEP: dict[str, list[float]] = {
    "fuel_cost_eur_per_l": [0.2, 0.6, 1.0, 1.4, 1.8, 2.2],
    "electricity_cost_eur_per_kwh": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
    "grid_emission_factor_g_per_kwh": [0, 100, 200, 300, 400, 500],
    "white_certificate_cost_eur_per_t": [0, 50, 100, 150],
    "battery_cost_eur_per_kwh": [50, 100, 150, 200, 250],
}


def _check_soc_step(value: float) -> float:
    try:
        soc_grid(value)
    except ValueError as exc:
        raise ValueError(f"{exc}; allowed: 0.001 … 0.1 dividing 0.85 (e.g. 0.05, 0.01, 0.005, 0.001)") from None
    return value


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


class SweepSpec(BaseModel):
    """One-at-a-time sweep of parameters (PE2024's sensitivity study), each re-running the sizing."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    soc_step: float = 0.05
    parameters: dict[str, list[float]] = Field(min_length=1)

    @field_validator("soc_step")
    @classmethod
    def _step(cls, v: float) -> float:
        return _check_soc_step(v)

    @field_validator("parameters")
    @classmethod
    def _known(cls, v: dict[str, list[float]]) -> dict[str, list[float]]:
        for name, values in v.items():
            if name not in _NUMERIC_FIELDS:
                raise ValueError(f"unknown parameter {name!r}; allowed: numeric fields of parameters.yaml")
            if not values:
                raise ValueError(f"{name}: give at least one value")
        return v


class SizingExperimentSpec(BaseModel):
    """The schema of a ``kind: series_hybrid_sizing`` experiment file."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    kind: Literal["series_hybrid_sizing"]
    name: str = Field(min_length=1)
    description: str = ""
    seed: int = Field(default=2024, ge=0)
    duty_cycle_csv: str | None = None
    parameters_file: str | None = None
    soc_step: float = 0.01
    grid: SizingGridSpec = SizingGridSpec()
    params: dict[str, float] = Field(default_factory=dict)
    sweep: SweepSpec | None = None
    out: str | None = None

    @field_validator("soc_step")
    @classmethod
    def _step(cls, v: float) -> float:
        return _check_soc_step(v)

    @field_validator("params")
    @classmethod
    def _known(cls, v: dict[str, float]) -> dict[str, float]:
        for name in v:
            if name not in _NUMERIC_FIELDS:
                raise ValueError(f"unknown parameter {name!r}; allowed: numeric fields of parameters.yaml")
        return v



@dataclasses.dataclass(frozen=True)
class SizingExperiment:
    """A validated experiment with its parameters, cycle and grid resolved."""

    path: Path
    spec: SizingExperimentSpec
    params: SeriesHybridParameters
    cycle: DutyCycle
    grid: SizingGrid
    config_hash: str


def _resolve(value: str, relative_to: Path) -> Path:
    """A path in the file: absolute, or relative to the working folder, the file's folder, the repository."""
    from fleetsim.paths import REPO_ROOT

    p = Path(value)
    if p.is_absolute():
        return p
    for base in (Path.cwd(), relative_to.parent, REPO_ROOT):
        if (base / p).exists():
            return base / p
    return relative_to.parent / p


def load_sizing_experiment(path: str | Path) -> SizingExperiment:
    """Read and validate a sizing experiment; every error is a ConfigError naming the file and field path."""
    path = Path(path)
    data = read_yaml(path)
    spec = validate(SizingExperimentSpec, data, path)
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
    digest = hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]
    return SizingExperiment(path, spec, params, cycle, grid, digest)


# ----------------------------------------------------------------------------------------- outputs
def _finite(x: Any) -> Any:
    """JSON-safe value: non-finite floats become null, numpy scalars Python numbers."""
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(float(x)) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    return x


def trajectory_frame(cycle: DutyCycle, r: DPResult) -> pd.DataFrame:
    """1-s rows of the optimum: time_s, u1, u2, soc (at the start of the step), the loads and the powers [kW]."""
    p = r.powers_kw
    n = r.u1.size
    zeros = np.zeros(n)
    return pd.DataFrame(
        {
            "time_s": np.asarray(cycle.time_s, float),
            "operation": np.asarray(cycle.operation).astype(str),
            "u1": r.u1.astype(np.int64),
            "u2": r.u2_names.astype(str),
            "soc": r.soc[:-1],
            "traction_kw": np.asarray(cycle.traction_kw, float),
            "pto_kw": np.asarray(cycle.pto_kw, float),
            "hydraulic_kw": np.asarray(cycle.hydraulic_kw, float),
            "ice_kw": p.get("ice_kw", zeros),
            "generator_kw": p.get("generator_kw", zeros),
            "battery_kw": p.get("battery_kw", zeros),
            "battery_chem_kw": p["battery_chem_kw"],
            "fuel_g": r.fuel_g,
        }
    )


def _summary(exp: SizingExperiment, result: SizingResult, best: DPResult | None, soc_step: float,
             wall_s: float) -> dict[str, Any]:  # fmt: skip
    refs = reference_rows(exp.params)
    opt = dict(result.optimum) if result.optimum else None
    if opt is not None and best is not None:
        opt["soc_end"] = float(best.soc[-1])
        opt["forward_corrections"] = best.forward_corrections
    rows = result.rows
    return _finite(
        {
            "experiment": exp.spec.name,
            "soc_step": soc_step,
            "seed": exp.spec.seed,
            "cycle_s": float(len(exp.cycle.time_s) * exp.cycle.dt_s),
            "n_configurations": len(rows),
            "n_feasible": int(sum(r["feasible"] for r in rows)),
            "n_solved": len(result.controls),
            "wall_s": wall_s,
            "optimum": opt,
            "traditional": refs["traditional"],
            "electric": refs["electric"],
        }
    )


def _write_atomically(out: Path, write: Any) -> None:
    """Call ``write(tmp_dir)``, then put ``tmp_dir`` in place of ``out`` (an older ``out`` is replaced)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it private; the result folder is an ordinary one
    try:
        write(tmp)
        if out.exists():
            old = out.parent / f".{out.name}.old-{os.getpid()}"
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def run_sizing_experiment(
    path: Path,
    out_dir: Path | None = None,
    *,
    workers: int | None = None,
    soc_step: float | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Run a ``kind: series_hybrid_sizing`` experiment and write its outputs (SPEC §13.1).

    Parameters
    ----------
    path
        The experiment YAML.
    out_dir
        Output folder; default the file's ``out``, else ``results/<name>``.
    workers
        Processes for the configurations (None = all cores).
    soc_step
        Overrides the file's SoC grid step [-].
    progress
        Show a progress bar (stderr).

    Returns
    -------
    dict
        The content of ``summary.json``.

    Raises
    ------
    ConfigError
        Before anything runs, for a bad file or option.
    """
    from fleetsim.powertrain.series_hybrid import figures

    exp = load_sizing_experiment(path)
    if soc_step is not None:
        try:
            _check_soc_step(soc_step)
        except ValueError as exc:
            raise ConfigError("command line", "soc_step", soc_step, str(exc)) from None
    if workers is not None and workers < 1:
        raise ConfigError("command line", "workers", workers, "a whole number ≥ 1")
    step = exp.spec.soc_step if soc_step is None else soc_step
    if out_dir is None:
        out_dir = Path(exp.spec.out) if exp.spec.out else Path("results") / exp.spec.name
    started = datetime.now(timezone.utc)
    t0 = time.perf_counter()

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=0, desc=f"{exp.spec.name}: configurations", unit="cfg", leave=False)

    def on_done(k: int, total: int) -> None:
        if bar is not None:
            bar.total = total
            bar.n = k
            bar.refresh()

    try:
        result = run_sizing(exp.cycle, exp.params, exp.grid, step, workers=workers, on_done=on_done)
        best = None
        if result.optimum is not None:
            o = result.optimum
            config = SeriesHybridConfig(o["ice_kw"], o["generator_kw"], o["battery_kwh"], o["gear_ratio"],
                                        em_kw=exp.params.em_rated_kw)  # fmt: skip
            best = solve_configuration(config, exp.cycle, exp.params, step)
        sweep_rows = None
        if exp.spec.sweep is not None:
            sweep_step = exp.spec.sweep.soc_step
            base = result if math.isclose(sweep_step, step) else None
            if bar is not None:
                bar.set_description(f"{exp.spec.name}: sweep")

            def on_point(name: str, value: float) -> None:
                if bar is not None:
                    bar.set_postfix_str(f"{name}={value:g}")

            sweep_rows = run_sweep(exp.cycle, exp.params, exp.grid, exp.spec.sweep.parameters, sweep_step,
                                   workers=workers, base=base, on_point=on_point)  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - t0
    summary = _summary(exp, result, best, step, wall)
    configurations = pd.DataFrame(result.rows)
    manifest = _finite(
        {
            "fleetsim_version": __version__,
            "experiment": str(Path(path)),
            "config_hash": exp.config_hash,
            "kind": "series_hybrid_sizing",
            "seed": exp.spec.seed,
            "duty_cycle": exp.cycle.source,
            "parameters": exp.params.source,
            "soc_step": step,
            "workers": workers,
            "started": started.isoformat(),
            "finished": datetime.now(timezone.utc).isoformat(),
            "wall_s": wall,
            "n_configurations": len(result.rows),
            "n_solved": len(result.controls),
        }
    )

    def write(tmp: Path) -> None:
        configurations.to_parquet(tmp / "configurations.parquet", index=False)
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n", encoding="utf-8")
        fig_dir = tmp / "figures"
        fig_dir.mkdir()
        refs = reference_rows(exp.params)
        figures.plot_configurations(configurations, refs, fig_dir / "j_by_configuration.png")
        if best is not None:
            traj = trajectory_frame(exp.cycle, best)
            traj.to_parquet(tmp / "trajectory.parquet", index=False)
            figures.plot_trajectory(traj, fig_dir / "optimum_trajectory.png", title=_config_title(result))
        if sweep_rows is not None:
            sweep = pd.DataFrame(sweep_rows)
            sweep.to_parquet(tmp / "sweep.parquet", index=False)
            figures.plot_sweep(sweep, fig_dir / "sweep.png")

    _write_atomically(Path(out_dir), write)
    return summary


def _config_title(result: SizingResult) -> str:
    o = result.optimum
    if o is None:
        return ""
    return (f"optimum: ICE {o['ice_kw']:g} kW, GEN {o['generator_kw']:g} kW, battery {o['battery_kwh']:g} kWh, "
            f"G {o['gear_ratio']:g}")  # fmt: skip
