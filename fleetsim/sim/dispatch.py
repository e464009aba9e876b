"""Dispatch policies: which field-task a vehicle works next (SPEC §3).

A policy satisfies :class:`Dispatch` and is registered under the ``SystemSpec.dispatch`` kind it implements
(:data:`DISPATCH_POLICIES`, :func:`register_dispatch`); the scenario builds it with :func:`make_dispatch` and the
tractor only asks it :meth:`Dispatch.next_task` and waits on :attr:`Dispatch.changed`. The study's policy,
:class:`SlotThenField`: slot by slot; within a slot, fields in order n; every vehicle of the system works the
current field-task together. Periods open at their date, or when the previous period's last task is done,
whichever is later; the first period may open at the first hour workable for its first task.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import simpy

from fleetsim.registry import Registry
from fleetsim.sim.tasks import FieldTask


@runtime_checkable
class Dispatch(Protocol):
    """Which field-task a vehicle works next, and the period calendar that opens the tasks."""

    #: an event that fires whenever :meth:`next_task`'s answer may have changed (replaced after each firing)
    changed: simpy.Event
    #: True once every period is done: no task will open again
    finished: bool
    #: True until the first period opens: a vehicle's wait is then for workable soil (counted in T_D)
    before_start: bool

    def start(self) -> simpy.Process:
        """Start the calendar process."""
        ...

    def next_task(self, vehicle_id: int, now_h: float) -> FieldTask | None:
        """The field-task vehicle ``vehicle_id`` should work from ``now_h`` [h], or None (nothing open now)."""
        ...

    def attach(self, tractors: list[Any]) -> None:
        """The fleet's tractors, once built (a policy that hands running vehicles over needs them)."""
        ...


@dataclass
class Period:
    """A working period and its field-tasks, in work order."""

    name: str
    opens_h: float | None  # None: at the first hour workable for its first task
    tasks: list[FieldTask]
    opened_h: float | None = None
    done_h: float | None = None
    first_workable_h: float | None = field(default=None)
    #: completion of the period's own field-tasks, before a period-end re-entry task (``period_end_task``)
    tasks_done_h: float | None = None


#: Builds a dispatch policy from the env, the periods and whether runs carry over (``field_runs``).
DispatchFactory = Callable[..., Dispatch]

#: Dispatch policies by the ``SystemSpec.dispatch`` kind.
DISPATCH_POLICIES: Registry[DispatchFactory] = Registry("SystemSpec", "dispatch")


def register_dispatch(kind: str) -> Callable[[type], type]:
    """Class decorator: register a dispatch policy (``cls(env, periods, *, carry_over)``) under ``kind``; a kind
    already registered raises ValueError (a plug-in never silently replaces a built-in)."""
    return DISPATCH_POLICIES.register(kind)


def make_dispatch(kind: str, env: simpy.Environment, periods: list[Period], *, carry_over: bool = False) -> Dispatch:
    """The dispatch policy registered under ``kind`` (``SystemSpec.dispatch``).

    Raises
    ------
    ConfigError
        If no policy is registered for the kind (the message lists the known kinds).
    """
    return DISPATCH_POLICIES.lookup(kind)(env, periods, carry_over=carry_over)


@register_dispatch("slot_then_field")
class SlotThenField:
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

    def start(self) -> simpy.Process:
        return self.env.process(self._calendar())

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
        changed, self.changed = self.changed, self.env.event()
        changed.succeed()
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

    def _calendar(self):
        env = self.env
        for period in self.periods:
            if not period.tasks:
                continue
            if period.opens_h is None:
                first = period.tasks[0].workability.next_workable_time_h(env.now)
                period.first_workable_h = first
                open_h = first
            else:
                open_h = max(period.opens_h, env.now)
            if math.isinf(open_h):
                return  # never workable within the weather record: the rest stays unfinished
            if open_h > env.now:
                yield env.timeout(open_h - env.now)
            period.opened_h = env.now
            self.before_start = False
            for task in period.tasks:
                self._set_current(task)
                yield task.done
                if not task.defn.extra:
                    period.tasks_done_h = env.now
                if self.carry_over:
                    self.carried.extend(task.carried)
            period.done_h = env.now
            self._set_current(None)
        self.finished = True
        changed, self.changed = self.changed, env.event()
        changed.succeed()
