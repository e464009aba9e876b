"""Field-tasks: one operation on one field, worked by every vehicle on it at once (SPEC §3, §7).

Progress is rate-based: the task's remaining area falls at the sum of the work rates of the vehicles on it. A vehicle
joins when it arrives and says when it will leave (its run limit), so the task's rate is a known step function of
time: remaining area and completion time follow analytically, without an event at each planned leave. A
completion timer is scheduled only when the task would be done while vehicles are still on it; a join supersedes
it (stale timers are ignored by version). At completion the vehicles still on the task are interrupted: they stop
and drive home. Nothing ticks.
"""

from __future__ import annotations

import math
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
        "done", "completed_h", "opened_h", "_version", "on_complete", "run_limit_h",
    )

    def __init__(self, env: simpy.Environment, defn: TaskDef, op: FieldOperation, workability: Workability) -> None:
        self.env = env
        self.defn = defn
        self.op = op
        self.workability = workability
        self.remaining_ha = defn.area_ha
        self.rate_ha_per_h = 0.0
        self.last_h = 0.0
        self.workers: dict[object, tuple[float, float]] = {}  # process → (rate [ha/h], planned leave [h])
        self.done = env.event()
        self.completed_h: float | None = None
        self.opened_h: float | None = None
        self._version = 0
        self.on_complete = None  # callable(task) set by the dispatcher
        self.run_limit_h: float | None = None  # the fleet's run limit from a full store (vehicles are identical)

    def _advance(self) -> None:
        """Bring the remaining area up to now, retiring the workers whose planned leave has passed."""
        now = self.env.now
        t = self.last_h
        if self.workers:
            for process, (rate, leave_h) in sorted(self.workers.items(), key=lambda kv: kv[1][1]):
                if leave_h > now:
                    break
                self.remaining_ha -= self.rate_ha_per_h * (leave_h - t)
                self.rate_ha_per_h -= rate
                t = leave_h
                del self.workers[process]
            if not self.workers:
                self.rate_ha_per_h = 0.0
        self.remaining_ha -= self.rate_ha_per_h * (now - t)
        self.last_h = now

    def join(self, rate_ha_per_h: float, leave_h: float, process) -> float:
        """A vehicle (its ``process``) works the task at ``rate_ha_per_h`` from now until ``leave_h``.

        Returns the time the vehicle will actually stop: ``leave_h``, unless the task is done earlier (then the
        vehicle is interrupted at completion).
        """
        self._advance()
        self.workers[process] = (rate_ha_per_h, leave_h)
        self.rate_ha_per_h += rate_ha_per_h
        self._reschedule()
        return leave_h

    def _completion_h(self) -> float:
        """When the remaining area runs out at the planned rates (inf if the workers leave first)."""
        t = self.env.now
        remaining = self.remaining_ha
        rate = self.rate_ha_per_h
        eps = AREA_EPS_FRACTION * self.defn.area_ha
        for r, leave_h in sorted(self.workers.values(), key=lambda v: v[1]):
            if rate > 0 and remaining <= rate * (leave_h - t) + eps:
                return t + max(remaining, 0.0) / rate
            remaining -= rate * (leave_h - t)
            rate -= r
            t = leave_h
        return math.inf

    def _reschedule(self) -> None:
        self._version += 1
        if self.remaining_ha <= AREA_EPS_FRACTION * self.defn.area_ha:
            self._complete()
            return
        t_c = self._completion_h()
        if math.isfinite(t_c):
            timer = self.env.timeout(t_c - self.env.now)
            version = self._version
            timer.callbacks.append(lambda _ev: self._timer(version))

    def _timer(self, version: int) -> None:
        if version == self._version and self.completed_h is None:
            self._complete()

    def _complete(self) -> None:
        if self.completed_h is not None:
            return
        now = self.env.now
        self.completed_h = now
        for process, (_rate, leave_h) in self.workers.items():
            if leave_h > now:
                process.interrupt("task done")
        self.workers.clear()
        self.rate_ha_per_h = 0.0
        self.remaining_ha = 0.0
        self.last_h = now
        self.done.succeed()
        if self.on_complete is not None:
            self.on_complete(self)

    def remaining_at_end(self) -> float:
        """Remaining area after bringing progress up to the current time (for the season end)."""
        if self.completed_h is None:
            self._advance()
        return max(self.remaining_ha, 0.0)
