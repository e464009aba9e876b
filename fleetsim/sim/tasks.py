"""Field-tasks: one operation on one field, worked by every vehicle on it at once (SPEC §3, §7).

Progress is rate-based: the task's remaining area falls at the sum of the work rates of the vehicles on it. A vehicle
registers when it leaves the farm and says when it will arrive and leave (its run limit), so the task's rate is a
known step function of time: remaining area and completion time follow analytically, without an event at any
arrival or planned leave (area is integrated between these breakpoints only, as if each vehicle joined on
arrival). A completion timer is scheduled only when the task would be done while vehicles are on it or on their
way; a registration supersedes it (stale timers are ignored by version). At completion the vehicles still on the
task or on the road to it are interrupted: those on the field stop and drive home, those on the road arrive, find
the task done and drive home. Nothing ticks.
"""

from __future__ import annotations

import math
from bisect import insort
from dataclasses import dataclass

import simpy

from fleetsim.physics.fieldwork import FieldOperation
from fleetsim.physics.workability import Workability

#: Remaining area below this fraction of the task's area counts as done (float round-off of rate × time).
AREA_EPS_FRACTION = 1e-9

#: The registered work must come this close (a fraction of the task's area) to the area before the completion time
#: is searched for (:meth:`FieldTask.register`).
SCAN_MARGIN_FRACTION = 1e-6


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
    #: the authors' period-end re-entry task (model option ``period_end_task``), not one of the slot table's
    extra: bool = False


