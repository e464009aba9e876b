"""The charger queue against queueing theory: Erlang C for an M/M/c queue (statistical, seeded)."""

from __future__ import annotations

import math

import numpy as np
import simpy

from fleetsim.config.schema import ConductiveChargingSpec
from fleetsim.powertrain.base import Store
from fleetsim.sim.ledger import Ledger
from fleetsim.sim.supplies import ConductiveCharging, SupplyContext


def erlang_c(c: int, a: float) -> float:
    """Probability that an arrival waits in an M/M/c queue with offered load a = λ/μ."""
    top = a**c / math.factorial(c) * c / (c - a)
    return top / (sum(a**k / math.factorial(k) for k in range(c)) + top)


class _Vehicle:
    def __init__(self, vid: int, store: Store) -> None:
        self.id = vid
        self.store = store


class _FullBattery:
    kind = "battery_electric"

    def __init__(self, usable_kwh: float) -> None:
        self.usable_kwh = usable_kwh

    def full_store(self) -> Store:
        return Store(battery_kwh=self.usable_kwh)


def test_charger_queue_matches_erlang_c():
    """Poisson arrivals (λ = 1.5 /h) of vehicles needing exponential energy (mean service 1 h) at c = 2 chargers.

    Theory: P(wait) = C(2, 1.5) = 0.6429, W_q = C / (c μ − λ) = 1.2857 h. Tolerance: 4 standard errors from 25
    batch means of the seeded run (the batches absorb the queue's autocorrelation), i.e. a deterministic check whose
    a-priori false-failure probability is below 1e-4.
    """
    lam, mu, c, n = 1.5, 1.0, 2, 40_000
    spec = ConductiveChargingSpec(kind="conductive", chargers=c, charger_power_kw=50.0, charger_efficiency=0.95)
    usable = 1e6  # never the limit: each vehicle's need is drawn below
    env = simpy.Environment()
    ledger = Ledger(n)
    supply = ConductiveCharging(spec, SupplyContext(env, ledger, _FullBattery(usable), n))
    rng = np.random.default_rng(np.random.SeedSequence(2020))
    kwh_per_h = 1.0 / supply.h_per_kwh
    gaps = rng.exponential(1 / lam, n)
    needs = rng.exponential(1 / mu, n) * kwh_per_h
    waited = np.zeros(n)

    def customer(i: int):
        v = _Vehicle(i, Store(battery_kwh=usable - needs[i]))
        t0 = env.now
        yield from supply.replenish(v)
        assert v.store.battery_kwh == usable
        waited[i] = max(env.now - t0 - needs[i] * supply.h_per_kwh, 0.0)

    def source():
        for i in range(n):
            yield env.timeout(gaps[i])
            env.process(customer(i))

    env.process(source())
    env.run()
    warm = 2000
    w = waited[warm:]
    a = lam / mu
    pw_theory = erlang_c(c, a)
    wq_theory = pw_theory / (c * mu - lam)
    batches = np.array_split(w, 25)
    means = np.array([b.mean() for b in batches])
    se = means.std(ddof=1) / math.sqrt(len(means))
    assert abs(w.mean() - wq_theory) < 4 * se, (w.mean(), wq_theory, se)
    p_means = np.array([(b > 1e-9).mean() for b in batches])
    p_se = p_means.std(ddof=1) / math.sqrt(len(p_means))
    assert abs((w > 1e-9).mean() - pw_theory) < 4 * p_se, ((w > 1e-9).mean(), pw_theory, p_se)
    # and the bookkeeping: every customer charged, never more than c at once (ChargerBank raises otherwise)
    assert supply.chargers.sessions == n
    assert abs(ledger.battery_charged_kwh - np.sum(needs)) < 1e-9 * np.sum(needs)
    # the ledger books every replenishment's wait, zero waits included
    assert len(ledger.queue_waits) == n
    assert np.allclose(ledger.queue_waits, waited, rtol=0, atol=1e-9)


def test_scheduled_bank_serves_fifo_and_its_check_catches_double_booking():
    """The booked charger table: FIFO on the earliest-free unit; a corrupted table is caught by check()."""
    import pytest

    from fleetsim.exceptions import InvariantError
    from fleetsim.sim.supplies import ScheduledBank

    bank = ScheduledBank(2)
    assert [bank.assign(t, h, None) for t, h in ((0.0, 3.0), (1.0, 1.0), (1.5, 1.0), (1.5, 2.0))] == [0.0, 1.0, 2.0, 3.0]
    bank.check()
    bank.free_at[0] = 0.0  # pretend unit 0 were free while it serves
    bank.assign(3.5, 1.0, None)
    with pytest.raises(InvariantError, match="serves two users"):
        bank.check()
