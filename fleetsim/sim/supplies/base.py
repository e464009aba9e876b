"""The :class:`Supply` protocol and the queues the supplies share (SPEC §8).

A supply is the farm's energy infrastructure as the tractor process sees it: the vehicle ``yield from``s
:meth:`Supply.replenish` (it queues, then charges, swaps or refuels), or — on the DES's hot path — books its
replenishment on arrival with :meth:`Supply.book` and completes it with :meth:`Supply.finish` after one event.
The supply asks the run's :class:`~fleetsim.sim.charging.ChargingPolicy` how long a session takes.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
import simpy

from fleetsim.exceptions import InvariantError
from fleetsim.powertrain.base import Powertrain, Store
from fleetsim.sim.charging import PROPORTIONAL, ChargingPolicy
from fleetsim.sim.ledger import CHARGE, CHARGE_QUEUE, Ledger


@dataclass(frozen=True)
class SupplyContext:
    """What a supply is built from besides its spec.

    Attributes
    ----------
    env : simpy.Environment
        The run's environment (a :class:`fleetsim.sim.scenario.FleetEnv`, or a plain one in tests).
    ledger : Ledger
        The run's ledger: states, queue waits, energy and service counters.
    powertrain : Powertrain
        The fleet's powertrain (its full store is what a replenishment restores).
    n_vehicles : int
        Vehicles in the fleet.
    charging : ChargingPolicy
        How long a session takes (:meth:`ChargingPolicy.session_h`).
    grid_multiplier : float
        Grid kWh per kWh put into a battery × this [-] (the authors' energy block under ``battery_run:
        eq2_window``; 1 otherwise).
    bes_pool : str
        How a battery-exchange station's ``additional_batteries`` fill it (model option ``bes_pool``).
    """

    env: simpy.Environment
    ledger: Ledger
    powertrain: Powertrain
    n_vehicles: int
    charging: ChargingPolicy = PROPORTIONAL
    grid_multiplier: float = 1.0
    bes_pool: str = "plus_vehicles"


@runtime_checkable
class Supply(Protocol):
    """The energy supply of a farm: what the tractor process and the run's checks ask of it."""

    def replenish(self, vehicle: Any):
        """A SimPy generator: queue, then charge, swap or refuel ``vehicle`` (it leaves with a full store)."""
        ...

    def book(self, vehicle: Any) -> tuple[simpy.Event, Any] | None:
        """Book the replenishment of ``vehicle`` arriving now: the event of its end and a token for
        :meth:`finish`; None where the supply needs :meth:`replenish` instead."""
        ...

    def finish(self, vehicle: Any, token: Any) -> None:
        """Complete a replenishment booked by :meth:`book`, at its end."""
        ...

    def service_time_h(self, store: Store) -> float:
        """How long replenishing a vehicle with ``store`` would take without queueing [h] (the manned schedule)."""
        ...

    def attach(self, vehicle: Any) -> None:
        """Give a new vehicle what the supply tracks on it (a battery-exchange station: its battery)."""
        ...

    def battery_count(self, n_vehicles: int) -> int:
        """Traction batteries in the system, on the vehicles and at the supply (battery ageing counts cycles per
        battery)."""
        ...

    def close(self, end_h: float) -> None:
        """The season ends at ``end_h`` [h]: drop waits that were never completed."""
        ...

    def initial_energy(self, n_vehicles: int) -> Store:
        """The energy in the system at the start (vehicles and supply)."""
        ...

    def stored_energy(self, vehicles: Iterable[Any]) -> Store:
        """The energy in the system now (vehicles and supply)."""
        ...

    def check(self, vehicles: Iterable[Any]) -> None:
        """The supply's own invariants at the end of a run; raises :class:`InvariantError`."""
        ...

    # optional: ``foresee_starts(now_h, arrivals) -> list[float]`` — when the replenishments of vehicles arriving at
    # ``arrivals`` [(arrival [h], amount to put back)], in arrival order, would start after what is booked now (the
    # deterministic supplies: conductive, battery exchange with unlimited stations); the queue-aware charging
    # policy asks it


