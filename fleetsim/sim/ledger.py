"""The ledger: every state change of every vehicle, energy and service counters, and the run's invariants.

States are exclusive (SPEC §9); each change is one record ``(state, start_h)`` in its vehicle's list; durations follow
from consecutive records, so each vehicle's state hours sum exactly to the simulated span by construction — and
:meth:`Ledger.check` verifies it, with the energy, charger, battery and area balances (SPEC §15).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import chain

import numpy as np

from fleetsim.exceptions import InvariantError
from fleetsim.records import STATES, StateRecord, VehicleRecord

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

    def __init__(self, n_vehicles: int, n_service: int = 0) -> None:
        # the fleet's vehicles, then a supply's service vehicles (mobile exchange): rows n_vehicles … of every
        # table, numbered −1, −2, … in the output (:meth:`vehicle_numbers`); the run's means are over the fleet
        self.n_tractors = n_vehicles
        self.n_service = n_service
        n_vehicles += n_service
        self.n_vehicles = n_vehicles
        # each vehicle's records (state index, start_h) in booking order: the state table needs no sort by vehicle
        self.records: list[list[tuple[int, float]]] = [[] for _ in range(n_vehicles)]
        self.current: list[int] = [-1] * n_vehicles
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
        self._hours: tuple[object, np.ndarray] | None = None  # (the state table it was built from, state_hours)

    def set_state(self, vehicle: int, state: str | int, t_h: float) -> None:
        """The vehicle enters ``state`` (a name of :data:`STATES` or its index) at ``t_h``."""
        idx = state if state.__class__ is int else STATE_INDEX[state]
        current = self.current
        if current[vehicle] != idx:
            current[vehicle] = idx
            records = self.records[vehicle]
            if records and records[-1][1] == t_h:
                # the previous state lasted no time: the new state replaces it
                records[-1] = (idx, t_h)
                return
            records.append((idx, t_h))

    def plan_run(self, vehicle: int, depart_h: float, start_h: float, leave_h: float) -> int:
        """A field run: ``transport`` from ``depart_h``, ``field_work`` from ``start_h``, ``transport`` from
        ``leave_h`` (the last two planned ahead) — three :meth:`set_state` calls in one. Returns the index of the
        departure record among the vehicle's records (for :meth:`drop_planned`)."""
        current, records = self.current, self.records[vehicle]
        # (the three set_state calls, unrolled: the departure's record is the one it books or replaces)
        if current[vehicle] != TRANSPORT:
            current[vehicle] = TRANSPORT
            if records and records[-1][1] == depart_h:
                records[-1] = (TRANSPORT, depart_h)
            else:
                records.append((TRANSPORT, depart_h))
        departed = len(records) - 1
        current[vehicle] = FIELD_WORK
        if records[-1][1] == start_h:
            records[-1] = (FIELD_WORK, start_h)
        else:
            records.append((FIELD_WORK, start_h))
        current[vehicle] = TRANSPORT
        if records[-1][1] == leave_h:
            records[-1] = (TRANSPORT, leave_h)
        else:
            records.append((TRANSPORT, leave_h))
        return departed

    def move_last(self, vehicle: int, t_h: float) -> None:
        """Move the start of the vehicle's last (future) state record to ``t_h`` (a planned change came early)."""
        records = self.records[vehicle]
        records[-1] = (records[-1][0], t_h)

    def drop_planned(self, vehicle: int, keep: int) -> None:
        """Drop the vehicle's records after its record ``keep`` (planned states that will not happen: a vehicle on
        its way to a field-task that the others completed); its record ``keep`` is again its current state."""
        records = self.records[vehicle]
        del records[keep + 1:]
        self.current[vehicle] = records[keep][0]

    # ------------------------------------------------------------------ queue
    def enter_queue(self) -> None:
        self.queue_length += 1
        self.queue_length_max = max(self.queue_length_max, self.queue_length)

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
        per_vehicle = self.records
        lengths = [len(r) for r in per_vehicle]
        n = sum(lengths)
        rec = np.fromiter(chain.from_iterable(chain.from_iterable(per_vehicle)), float, count=2 * n).reshape(-1, 2)
        veh = np.repeat(np.arange(self.n_vehicles), lengths)  # by vehicle, each vehicle's records in booking order
        self._firsts = {v: r[0][1] for v, r in enumerate(per_vehicle) if r}
        start = rec[:, 1]
        end = np.empty_like(start)
        end[:-1] = start[1:]
        last = np.r_[veh[1:] != veh[:-1], True]
        end[last] = self.end_h
        # a run cut by the season end may hold a planned state change beyond it
        start = np.minimum(start, self.end_h)
        end = np.minimum(end, self.end_h)
        keep = end > start  # a state entered at the very end of the run lasted no time
        return veh[keep], rec[keep, 0].astype(int), start[keep], end[keep]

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

    def vehicle_numbers(self) -> np.ndarray:
        """The output number of each ledger row: the fleet's 0 … N_V − 1, then its service vehicles −1, −2, …"""
        return np.r_[np.arange(self.n_tractors), -1 - np.arange(self.n_service)]

    def state_columns(self) -> dict[str, np.ndarray]:
        """The ``states`` table of the run: one array per :class:`~fleetsim.records.StateRecord` field."""
        veh, st, start, end = self.state_table()
        if self.n_service:
            veh = self.vehicle_numbers()[veh]
        columns = {"vehicle": veh, "state": np.array(STATES, dtype=object)[st], "start_h": start, "end_h": end}
        StateRecord.check_columns(columns)
        return columns

    def vehicle_records(self) -> list[VehicleRecord]:
        """One :class:`~fleetsim.records.VehicleRecord` per vehicle: its state hours and its account's totals."""
        hours = self.state_hours()
        out = []
        numbers = self.vehicle_numbers().tolist()
        for v, a in enumerate(self.accounts):
            row: dict[str, object] = {"vehicle": numbers[v]}
            for i, s in enumerate(STATES):
                row[f"{s}_h"] = float(hours[v, i])
            row.update(
                runs=a.runs, charges=a.charges, swaps=a.swaps, refuels=a.refuels,
                field_area_ha=a.field_area_ha, wheel_road_kwh=a.wheel_road_kwh,
                wheel_field_kwh=sum(a.wheel_field_kwh.values()), battery_drawn_kwh=a.battery_drawn_kwh,
                diesel_l=a.fuel_drawn_l,
            )
            out.append(VehicleRecord.from_mapping(row))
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
        firsts = self._firsts  # each vehicle's first record (from the state table's build)
        for v in range(self.n_vehicles):
            if abs(firsts.get(v, np.nan) - 0.0) > tol_h:
                raise InvariantError(f"vehicle {v}: first state starts at {firsts.get(v)} h, not at 0")
