"""Field-tasks: one operation on one field, worked by every vehicle on it at once (SPEC §3, §7).

Progress is rate-based: the task's remaining area falls at the sum of the work rates of the vehicles on it. When a
vehicle joins or leaves, the remaining area is brought up to date and the completion time is recomputed; a
superseded completion timer is ignored (its version is stale), so nothing ticks.
"""

from __future__ import annotations

from dataclasses import dataclass

import simpy

from fleetsim.physics.fieldwork import FieldOperation
from fleetsim.physics.workability import Workability

#: Remaining area below this fraction of the task's area counts as done (float round-off of rate × time).
AREA_EPS_FRACTION = 1e-9


@dataclass(frozen=True)
class TaskDef:
    """The static description of a field-task."""

    index: int
    period: str
    slot: int
    field_n: int
    crop: str
    operation: str
    area_ha: float
    distance_km: float


class FieldTask:
    """A field-task being worked in the DES."""

    __slots__ = (
        "env", "defn", "op", "workability", "remaining_ha", "rate_ha_per_h", "last_h", "workers",
        "done", "completed_h", "opened_h", "_version", "on_complete",
    )

    def __init__(self, env: simpy.Environment, defn: TaskDef, op: FieldOperation, workability: Workability) -> None:
        self.env = env
        self.defn = defn
        self.op = op
        self.workability = workability
        self.remaining_ha = defn.area_ha
        self.rate_ha_per_h = 0.0
        self.last_h = 0.0
        self.workers = 0
        self.done = env.event()
        self.completed_h: float | None = None
        self.opened_h: float | None = None
        self._version = 0
        self.on_complete = None  # callable(task) set by the dispatcher

    def _advance(self) -> None:
        now = self.env.now
        if self.rate_ha_per_h:
            self.remaining_ha -= self.rate_ha_per_h * (now - self.last_h)
        self.last_h = now

    def join(self, rate_ha_per_h: float) -> None:
        """A vehicle starts working the task at ``rate_ha_per_h``."""
        self._advance()
        self.workers += 1
        self.rate_ha_per_h += rate_ha_per_h
        self._reschedule()

    def leave(self, rate_ha_per_h: float) -> None:
        """A vehicle stops working the task (energy limit, end of its window, or the task is done)."""
        if self.completed_h is not None:
            self.workers -= 1
            return
        self._advance()
        self.workers -= 1
        self.rate_ha_per_h -= rate_ha_per_h
        if self.workers == 0:
            self.rate_ha_per_h = 0.0
        self._reschedule()

    def _reschedule(self) -> None:
        self._version += 1
        if self.remaining_ha <= AREA_EPS_FRACTION * self.defn.area_ha:
            self._complete()
            return
        if self.rate_ha_per_h > 0:
            timer = self.env.timeout(self.remaining_ha / self.rate_ha_per_h)
            version = self._version
            timer.callbacks.append(lambda _ev: self._timer(version))

    def _timer(self, version: int) -> None:
        if version == self._version and self.completed_h is None:
            self._complete()

    def _complete(self) -> None:
        if self.completed_h is not None:
            return
        self.remaining_ha = 0.0
        self.last_h = self.env.now
        self.completed_h = self.env.now
        self.done.succeed()
        if self.on_complete is not None:
            self.on_complete(self)

    def remaining_at_end(self) -> float:
        """Remaining area after bringing progress up to the current time (for the season end)."""
        if self.completed_h is None:
            self._advance()
        return max(self.remaining_ha, 0.0)
