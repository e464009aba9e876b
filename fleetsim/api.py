"""The public Python API, for notebooks and scripts (re-exported by ``import fleetsim``).

::

    import fleetsim
    from fleetsim.report import fig_distribution

    exp = fleetsim.load_experiment("experiments/uppsala_base.yaml")
    cc = exp.system("CC")
    more_power = cc.model_copy(update={"energy_supply": cc.energy_supply.model_copy(update={"charger_power_kw": 100})})
    variant = exp.model_copy(update={"name": "cc_100kw", "systems": (more_power,)})
    res = fleetsim.run(variant, seasons="1-5", workers=2)
    res.runs, res.vehicles, res.tasks, res.states, res.summary()
    fig_distribution(res).savefig("t_d.png")
    res = fleetsim.Results.open("results/uppsala_base")       # stored results, without running anything

The command line (``fleetsim run``, ``fleetsim report``) is a shell over the same calls: :func:`run` plans and runs
the experiment through :mod:`fleetsim.batch` (the same store, resume, executors and manifest) and returns
:class:`~fleetsim.report.results.Results`, whose tables the report's figure functions take.
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fleetsim.batch import BatchPlan, plan_batch, run_batch
from fleetsim.config.experiment import Experiment as _FileExperiment
from fleetsim.config.experiment import ExperimentSpec, load_experiment as _load_file_experiment, resolve_path
from fleetsim.config.load import load_farm, validate
from fleetsim.config.schema import SystemSpec
from fleetsim.exceptions import ConfigError, FleetsimError
from fleetsim.report.results import Results

__all__ = ["Experiment", "Results", "load_experiment", "run"]


@dataclasses.dataclass(frozen=True)
class Experiment(_FileExperiment):
    """A validated fleet experiment: its spec (:attr:`spec`, an ``ExperimentSpec``), its resolved farm
    (:attr:`farm`) and paths. Frozen: a variant is made with :meth:`model_copy`, which validates it again."""

    def model_copy(self, *, update: Mapping[str, Any] | None = None, deep: bool = False) -> Experiment:  # noqa: ARG002
        """A copy with the spec's fields in ``update`` replaced (as pydantic's ``model_copy``), validated again
        (a :class:`~fleetsim.exceptions.ConfigError` names the field); a new ``farm`` or ``weather`` is resolved
        relative to the experiment file as when it is loaded. Sub-specs (a system, its supply) are edited the same
        way: ``system.model_copy(update={...})``.

        ``deep`` is accepted for pydantic's signature; the copy never shares a mutable part (specs are frozen).
        """
        update = dict(update or {})
        spec = validate(ExperimentSpec, self.spec.model_copy(update=update).model_dump(), self.path)
        farm, farm_path, weather_path = self.farm, self.farm_path, self.weather_path
        if "farm" in update:
            farm_path = resolve_path(spec.farm, self.path)
            if not farm_path.is_file():
                raise ConfigError(self.path, "farm", spec.farm, f"farm file not found (looked for {farm_path})")
            farm = load_farm(farm_path)
        if "weather" in update:
            weather_path = resolve_path(spec.weather, self.path)
            if not weather_path.is_dir():
                raise ConfigError(self.path, "weather", spec.weather, "weather dataset folder not found")
        return dataclasses.replace(self, spec=spec, farm=farm, farm_path=farm_path, weather_path=weather_path)

    def system(self, name: str) -> SystemSpec:
        """The system called ``name`` (a :class:`KeyError` lists the names)."""
        for s in self.spec.systems:
            if s.name == name:
                return s
        raise KeyError(f"no system {name!r} in {self.name}; it has {[s.name for s in self.spec.systems]}")


def load_experiment(path: str | Path) -> Experiment:
    """Read and validate a fleet experiment file (``experiments/*.yaml``) with its farm and weather folder.

    Raises
    ------
    ConfigError
        Naming the file, the field, the value and what is allowed — before anything runs.
    """
    exp = _load_file_experiment(path)
    return Experiment(**{f.name: getattr(exp, f.name) for f in dataclasses.fields(_FileExperiment)})


def run(
    experiment: Experiment | str | Path,
    weather: str | Path | None = None,
    seasons: str | int | None = None,
    workers: int | None = None,
    out: str | Path | None = None,
    *,
    resume: bool = True,
    progress: bool = False,
) -> Results:
    """Run a fleet experiment (in memory, or its file) through the batch and return its stored results.

    Parameters
    ----------
    experiment : an :class:`Experiment` (:func:`load_experiment`, edited with ``model_copy``) or a file.
    weather : a weather dataset folder replacing the experiment's.
    seasons : a season selection replacing the experiment's: ``"A-B"``, ``"A,B,…"``, ``"all"`` or a number N.
    workers : worker processes (default: all cores; 1 runs in this process).
    out : the results folder; default a new temporary folder (kept: :attr:`Results.out_dir` names it).
    resume : keep and skip scenario-years already stored in ``out`` (a different configuration is refused).
    progress : a progress bar on stderr.

    Raises
    ------
    ConfigError
        A bad input, before anything is written.
    KeyboardInterrupt
        A run stopped part-way (Ctrl-C, SIGTERM): what finished is stored in ``out`` (:meth:`Results.open` reads
        it; :func:`run` with the same ``out`` goes on).
    """
    folder = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="fleetsim-"))
    plan = plan_batch(experiment, out=folder, weather=weather, seasons=seasons, resume=resume)
    if not isinstance(plan, BatchPlan):
        raise FleetsimError(f"{experiment}: a {plan.kind} experiment; fleetsim.run runs fleet experiments "
                            "(`fleetsim run FILE` runs every kind)")
    outcome = run_batch(plan, executor="local", workers=workers, progress=progress)
    if outcome.status == "interrupted":
        raise KeyboardInterrupt(f"interrupted; the finished scenario-years are stored in {outcome.out_dir} "
                                "(run again with the same out to resume)")
    return Results.open(outcome.out_dir)
