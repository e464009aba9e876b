"""Pre-checks of an experiment that need the model floor: every implement fits every vehicle (SPEC §5, §13)."""

from __future__ import annotations

from collections.abc import Sequence

from fleetsim.config.experiment import Experiment, SweepPoint
from fleetsim.exceptions import ConfigError, PhysicsError
from fleetsim.inputs.fieldwork import field_operations


def check_field_operations(exp: Experiment, points: Sequence[SweepPoint]) -> None:
    """Match every operation's implement to every system's vehicles at every sweep point (SPEC §5).

    Raises
    ------
    ConfigError
        an impossible match (a ``fixed`` width needing more than P_V), naming the system's ``power_kw`` field;
        a missing implement (from :func:`~fleetsim.inputs.fieldwork.field_operations`).
    """
    seen: set[tuple[str, float, float]] = set()
    for p in points:
        v = p.system.vehicles
        key = (p.farm.model_dump_json(), v.power_kw, v.mass_kg)
        if key in seen:
            continue
        seen.add(key)
        try:
            field_operations(p.farm, v)
        except PhysicsError as exc:
            raise ConfigError(
                exp.path, f"systems[{p.system.name}].vehicles.power_kw", v.power_kw,
                f"{exc} (farm {exp.farm_path.name}: width_rule {p.farm.width_rule!r}, implements {p.farm.implements!r})",
            ) from None
