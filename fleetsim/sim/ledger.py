"""The ledger: every state change of every vehicle, energy and service counters, and the run's invariants.

States are exclusive (SPEC §9); each change is one tidy record ``(vehicle, state, start_h)``; durations follow
from consecutive records, so each vehicle's state hours sum exactly to the simulated span by construction — and
:meth:`Ledger.check` verifies it, with the energy, charger, battery and area balances (SPEC §15).
"""

from __future__ import annotations

from dataclasses import dataclass, field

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
        self.records: list[tuple[int, int, float]] = []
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

    def set_state(self, vehicle: int, state: str | int, t_h: float) -> None:
        """The vehicle enters ``state`` (a name of :data:`STATES` or its index) at ``t_h``."""
        idx = state if state.__class__ is int else STATE_INDEX[state]
        if self.current[vehicle] != idx:
            self.current[vehicle] = idx
            last = self._last[vehicle]
            if last >= 0 and self.records[last][2] == t_h:
                # the previous state lasted no time: the new state replaces it
                self.records[last] = (vehicle, idx, t_h)
                return
            self._last[vehicle] = len(self.records)
            self.records.append((vehicle, idx, t_h))

    def move_last(self, vehicle: int, t_h: float) -> None:
        """Move the start of the vehicle's last (future) state record to ``t_h`` (a planned change came early)."""
        last = self._last[vehicle]
        v, idx, _ = self.records[last]
        self.records[last] = (v, idx, t_h)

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
        rec = np.array(self.records, dtype=float).reshape(-1, 3)
        order = np.lexsort((np.arange(len(rec)), rec[:, 0]))
        rec = rec[order]
        veh = rec[:, 0].astype(int)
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
        veh, st, start, end = self.state_table()
        out = np.zeros((self.n_vehicles, len(STATES)))
        np.add.at(out, (veh, st), end - start)
        return out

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
        firsts = {}
        for v, _s, t in self.records:
            firsts.setdefault(v, t)
        for v in range(self.n_vehicles):
            if abs(firsts.get(v, np.nan) - 0.0) > tol_h:
                raise InvariantError(f"vehicle {v}: first state starts at {firsts.get(v)} h, not at 0")
