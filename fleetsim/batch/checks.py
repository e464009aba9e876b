"""Pre-checks of a fleet experiment before anything runs or is written (SPEC §5, §13).

Every sweep point must have implements that fit its vehicles (:func:`fleetsim.inputs.checks.check_field_operations`),
a dispatch policy that fits its field runs (:func:`check_dispatch`) and a store that allows at least one field run
of every task (:func:`fleetsim.sim.scenario.unreachable_task`): all fail in every season, so a batch rejects them at
planning with a ConfigError naming the field.
"""

from __future__ import annotations

from collections.abc import Sequence

from fleetsim.config.experiment import Experiment, SweepPoint
from fleetsim.exceptions import ConfigError
from fleetsim.inputs.checks import check_field_operations
from fleetsim.sim.charging import charging_supports_carry_over
from fleetsim.sim.dispatch import supports_carry_over
from fleetsim.sim.supplies import supply_supports_carry_over
from fleetsim.sim.scenario import unreachable_task


def check_experiment(exp: Experiment, points: Sequence[SweepPoint]) -> None:
    """Reject an experiment whose sweep points cannot run (:class:`ConfigError` naming the system's field).

    Parameters
    ----------
    exp : the loaded experiment (:func:`fleetsim.config.experiment.load_experiment`).
    points : its sweep points (:func:`fleetsim.config.experiment.expand_points`).
    """
    check_field_operations(exp, points)
    check_dispatch(exp, points)
    check_stores(exp, points)


def check_dispatch(exp: Experiment, points: Sequence[SweepPoint]) -> None:
    """A dispatch or charging policy that cannot run the authors' carry-over field runs (``field_runs:
    fixed_carry_over``, the ``lagnelov2020`` profile's) is refused with them."""
    for p in points:
        if p.model.field_runs == "fixed_carry_over" and not supports_carry_over(p.system.dispatch):
            raise ConfigError(
                exp.path, f"systems[{p.system.name}].dispatch", p.system.dispatch,
                "this dispatch policy needs runs that end when their task is done: set model_options: "
                "{field_runs: until_complete} (or model_profile: physical); the model profile "
                f"{exp.spec.model_profile!r} carries runs over to the fleet's one next task",
            )
        if p.model.field_runs == "fixed_carry_over" and not supply_supports_carry_over(p.system.energy_supply):
            raise ConfigError(
                exp.path, f"systems[{p.system.name}].energy_supply.kind", p.system.energy_supply.kind,
                "this supply stops each run where its battery ends and needs runs that end when their task is "
                "done: set model_options: {field_runs: until_complete} (or model_profile: physical); the model "
                f"profile {exp.spec.model_profile!r} carries runs over to the fleet's one next task",
            )
        if p.model.field_runs == "fixed_carry_over" and not charging_supports_carry_over(p.system, p.model):
            raise ConfigError(
                exp.path, f"systems[{p.system.name}].charging.kind", p.system.charging.kind,
                "this charging policy plans each run on departure and needs runs that end when their task is done: "
                "set model_options: {field_runs: until_complete} (or model_profile: physical); the model profile "
                f"{exp.spec.model_profile!r} carries runs over to the fleet's one next task",
            )


def check_stores(exp: Experiment, points: Sequence[SweepPoint]) -> None:
    """A store too small for one field run fails in every season: reject the point now (L2020 Eq. 14)."""
    checked: set[tuple[str, str, str]] = set()
    for p in points:
        key = (p.farm.model_dump_json(), p.system.vehicles.model_dump_json(), p.model.model_dump_json())
        if key in checked:
            continue
        checked.add(key)
        problem = unreachable_task(p.farm, p.system, p.model)
        if problem is not None:
            v = p.system.vehicles
            store, value = (("battery.rated_kwh", v.battery.rated_kwh) if v.battery is not None
                            else ("diesel.tank_l", v.diesel.tank_l if v.diesel is not None else None))
            where = "" if not p.values else " at the sweep point " + ", ".join(f"{k} = {val}" for k, val in p.values)
            raise ConfigError(exp.path, f"systems[{p.system.name}].vehicles.{store}", value, problem + where)