class FieldTask:
    """A field-task being worked in the DES."""

    __slots__ = (
        "env", "defn", "op", "workability", "remaining_ha", "rate_ha_per_h", "last_h", "workers",
        "done", "completed_h", "opened_h", "_version", "on_complete", "run_limit_h", "next_hour", "n_hours",
        "events", "_seq", "n_active", "carry_over", "carried", "_eps_ha", "full_carry_run", "registered_ha", "_scan_from_ha",
    )

    def __init__(
        self, env: simpy.Environment, defn: TaskDef, op: FieldOperation, workability: Workability,
        next_hour: list[int] | None = None,
    ) -> None:
        self.env = env
        self.defn = defn
        self.op = op
        self.workability = workability
        self.remaining_ha = defn.area_ha
        self._eps_ha = AREA_EPS_FRACTION * defn.area_ha  # remaining area that counts as done [ha]
        # the work of every run registered so far, at its planned length [ha]: the task can only be completed by
        # the runs registered when it reaches the area, so below _scan_from_ha no completion is searched for
        # (the margin, 1e-6 of the area, is far above the round-off between this sum and the integrated area)
        self.registered_ha = 0.0
        self._scan_from_ha = defn.area_ha - self._eps_ha - SCAN_MARGIN_FRACTION * defn.area_ha
        self.rate_ha_per_h = 0.0
        self.last_h = 0.0
        self.workers: dict[object, float] = {}  # process → planned leave [h], in registration order
        self.done = env.event()
        self.completed_h: float | None = None
        self.opened_h: float | None = None
        self._version = 0
        self.on_complete = None  # callable(task) set by the dispatcher
        self.run_limit_h: float | None = None  # the fleet's run limit from a full store (vehicles are identical)
        # a carry-over run from a full store: (wheel capacity [kWh], Eq. 14 run [h], area [ha]; carry_over.py)
        self.full_carry_run: tuple[float, float, float] | None = None
        # workability.next_hour as a plain list (the tractor's workability check indexes it on every departure;
        # the scenario passes one list per criterion) and its record length [h]
        self.next_hour = next_hour if next_hour is not None else workability.next_hour.tolist()
        self.n_hours = workability.n_hours
        # the workers' breakpoints not yet integrated, in time order (leaves before arrivals at one instant, then
        # registration order): (time [h], 1 arrival | 0 leave, registration number, rate [ha/h], process)
        self.events: list[tuple[float, int, int, float, object]] = []
        self._seq = 0
        self.n_active = 0  # workers on the field at last_h
        # field_runs: fixed_carry_over — at completion the workers still on the task (or on their way) are not
        # interrupted: they are kept in ``carried`` for the dispatcher to hand to the next task
        self.carry_over = False
        self.carried: list[object] = []

    def _settle(self, now: float) -> None:
        """Bring the remaining area up to the last breakpoint at or before ``now``: vehicles that arrived start
        working, those whose planned leave has passed retire. Area is integrated between breakpoints only."""
        events = self.events
        if not events or events[0][0] > now:
            return
        t = self.last_h
        remaining = self.remaining_ha
        rate = self.rate_ha_per_h
        active = self.n_active
        j = 0
        for t_ev, kind, _seq, r, process in events:
            if t_ev > now:
                break
            j += 1
            remaining -= rate * (t_ev - t)
            t = t_ev
            if kind:
                rate += r
                active += 1
            else:
                rate -= r
                active -= 1
                del self.workers[process]
                if not active:
                    rate = 0.0
        del events[:j]
        self.remaining_ha = remaining
        self.rate_ha_per_h = rate
        self.n_active = active
        self.last_h = t

    def _advance(self) -> None:
        """Bring the remaining area up to now (the season end)."""
        now = self.env._now
        self._settle(now)
        self.remaining_ha -= self.rate_ha_per_h * (now - self.last_h)
        self.last_h = now

    def register(self, rate_ha_per_h: float, start_h: float, leave_h: float, process) -> None:
        """A vehicle (its ``process``), leaving the farm now, will work the task at ``rate_ha_per_h`` from its
        arrival ``start_h`` until ``leave_h``. If the task is done earlier the vehicle is interrupted at
        completion — on the field it stops and drives back; still on the road it arrives, finds the task done
        and drives back."""
        now = self.env._now
        events = self.events
        if events and events[0][0] <= now:
            self._settle(now)
        self.workers[process] = leave_h
        seq = self._seq
        self._seq = seq + 1
        insort(events, (start_h, 1, seq, rate_ha_per_h, process))
        insort(events, (leave_h, 0, seq, rate_ha_per_h, process))
        # the completion at the planned rates supersedes any timer set before (stale timers carry an old version)
        self._version += 1
        if self.remaining_ha <= self._eps_ha:
            self._complete()
            return
        self.registered_ha += rate_ha_per_h * (leave_h - start_h)
        if self.registered_ha < self._scan_from_ha:  # the runs registered cannot complete the task
            return
        t_c = self._completion_h(events)
        if t_c != math.inf:
            # the timer carries the version it was set for (no closure per timer)
            self.env.timeout(t_c - now if t_c > now else 0.0, self._version).callbacks.append(self._timer)

    def _completion_h(self, events: list) -> float:
        """When the remaining area runs out at the planned rates (inf if the workers leave first); ``events``:
        the breakpoints ahead (:attr:`events`)."""
        t = self.last_h
        remaining = self.remaining_ha
        rate = self.rate_ha_per_h
        active = self.n_active
        eps = self._eps_ha
        for t_ev, kind, _seq, r, _process in events:
            if rate > 0 and remaining <= rate * (t_ev - t) + eps:
                return t + max(remaining, 0.0) / rate
            remaining -= rate * (t_ev - t)
            t = t_ev
            if kind:
                rate += r
                active += 1
                if remaining <= eps:  # done the moment this vehicle arrives
                    return t
            else:
                rate -= r
                active -= 1
                if not active:
                    rate = 0.0
        return math.inf

    def _timer(self, timer: simpy.Event) -> None:
        if timer._value == self._version and self.completed_h is None:
            self._complete()

    def _complete(self) -> None:
        if self.completed_h is not None:
            return
        now = self.env.now
        self.completed_h = now
        if self.carry_over:
            self.carried = [process for process, leave_h in self.workers.items() if leave_h > now]
        else:
            for process, leave_h in self.workers.items():
                if leave_h > now:
                    process.interrupt("task done")
        self.workers.clear()
        self.events.clear()
        self.n_active = 0
        self.rate_ha_per_h = 0.0
        self.remaining_ha = 0.0
        self.last_h = now
        self.done.succeed()
        if self.on_complete is not None:
            self.on_complete(self)

    def remaining_now(self) -> float:
        """The remaining area at the current time [ha] (the progress is brought up to now: :meth:`_advance`)."""
        if self.completed_h is not None:
            return 0.0
        now = self.env._now
        events = self.events
        if events and events[0][0] <= now:
            self._settle(now)
        remaining = self.remaining_ha = self.remaining_ha - self.rate_ha_per_h * (now - self.last_h)
        self.last_h = now
        return remaining if remaining >= 0.0 else 0.0  # noqa: FURB136 - max(remaining, 0.0), without the call

    def remaining_at_end(self) -> float:
        """Remaining area after bringing progress up to the current time (for the season end)."""
        if self.completed_h is None:
            self._advance()
        return max(self.remaining_ha, 0.0)
