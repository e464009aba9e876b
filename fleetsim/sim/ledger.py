"""The ledger: every state change of every vehicle, energy and service counters, and the run's invariants.

States are exclusive (SPEC §9); each change is one tidy record ``(vehicle, state, start_h)``; durations follow
from consecutive records, so each vehicle's state hours sum exactly to the simulated span by construction — and
:meth:`Ledger.check` verifies it, with the energy, charger, battery and area balances (SPEC §15).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import chain

import numpy as np

from fleetsim.exceptions import InvariantError

STATES: tuple[str, ...] = ("idle", "rest", "weather", "transport", "field_work", "charge_queue", "charge")
STATE_INDEX = {s: i for i, s in enumerate(STATES)}
IDLE, REST, WEATHER, TRANSPORT, FIELD_WORK, CHARGE_QUEUE, CHARGE = range(len(STATES))


@dataclass
class VehicleAccount:
    """Running totals of one vehicle."""

    wheel_field_kwh: dict[str, float] = field(default_factory=dict)
    wheel_road_kwh: float = 0.0
    battery_drawn_kwh: float = 0.0
    fuel_drawn_l: float = 0.0
    field_area_ha: float = 0.0
    runs: int = 0
    charges: int = 0
    swaps: int = 0
    refuels: int = 0


class Ledger:
    """State records and energy accounts of one scenario-year."""

    def __init__(self, n_vehicles: int) -> None:
        self.n_vehicles = n_vehicles
        self.records: list[tuple[int, int, float] | None] = []
        self.current: list[int] = [-1] * n_vehicles
        self._last: list[int] = [-1] * n_vehicles  # index of each vehicle's last record
        self.accounts = [VehicleAccount() for _ in range(n_vehicles)]
        # energy put back into stores
        self.grid_kwh = 0.0
        self.battery_charged_kwh = 0.0
        self.fuel_refuelled_l = 0.0
        # queueing: the wait of every replenishment, and the number of vehicles waiting
        self.queue_waits: list[float] = []
        self.queue_length = 0
        self.queue_length_max = 0
        self.end_h: float | None = None
        self._table: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        self._firsts: dict[int, float] = {}
        self._dropped = False  # some records were dropped (set to None) by drop_planned
        self._hours: tuple[object, np.ndarray] | None = None  # (the state table it was built from, state_hours)

    def set_state(self, vehicle: int, state: str | int, t_h: float) -> None:
        """The vehicle enters ``state`` (a name of :data:`STATES` or its index) at ``t_h``."""
        idx = state if state.__class__ is int else STATE_INDEX[state]
        current = self.current
        if current[vehicle] != idx:
            current[vehicle] = idx
            records = self.records
            last = self._last[vehicle]
            if last >= 0 and records[last][2] == t_h:
                # the previous state lasted no time: the new state replaces it
                records[last] = (vehicle, idx, t_h)
                return
            self._last[vehicle] = len(records)
            records.append((vehicle, idx, t_h))

    def plan_run(self, vehicle: int, depart_h: float, start_h: float, leave_h: float) -> int:
        """A field run: ``transport`` from ``depart_h``, ``field_work`` from ``start_h``, ``transport`` from
        ``leave_h`` (the last two planned ahead) — three :meth:`set_state` calls in one. Returns the index of the
        departure record (for :meth:`drop_planned`)."""
        current, records, lasts = self.current, self.records, self._last
        departed = -1
        for idx, t_h in ((TRANSPORT, depart_h), (FIELD_WORK, start_h), (TRANSPORT, leave_h)):
            if current[vehicle] != idx:
                current[vehicle] = idx
                last = lasts[vehicle]
                if last >= 0 and records[last][2] == t_h:
                    records[last] = (vehicle, idx, t_h)
                else:
                    lasts[vehicle] = len(records)
                    records.append((vehicle, idx, t_h))
            if departed < 0:
                departed = lasts[vehicle]
        return departed

    def move_last(self, vehicle: int, t_h: float) -> None:
        """Move the start of the vehicle's last (future) state record to ``t_h`` (a planned change came early)."""
        last = self._last[vehicle]
        v, idx, _ = self.records[last]
        self.records[last] = (v, idx, t_h)

    def drop_planned(self, vehicle: int, keep: int) -> None:
        """Drop the vehicle's records after index ``keep`` (planned states that will not happen: a vehicle on its
        way to a field-task that the others completed); its record ``keep`` is again its current state."""
        records = self.records
        for i in range(keep + 1, len(records)):
            r = records[i]
            if r is not None and r[0] == vehicle:
                records[i] = None
                self._dropped = True
        self._last[vehicle] = keep
        self.current[vehicle] = records[keep][1]

    # ------------------------------------------------------------------ queue
    def enter_queue(self) -> None:
        self.queue_length += 1
        if self.queue_length > self.queue_length_max:
            self.queue_length_max = self.queue_length

    def leave_queue(self) -> None:
        self.queue_length -= 1

    def record_wait(self, waited_h: float) -> None:
        """The wait of one replenishment (zero when served at once)."""
        self.queue_waits.append(waited_h)

    # ------------------------------------------------------------------ results
    def close(self, end_h: float) -> None:
        self.end_h = end_h
        self._table = None

    def state_table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(vehicle, state index, start_h, end_h) arrays of every state interval, ordered by vehicle and time."""
        assert self.end_h is not None, "close() the ledger first"
        if self._table is not None:
            return self._table
        self._table = self._build_table()
        return self._table

    def _build_table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        records = [r for r in self.records if r is not None] if self._dropped else self.records
        n = len(records)
        rec = np.fromiter(chain.from_iterable(records), float, count=3 * n).reshape(-1, 3)
        order = np.argsort(rec[:, 0], kind="stable")  # by vehicle, each vehicle's records in the order booked
        rec = rec[order]
        veh = rec[:, 0].astype(int)
        first = np.r_[True, veh[1:] != veh[:-1]] if n else np.zeros(0, dtype=bool)
        self._firsts = dict(zip(veh[first].tolist(), rec[first, 2].tolist()))
        start = rec[:, 2]
        end = np.empty_like(start)
        end[:-1] = start[1:]
        last = np.r_[veh[1:] != veh[:-1], True]
        end[last] = self.end_h
        # a run cut by the season end may hold a planned state change beyond it
        start = np.minimum(start, self.end_h)
        end = np.minimum(end, self.end_h)
        keep = end > start  # a state entered at the very end of the run lasted no time
        return veh[keep], rec[keep, 1].astype(int), start[keep], end[keep]

    def state_hours(self) -> np.ndarray:
        """Hours per vehicle (rows) and state (columns, in :data:`STATES` order)."""
        if self._hours is not None and self._hours[0] is self._table:
            return self._hours[1].copy()
        veh, st, start, end = self.state_table()
        n_states = len(STATES)
        # bincount sums each cell's intervals in table order, as np.add.at does
        out = np.bincount(veh * n_states + st, weights=end - start, minlength=self.n_vehicles * n_states)
        out = out.reshape(self.n_vehicles, n_states)
        self._hours = (self._table, out)
        return out.copy()

    # ------------------------------------------------------------------ invariants
    def check_time(self, tol_h: float = 1e-6) -> None:
        """Every vehicle's state hours sum to the simulated span, and no interval is negative."""
        assert self.end_h is not None
        veh, _st, start, end = self.state_table()
        if np.any(end - start < -tol_h):
            i = int(np.argmin(end - start))
            raise InvariantError(f"vehicle {veh[i]}: state interval of negative length {end[i] - start[i]:.6g} h at t={start[i]:.6g} h")
        hours = self.state_hours().sum(axis=1)
        for v, h in enumerate(hours):
            if abs(h - self.end_h) > tol_h:
                raise InvariantError(f"vehicle {v}: state hours sum to {h:.6f} h, the span is {self.end_h:.6f} h")
        firsts = self._firsts  # each vehicle's first record (from the state table's build)
        for v in range(self.n_vehicles):
            if abs(firsts.get(v, np.nan) - 0.0) > tol_h:
                raise InvariantError(f"vehicle {v}: first state starts at {firsts.get(v)} h, not at 0")
