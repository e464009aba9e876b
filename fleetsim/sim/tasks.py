"""Field-tasks: one operation on one field, worked by every vehicle on it at once (SPEC §3, §7).

Progress is rate-based: the task's remaining area falls at the sum of the work rates of the vehicles on it. When a
vehicle joins or leaves, the remaining area is brought up to date and the completion time is recomputed. Each
worker tells when it will leave (its run limit), so a completion timer is only scheduled when the task would be
done before the earliest planned leave — otherwise that leave recomputes it anyway; a superseded timer is ignored
(its version is stale). At completion the vehicles still on the task are interrupted: they stop and go home.
Nothing ticks.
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
        self.workers: dict[object, float] = {}  # process → planned leave time [h]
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

    def join(self, rate_ha_per_h: float, leave_h: float, process) -> None:
        """A vehicle (its ``process``) starts working the task at ``rate_ha_per_h`` until ``leave_h`` at the latest."""
        self._advance()
        self.workers[process] = leave_h
        self.rate_ha_per_h += rate_ha_per_h
        self._reschedule()

    def leave(self, rate_ha_per_h: float, process) -> None:
        """A vehicle stops working the task (its run limit, or the task is done)."""
        del self.workers[process]
        if self.completed_h is not None:
            return
        self._advance()
        self.rate_ha_per_h -= rate_ha_per_h
        if not self.workers:
            self.rate_ha_per_h = 0.0
        self._reschedule()

    def _reschedule(self) -> None:
        self._version += 1
        if self.remaining_ha <= AREA_EPS_FRACTION * self.defn.area_ha:
            self._complete()
            return
        if self.rate_ha_per_h > 0:
            delay = self.remaining_ha / self.rate_ha_per_h
            if self.env.now + delay >= min(self.workers.values()):
                return  # a worker leaves first and reschedules then
            timer = self.env.timeout(delay)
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
        active = self.env.active_process
        for process in self.workers:
            if process is not active:
                process.interrupt("task done")
        if self.on_complete is not None:
            self.on_complete(self)

    def remaining_at_end(self) -> float:
        """Remaining area after bringing progress up to the current time (for the season end)."""
        if self.completed_h is None:
            self._advance()
        return max(self.remaining_ha, 0.0)
