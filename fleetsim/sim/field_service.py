"""Field runs under a supply that serves the tractor in the field (mobile battery exchange, issue 12 policy 4).

A run keeps only the energy of the trip home (from the farm it also needs the trip out): (E_wheel,now −
k E_road(n)) / P_field with k = 2 from the farm, 1 at the field (L2020 Eq. 14 with the trips the run makes). At
its end the tractor stays at the field and its battery is swapped there (:meth:`Supply.replenish`); it goes on
with the same field-task without a road trip, and drives home when it cannot: its task is done or on another
field, the soil is not workable, the schedule's gate is closed, or no work is left. The methods are those of
:class:`fleetsim.sim.tractor.Tractor` (a mixin, like :mod:`fleetsim.sim.carry_over`); they use its state
(and its ``_check_stranded``).
"""

from __future__ import annotations

import simpy

from fleetsim.physics.road import RoadTrip
from fleetsim.sim.ledger import FIELD_WORK, TRANSPORT


class FieldServiceRuns:
    """The in-field runs of a :class:`~fleetsim.sim.tractor.Tractor` (a mixin: it holds no state of its own)."""

    def _stays_at_field(self, task) -> bool:
        """Whether the tractor, at a field after a swap, goes on there with ``task`` now (else it drives home)."""
        if task is None or task.completed_h is not None or task.defn.field_n != self.at_field:
            return False
        now = self.env._now
        if self._counter and self.schedule.closed_until(now) is not None:
            return False
        return self._next_workable_h(task, now) == now

    def _drive_home(self):
        """From the field it stands on to the farm: ``transport``, the trip's energy drawn on arrival."""
        env = self.env
        trip = self.trips[self.at_field]
        self.ledger.set_state(self.id, TRANSPORT, env._now)
        yield env.timeout(trip.time_h)
        self.at_field = None
        self._book_road(trip.wheel_energy_kwh)
        self._check_stranded()

    def _service_run(self, task, trip: RoadTrip, cap_h: float):
        """One field run that ends at the field when the battery is spent (but for the trip home), with the
        supply told when (:meth:`MobileExchange.announce`); or, when the fleet completes the task first, home."""
        env, ledger, vid = self.env, self.ledger, self.id
        now = env._now
        here = self.at_field == task.defn.field_n
        trips_kwh = trip.wheel_energy_kwh * (1.0 if here else 2.0)
        power_kw = task.op.field_power_kw
        run_h = (self._capacity_kwh(task.defn.operation) - trips_kwh) / power_kw
        if run_h <= 0.0:
            self._unreachable(task, trip, self._capacity_kwh(task.defn.operation))
        run_h = min(run_h, cap_h)
        out_h = 0.0 if here else trip.time_h
        start = now + out_h
        leave = start + run_h
        records = ledger.records[vid]
        if not here:
            ledger.set_state(vid, TRANSPORT, now)
        departed = len(records) - 1
        ledger.set_state(vid, FIELD_WORK, start)
        rate = task.op.work_rate_ha_per_h
        task.register(rate, start, leave, self.process)
        request = self.supply.announce(self, task.defn.field_n, trip.distance_km, leave)
        self._run = (task, start, rate, run_h)
        try:
            yield env.timeout_at(leave)
        except simpy.Interrupt:  # the fleet completed the field-task: home
            self.supply.cancel(request)
            now = env._now
            self._run = None
            if now < start:  # still on the road out: it arrives, finds the task done and turns back
                ledger.drop_planned(vid, departed)
                yield env.timeout_at(start + trip.time_h)
                self.at_field = None
                self._book_road(2.0 * trip.wheel_energy_kwh)
            else:
                ledger.set_state(vid, TRANSPORT, now)
                self._book_field_work(task, rate, now - start)
                yield env.timeout(trip.time_h)
                self.at_field = None
                self._book_road(trips_kwh)
            self._check_stranded()
            return
        self._run = None
        self._book_field_work(task, rate, run_h)
        if not here:
            self._book_road(trip.wheel_energy_kwh)
        self.at_field = task.defn.field_n
        self.field_request = request
        self._check_stranded()
