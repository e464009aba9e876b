"""The study's dispatch (SPEC §3): slot by slot; within a slot, fields in order n; every vehicle of the system works
the current field-task together."""

from __future__ import annotations

from typing import Any

import simpy

from fleetsim.sim.dispatch.base import Period, PeriodCalendar, register_dispatch
from fleetsim.sim.tasks import FieldTask


@register_dispatch("slot_then_field")
class SlotThenField(PeriodCalendar):
    """The study's dispatch: one current field-task for the whole fleet (SPEC §3)."""

    name = "slot_then_field"

    def __init__(self, env: simpy.Environment, periods: list[Period], *, carry_over: bool = False) -> None:
        self.env = env
        self.periods = periods
        self.current: FieldTask | None = None
        self.changed = env.event()
        self.finished = False
        #: True until the first period opens: the vehicles' wait is then for workable soil (counted in T_D)
        self.before_start = True
        # field_runs: fixed_carry_over (the authors' field chart, chart_301): vehicles still out when a task is
        # done go on with the next one; between periods they wait (their run is lost) in ``carried``
        self.carry_over = carry_over
        self.carried: list[object] = []
        self.tractors: dict[object, object] = {}  # process → Tractor (carry-over only; :meth:`attach`)
        if carry_over:
            for p in periods:
                for t in p.tasks:
                    t.carry_over = True

    def next_task(self, vehicle_id: int, now_h: float) -> FieldTask | None:
        """Every vehicle works the fleet's current field-task."""
        return self.current

    def attach(self, tractors: list[Any]) -> None:
        if self.carry_over:
            self.tractors = {tractor.process: tractor for tractor in tractors}

    def _set_current(self, task: FieldTask | None) -> None:
        self.current = task
        if task is not None:
            task.opened_h = self.env.now
        self._fire()
        if self.carry_over and self.carried:
            self._hand_over(task)

    def _hand_over(self, task: FieldTask | None) -> None:
        """Carry-over: the vehicles still out go on with ``task`` (None: no task, their run goes on idle)."""
        now = self.env.now
        keep = []
        for process in self.carried:
            tractor = self.tractors[process]
            if tractor.carry_to(task, now) and task is None:
                keep.append(process)
        self.carried = keep

    def _work_period(self, period: Period):
        """One field-task after the other, the whole fleet on each."""
        for task in period.tasks:
            self._set_current(task)
            yield task.done
            if not task.defn.extra:
                period.tasks_done_h = self.env.now
            if self.carry_over:
                self.carried.extend(task.carried)

    def _period_done(self) -> None:
        self._set_current(None)