class FifoPool:
    """A first-come-first-served pool of identical units (chargers, pumps, full batteries).

    ``acquire()`` returns a unit at once when one is free (no SimPy event is spent), or an event that a later
    ``release`` triggers with the unit — the same FIFO discipline as ``simpy.Resource``/``simpy.Store`` with less
    overhead on the DES's hottest path.
    """

    __slots__ = ("env", "free", "waiting")

    def __init__(self, env: simpy.Environment, units: Iterable[Any]) -> None:
        self.env = env
        self.free = deque(units)
        self.waiting: deque[simpy.Event] = deque()

    def acquire(self) -> Any:
        if self.free and not self.waiting:
            return self.free.popleft()
        ev = self.env.event()
        self.waiting.append(ev)
        return ev

    def release(self, unit: Any) -> None:
        if self.waiting:
            self.waiting.popleft().succeed(unit)
        else:
            self.free.append(unit)


class ChargerBank(FifoPool):
    """N_C chargers, FIFO, with a slot table proving that no charger serves two users at once."""

    __slots__ = ("busy", "sessions")

    def __init__(self, env: simpy.Environment, n: int) -> None:
        super().__init__(env, range(n))
        self.busy = [False] * n
        self.sessions = 0

    def take(self, slot: int) -> int:
        if self.busy[slot]:
            raise InvariantError(f"charger {slot} was granted while serving another user")
        self.busy[slot] = True
        self.sessions += 1
        return slot

    def give_back(self, slot: int) -> None:
        if not self.busy[slot]:
            raise InvariantError(f"charger {slot} released while idle")
        self.busy[slot] = False
        self.release(slot)

    def check(self, what: str = "charger") -> None:
        """Every unit is either busy or free, never both or neither."""
        n_busy = sum(self.busy)
        if n_busy + len(self.free) != len(self.busy):
            raise InvariantError(f"{what} count broken: {n_busy} busy + {len(self.free)} free ≠ {len(self.busy)}")


class ScheduledBank:
    """N_C identical units (chargers, pumps) served first come first served, the service time known on arrival.

    With no pre-emption a FIFO queue of known service times is deterministic: each arrival takes the unit that is
    free earliest, and its start is known at once — the same schedule as :class:`ChargerBank` with a queue of
    events, at one SimPy event per session (its end). ``free_at`` is the slot table: a unit's next session never
    starts before its last one ends.
    """

    __slots__ = ("free_at", "sessions", "pending", "log")

    def __init__(self, n: int) -> None:
        self.free_at = [-math.inf] * n  # when each unit is next free [h]
        self.sessions = 0
        self.pending: deque[float] = deque()  # starts still in the future at the last arrival (the queue) [h]
        self.log: list[tuple[int, float, float]] = []  # (unit, start, end) of every session, for check()

    def assign(self, now_h: float, hours: float, ledger: Ledger | None) -> float:
        """Book a session of ``hours`` for a user arriving at ``now_h``; its wait and the queue length go to the
        ledger (none for a battery of a battery-exchange station). Returns the session's start [h]."""
        free_at = self.free_at
        if len(free_at) == 1:
            unit = 0
            start_h = free_at[0]
        else:
            start_h = min(free_at)
            unit = free_at.index(start_h)
        if start_h <= now_h:
            start_h = now_h
        end_h = start_h + hours
        free_at[unit] = end_h
        self.sessions += 1
        self.log.append((unit, start_h, end_h))
        if ledger is None:
            return start_h
        ledger.queue_waits.append(start_h - now_h)
        pending = self.pending
        while pending and pending[0] <= now_h:
            pending.popleft()
        if start_h > now_h:
            pending.append(start_h)
            if len(pending) > ledger.queue_length_max:
                ledger.queue_length_max = len(pending)
        return start_h

    def close(self, end_h: float, ledger: Ledger) -> None:
        """The season ends at ``end_h``: a wait whose session would start later was never completed; it is not
        booked (the queue's starts are in arrival order, so they are the last waits booked)."""
        late = sum(1 for t in self.pending if t > end_h)
        if late:
            del ledger.queue_waits[-late:]

    def check(self, what: str = "charger") -> None:
        """No unit ever serves two users at once: each unit's sessions, in booking order, never overlap."""
        if len(self.log) != self.sessions:
            raise InvariantError(f"{what} table broken: {len(self.log)} sessions logged, {self.sessions} counted")
        if not self.log:
            return
        log = np.array(self.log)
        by_unit = np.argsort(log[:, 0], kind="stable")  # each unit's sessions together, in booking order
        unit, start, end = log[by_unit].T
        last_end = np.r_[-np.inf, end[:-1]]
        last_end[np.r_[True, unit[1:] != unit[:-1]]] = -np.inf  # a unit's first session follows no other
        bad = np.flatnonzero((start < last_end - 1e-12) | (end < start))
        if bad.size:
            i = by_unit[bad].min()  # the first broken session in booking order
            j = int(np.flatnonzero(by_unit == i)[0])
            raise InvariantError(f"{what} {int(unit[j])} serves two users: a session {start[j]:.6g}–{end[j]:.6g} h "
                                 f"starts before its previous one ends at {last_end[j]:.6g} h")


