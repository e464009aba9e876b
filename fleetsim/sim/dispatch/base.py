"""The :class:`Dispatch` protocol, its registry and what the policies share (SPEC §3).

A policy satisfies :class:`Dispatch` and is registered under the ``SystemSpec.dispatch`` kind it implements
(:data:`DISPATCH_POLICIES`, :func:`register_dispatch`); the scenario builds it with :func:`make_dispatch` and the
tractor only asks it :meth:`Dispatch.next_task` and waits on :attr:`Dispatch.changed`. Periods open at their
date, or when the previous period's last task is done, whichever is later; the first period may open at the first
hour workable for its first task (:func:`open_period`, shared by the policies).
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


def supports_carry_over(kind: str) -> bool:
    """Whether the policy registered under ``kind`` can run the authors' carry-over field runs (model option
    ``field_runs: fixed_carry_over``); a policy says so with a class attribute ``supports_carry_over`` (default
    True)."""
    return bool(getattr(DISPATCH_POLICIES.lookup(kind), "supports_carry_over", True))


def open_period(env: simpy.Environment, period: Period):
    """A generator for a calendar process: wait until ``period`` opens (its date, or the first hour workable for
    its first task, and not before now) and set its ``opened_h``; returns False (at once) when it never opens
    within the weather record."""
    if period.opens_h is None:
        first = period.tasks[0].workability.next_workable_time_h(env.now)
        period.first_workable_h = first
        open_h = first
    else:
        open_h = max(period.opens_h, env.now)
    if math.isinf(open_h):
        return False
    if open_h > env.now:
        yield env.timeout(open_h - env.now)
    period.opened_h = env.now
    return True




class PeriodCalendar:
    """The calendar process the policies share: period by period, wait for it to open (:func:`open_period`),
    work it (the policy's ``_work_period(period)`` generator), close it (its ``_period_done()``); when every period
    is done, ``finished`` and one last ``changed``. The policy holds ``env``, ``periods``, ``changed``,
    ``before_start`` and ``finished``."""

    env: simpy.Environment
    periods: list[Period]
    changed: simpy.Event
    before_start: bool
    finished: bool

    def start(self) -> simpy.Process:
        return self.env.process(self._calendar())

    def _fire(self) -> None:
        """Fire ``changed`` (and replace it for the next change)."""
        changed, self.changed = self.changed, self.env.event()
        changed.succeed()

    def _calendar(self):
        env = self.env
        for period in self.periods:
            if not period.tasks:
                continue
            if not (yield from open_period(env, period)):
                return  # never workable within the weather record: the rest stays unfinished
            self.before_start = False
            yield from self._work_period(period)
            period.done_h = env.now
            self._period_done()
        self.finished = True
        self._fire()

    def _work_period(self, period: Period):  # pragma: no cover - every policy has its own
        raise NotImplementedError
        yield

    def _period_done(self) -> None:  # pragma: no cover - every policy has its own
        raise NotImplementedError
