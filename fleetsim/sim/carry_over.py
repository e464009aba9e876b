"""Carry-over field runs, the authors' field server (model option ``field_runs: fixed_carry_over``; system_666,
system_3096, chart_301).

A run's length is fixed on departure and the vehicle is not recalled when the fleet completes its task: the
dispatcher hands it to the next task (:meth:`CarryOverRuns.carry_to`), on which it goes on without a road trip;
between periods its run goes on idle. The methods are those of :class:`fleetsim.sim.tractor.Tractor` for such runs,
kept apart because they are one model option's mechanism: they use the tractor's state (its store, ledger account,
trips, ``_draw``, ``_book_road``, ``_capacity_kwh``, ``_store_run_h``).
"""

from __future__ import annotations

import simpy

from fleetsim.physics.road import RoadTrip


class CarryOverRuns:
    """The carry-over runs of a :class:`~fleetsim.sim.tractor.Tractor` (a mixin: it holds no state of its own)."""

    def _carry_run(self, task, trip: RoadTrip, cap_h: float):
        """One field run under ``field_runs: fixed_carry_over`` (system_666, system_3096, chart_301) and the trip
        home (the replenishment follows in :meth:`run`).

        The run length is fixed on departure: T = min(cap, T_store × clamp(A_rem / A_store, 0.2, 1)) with the
        schedule's cap ``cap_h`` (the working hours under the 25-h counter),
        T_store the full-store run of Eq. 14 on this field, A_rem the task's remaining area now, A_store the area
        one vehicle works with a full store (E_wheel / P_field × C_o, no road energy). When the fleet completes the
        task the vehicle is not recalled: the dispatcher hands it to the next task (:meth:`carry_to`), on which it
        goes on without a road trip; between periods its run goes on idle. It drives home from the field it
        worked last.
        """
        env = self.env
        now = env._now
        op = task.op
        full_run = task.full_carry_run
        if full_run is not None and self.ageing is None and self.store == self._full:
            capacity_kwh, run_store_h, area_store_ha = full_run  # the same for every full store: kept per task
        else:
            capacity_kwh = self._capacity_kwh(task.defn.operation)
            run_store_h = self._store_run_h(task, trip, capacity_kwh)
            area_store_ha = capacity_kwh / op.field_power_kw * op.work_rate_ha_per_h
            if self.ageing is None and self.store == self._full:
                task.full_carry_run = (capacity_kwh, run_store_h, area_store_ha)
        fraction_min, fraction_max = self.run_fraction
        # clamped to [min, max] as min(max(f, min), max) would, without the calls (the DES's hottest path)
        fraction = task.remaining_now() / area_store_ha
        if fraction < fraction_min:  # noqa: PLR1730
            fraction = fraction_min
        if fraction_max < fraction:  # noqa: PLR1730
            fraction = fraction_max
        run_h = run_store_h * fraction
        if cap_h < run_h:  # noqa: PLR1730
            run_h = cap_h
        start = now + trip.time_h
        leave = start + run_h
        self.ledger.plan_run(self.id, now, start, leave)
        self._arrival, self._leave = start, leave
        self._segs = [[task, start, leave]]
        self._run_task = task
        self._carried = False
        self._budget_kwh = capacity_kwh - trip.wheel_energy_kwh  # for the field work and the trip home
        self._book_road(trip.wheel_energy_kwh)
        task.register(op.work_rate_ha_per_h, start, leave, self.process)
        # one timeout to the arrival home (the field work ends at the leave; from then on carry_to leaves the run
        # alone). carry_to moves the arrival when the run goes on with another task: it interrupts the wait when
        # the arrival comes earlier; a later one is waited for after the first timeout fires
        self._home_h = leave + trip.time_h
        while True:
            self._waiting_h = self._home_h
            try:
                yield env.timeout_at(self._waiting_h)
            except simpy.Interrupt:
                continue
            if self._home_h <= env._now:
                break
        if self._carried:
            home = self.trips[self._last_worked().defn.field_n]
            self._book_segments(self._leave)
        else:  # its one segment, on its own task (what _book_segments books)
            home = trip
            self._book_field_work(task, op.work_rate_ha_per_h, leave - start)
        self._segs = []
        self._book_road(home.wheel_energy_kwh)

    def _last_worked(self):
        """The task of the last segment with one (or the run's own task): its power and field apply to idle time."""
        for seg in reversed(self._segs):
            if seg[0] is not None:
                return seg[0]
        return self._run_task

    def carry_to(self, task, now_h: float) -> bool:
        """The fleet's current task changed while this vehicle is out (carry-over): go on with ``task`` (None: no
        task until the next one opens; the run goes on idle). Returns whether the vehicle is still out.

        The segment in progress ends now (or is dropped if the vehicle has not arrived yet). fleetsim's additions to
        the authors' field server: if the new task's power would spend the energy needed to drive home from its
        field, the run ends earlier; under a manned calendar window it also ends in time to be home from the new
        field when the window closes, and if that time has passed the vehicle goes home from the field it worked
        last instead (the vehicle is interrupted when its arrival home comes earlier).
        """
        segs = self._segs
        if not segs or self._leave <= now_h:
            return False
        self._carried = True
        if segs[-1][1] >= now_h:  # not started (still on the road, or begun this instant): it never worked it
            segs.pop()
            seg_start = max(self._arrival, now_h)
        else:
            segs[-1][2] = now_h
            seg_start = now_h
        basis = task if task is not None else self._last_worked()
        power = basis.op.field_power_kw
        used = sum((seg[0] if seg[0] is not None else self._last_worked()).op.field_power_kw * (seg[2] - seg[1])
                   for seg in segs)
        home = self.trips[basis.defn.field_n]
        left = self._budget_kwh - used - home.wheel_energy_kwh
        limit = seg_start + max(left, 0.0) / power
        if self._manned and task is not None:
            # a manned driver is home from the field it goes on to when the day's window closes; with no time
            # left for that, it goes home now from the field it worked last
            window_leave = self.window_end_h - home.time_h
            if window_leave <= seg_start:
                task = None
                if seg_start < self._leave:
                    self._leave = seg_start
                    self.ledger.move_last(self.id, self._leave)
                limit = self._leave
            elif window_leave < limit:
                limit = window_leave
        if limit < self._leave:
            self._leave = max(limit, seg_start)
            self.ledger.move_last(self.id, self._leave)
        segs.append([task, seg_start, self._leave])
        if task is not None and self._leave > seg_start:
            task.register(task.op.work_rate_ha_per_h, seg_start, self._leave, self.process)
        self._home_h = self._leave + self.trips[self._last_worked().defn.field_n].time_h
        if self._home_h < self._waiting_h:
            self.process.interrupt("the arrival home came earlier")
        return True

    def _book_segments(self, end_h: float) -> None:
        """Book the field work of the run's segments up to ``end_h`` (area and energy per task; idle segments at
        the power of the task worked last, no area)."""
        account = self.account
        ops = account.wheel_field_kwh
        for task, t0, t1 in self._segs:
            if t1 > end_h:  # noqa: PLR1730 - (no call per segment)
                t1 = end_h
            if t1 <= t0:
                continue
            basis = task if task is not None else self._last_worked()
            wheel = basis.op.field_power_kw * (t1 - t0)
            operation = basis.defn.operation
            self._draw(wheel, operation)
            ops[operation] = ops.get(operation, 0.0) + wheel
            if task is not None:
                account.field_area_ha += task.op.work_rate_ha_per_h * (t1 - t0)
        account.runs += 1