def timeout_at_of(env: simpy.Environment):
    """``env.timeout_at`` (a timeout at an absolute time, :class:`fleetsim.sim.scenario.FleetEnv`), or its
    equivalent on a plain environment."""
    return getattr(env, "timeout_at", None) or (lambda at_h, value=None: env.timeout(at_h - env.now, value))


class SupplyBase:
    """What the supplies share: their context, the defaults of the :class:`Supply` protocol and the queue
    bookkeeping (the vehicle is in ``charge_queue`` only while it really waits)."""

    env: simpy.Environment
    ledger: Ledger

    def __init__(self, spec: Any, ctx: SupplyContext) -> None:
        self.env = ctx.env
        self.spec = spec
        self.ledger = ctx.ledger
        self.charging = ctx.charging
        self.full = ctx.powertrain.full_store()
        self._at = timeout_at_of(ctx.env)

    @classmethod
    def from_spec(cls, spec: Any, ctx: SupplyContext) -> SupplyBase:
        """The supply of ``spec`` in ``ctx`` (what :func:`fleetsim.sim.supplies.make_supply` calls)."""
        return cls(spec, ctx)

    # the protocol's defaults: no booking on arrival (the tractor goes through replenish)
    def book(self, vehicle: Any) -> tuple[simpy.Event, Any] | None:
        return None

    def finish(self, vehicle: Any, token: Any) -> None:
        raise NotImplementedError(f"{type(self).__name__} books no replenishment: its book() returns None")

    def attach(self, vehicle: Any) -> None:
        return None

    def battery_count(self, n_vehicles: int) -> int:
        return n_vehicles

    def close(self, end_h: float) -> None:
        return None

    # queue bookkeeping
    def _wait(self, vehicle: Any, got: Any):
        """``got`` is a unit (free at once) or an event to wait for; returns the unit."""
        if not isinstance(got, simpy.Event):
            return got
        self.ledger.set_state(vehicle.id, CHARGE_QUEUE, self.env.now)
        self.ledger.enter_queue()
        unit = yield got
        self.ledger.leave_queue()
        return unit

    def _book(self, vehicle: Any, bank: ScheduledBank, hours: float) -> simpy.Event:
        """Book a session of ``hours`` on ``bank`` for a vehicle arriving now: its queue and service states go to
        the ledger at their known times; returns the event of the session's end."""
        ledger = self.ledger
        now_h = self.env._now
        start_h = bank.assign(now_h, hours, ledger)
        if start_h > now_h:
            ledger.set_state(vehicle.id, CHARGE_QUEUE, now_h)
        ledger.set_state(vehicle.id, CHARGE, start_h)
        return self._at(start_h + hours)

    def _serve(self, vehicle: Any, bank: ChargerBank, hours: float):
        """Queue for a unit of ``bank`` (the wait is booked), hold it ``hours`` in state ``charge``, give it back."""
        env, ledger = self.env, self.ledger
        arrived_h = env._now
        if bank.free and not bank.waiting:  # (FifoPool.acquire, inlined: this is the DES's hottest path)
            got = bank.free.popleft()
        else:
            got = env.event()
            bank.waiting.append(got)
            ledger.set_state(vehicle.id, CHARGE_QUEUE, arrived_h)
            ledger.enter_queue()
            got = yield got
            ledger.leave_queue()
        slot = bank.take(got)
        now_h = env._now
        ledger.queue_waits.append(now_h - arrived_h)
        ledger.set_state(vehicle.id, CHARGE, now_h)
        yield env.timeout(hours)
        bank.give_back(slot)
