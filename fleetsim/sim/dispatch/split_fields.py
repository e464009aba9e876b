"""Split dispatch (issue 12, policy 3): the vehicles of a slot work different fields.

The slots open in the study's order and a period's calendar is the study's (:func:`open_period`), but a slot's
field-tasks are open all at once. A vehicle keeps its field-task until the task is done; then it takes:

- the nearest open field-task that no other vehicle works (by field distance, then field number);
- if every open task has a vehicle, the open task with the fewest vehicles (the nearest of those).

A slot is done when all of its field-tasks are; then the next slot opens. The authors' period-end re-entry task
(model option ``period_end_task``) is a slot of its own, after the period's last slot.

The policy needs runs that end at the task's completion (``field_runs: until_complete``). The authors'
carry-over runs hand an out vehicle to the fleet's one next task, which a split fleet does not have, so
``supports_carry_over`` is False and an experiment asking for both is refused before it runs.
"""

from __future__ import annotations

from typing import Any

import simpy

from fleetsim.sim.dispatch.base import Period, PeriodCalendar, register_dispatch
from fleetsim.sim.tasks import FieldTask


def slot_groups(period: Period) -> list[list[FieldTask]]:
    """A period's field-tasks in groups that open together: one per slot, in work order (a period-end re-entry
    task is a group of its own)."""
    groups: list[list[FieldTask]] = []
    key = None
    for task in period.tasks:
        k = (task.defn.slot, task.defn.extra)
        if k != key:
            groups.append([])
            key = k
        groups[-1].append(task)
    return groups


@register_dispatch("split_fields")
class SplitFields(PeriodCalendar):
    """Each vehicle on a field of its own within the slot, nearest unfinished first."""

    name = "split_fields"
    supports_carry_over = False

    def __init__(self, env: simpy.Environment, periods: list[Period], *, carry_over: bool = False) -> None:
        if carry_over:
            raise ValueError("dispatch split_fields needs field_runs: until_complete (it cannot carry a vehicle "
                             "over to the fleet's one next task)")
        self.env = env
        self.periods = periods
        self.open: list[FieldTask] = []  # the current slot's field-tasks
        self.assigned: dict[int, FieldTask] = {}  # vehicle → the field-task it works
        self.changed = env.event()
        self.finished = False
        self.before_start = True

    def attach(self, tractors: list[Any]) -> None:
        return None

    def next_task(self, vehicle_id: int, now_h: float) -> FieldTask | None:
        """The vehicle's field-task: the one it works until it is done, then the nearest open one nobody works
        (else the open one with the fewest vehicles); None when no task of the slot is left open."""
        mine = self.assigned.get(vehicle_id)
        if mine is not None and mine.completed_h is None and mine in self.open:
            return mine
        open_tasks = [t for t in self.open if t.completed_h is None]
        if not open_tasks:
            self.assigned.pop(vehicle_id, None)
            return None
        workers: dict[int, int] = {}
        for v, t in self.assigned.items():
            if v != vehicle_id and t.completed_h is None:
                workers[t.defn.index] = workers.get(t.defn.index, 0) + 1
        pick = min(open_tasks, key=lambda t: (workers.get(t.defn.index, 0), t.defn.distance_km, t.defn.field_n,
                                              t.defn.index))
        self.assigned[vehicle_id] = pick
        return pick

    def _work_period(self, period: Period):
        """Slot by slot, all of a slot's field-tasks open together."""
        env = self.env
        for group in slot_groups(period):
            self.open = group
            for task in group:
                task.opened_h = env.now
            self._fire()
            left = list(group)
            while left:
                yield env.any_of([t.done for t in left])
                left = [t for t in left if t.completed_h is None]
                if not group[0].defn.extra:  # (as the study's dispatch: after each of the period's own tasks)
                    period.tasks_done_h = env.now
                self._fire()  # a vehicle whose task is done takes another

    def _period_done(self) -> None:
        self.open = []
        self._fire()
