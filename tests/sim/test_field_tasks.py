"""Field-task progress (fleetsim.sim.tasks): the completion search skipped while the registered runs cannot cover the
task's area (issue 11) finds the same completion, at the same instant, as searching at every registration."""

from __future__ import annotations

import math

import numpy as np
import simpy
from hypothesis import given, settings
from hypothesis import strategies as st

from fleetsim.physics.fieldwork import FieldOperation
from fleetsim.physics.workability import Workability
from fleetsim.sim.tasks import FieldTask, TaskDef

AREA_HA = 10.0


def _task(env: simpy.Environment, search_always: bool) -> FieldTask:
    defn = TaskDef(0, "spring", 1, 1, "wheat", "tillage", AREA_HA, 1.0)
    op = FieldOperation("tillage", 3.0, 30.0, 10.0, 40.0, 1.0)
    work = Workability(threshold_mm=1.0, mask=np.ones(10, dtype=bool), next_hour=np.arange(11))
    task = FieldTask(env, defn, op, work)
    task.carry_over = True  # runs are not recalled at completion: no process to interrupt
    if search_always:
        task._scan_from_ha = -math.inf
    return task


def _run(registrations, search_always: bool) -> tuple[float | None, float, int]:
    env = simpy.Environment()
    task = _task(env, search_always)

    def vehicle(i, depart_h, trip_h, run_h, rate):
        yield env.timeout(depart_h)
        if task.completed_h is None:
            task.register(rate, env.now + trip_h, env.now + trip_h + run_h, ("vehicle", i))

    for i, r in enumerate(registrations):
        env.process(vehicle(i, *r))
    env.run()
    return task.completed_h, task.remaining_at_end(), task._version


registration = st.tuples(st.floats(0.0, 50.0), st.floats(0.0, 2.0), st.floats(0.01, 12.0), st.floats(0.05, 3.0))


@settings(max_examples=200, deadline=None)
@given(st.lists(registration, min_size=1, max_size=12))
def test_skipping_the_search_finds_the_same_completion(registrations):
    assert _run(registrations, search_always=False) == _run(registrations, search_always=True)


def test_the_search_starts_once_the_runs_registered_could_cover_the_area():
    env = simpy.Environment()
    task = _task(env, search_always=False)
    task.register(1.0, 0.5, 4.5, "a")  # 4 ha of 10 registered: no completion can come of it
    assert task.registered_ha == 4.0 and env.peek() == math.inf
    task.register(1.0, 1.0, 7.0, "b")  # 10 ha registered: the completion timer is set
    assert task.registered_ha == 10.0 and env.peek() < math.inf
    env.run()
    assert task.completed_h is not None and task.remaining_at_end() == 0.0
