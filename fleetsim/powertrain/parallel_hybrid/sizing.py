"""Sizing the parallel hybrid (B2022 §V-A, Figs. 8–10, Eq. 5–6) as explicit searches (docs/parallel_hybrid.md).

- :func:`capacity_for` — a cycle's battery for a lower threshold T_Llim (Fig. 8's inner loop): start from
  ``start_kwh``, simulate, take Eq. 5's capacity and the smallest capacity whose cells respect the C-rate limits,
  and repeat with the larger of the two until it changes by less than ``rel_tol`` (the simulated currents depend
  on the pack through the cell count only, so this converges in a few rounds).
- :func:`min_capacity_threshold` — Fig. 8's outer loop: the T_Llim in [0, T_max] that minimises that capacity,
  by bounded scalar minimisation (scipy's Brent method, ``xatol`` in N m).
- :func:`lowest_threshold` — Fig. 9: with the fleet battery fixed, the lowest T_Llim whose required capacity still
  fits it (bisection to ``xatol``; 0 when 0 fits).
- :func:`lowest_k_h` — Fig. 10: for a cycle run with T_Llim = 0, the lowest k_H ≤ 1 (in steps of ``step``) whose
  required capacity fits the battery and whose currents respect the C-rate limits.
- :func:`machine_rating_nm` — §V-B: the maximum thermal-equivalent torque of Eq. 6 over the cycles.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fleetsim.exceptions import PhysicsError
from fleetsim.powertrain.parallel_hybrid.components import (
    C_RATE_CHARGE_CONTINUOUS,
    C_RATE_DISCHARGE_CONTINUOUS,
    required_capacity_kwh,
    thermal_equivalent_torque_nm,
)
from fleetsim.powertrain.parallel_hybrid.simulate import (
    GENERIC_CELL,
    Cell,
    CycleResult,
    Engine,
    simulate_cycle,
)


@dataclass(frozen=True)
class DutyCycle:
    """One operation's load at the engine shaft: torque [N m] and speed [rad/s] every ``dt_s`` seconds."""

    name: str
    t_req_nm: NDArray[np.float64]
    speed_rad_s: NDArray[np.float64]
    dt_s: float = 1.0

    @property
    def duration_s(self) -> float:
        return len(self.t_req_nm) * self.dt_s


#: §V-A: at least 8 h of operation per charge, and a 60 % depth of discharge.
MIN_OPERATING_S = 8 * 3600.0
DEPTH_OF_DISCHARGE = 0.6


def capacity_required(res: CycleResult, cycle: DutyCycle, cell: Cell, soc0: float, dod: float = DEPTH_OF_DISCHARGE,
                      t_min_s: float = MIN_OPERATING_S) -> float:
    """Eq. 5 on a simulated cycle's energy levels (Eq. 3: E = SoC V_nom Cap N): the battery it needs [kWh]."""
    scale = cell.nominal_v * cell.capacity_ah * res.n_cells / 1000.0
    levels = np.r_[soc0, res.soc] * scale
    return required_capacity_kwh(levels[0], levels[-1], levels.max(), levels.min(), cycle.duration_s, t_min_s, dod)


def c_rate_capacity_kwh(res: CycleResult, cell: Cell) -> float:
    """The smallest pack whose cells would carry this cycle's bus power within the continuous C-rate limits
    (charge 1C, discharge 3C; the peaks of §IV-C are checked on the final run) [kWh]."""
    v = cell.nominal_v
    worst_ah = max(float(np.max(res.bus_kw, initial=0.0)) * 1000.0 / v / C_RATE_DISCHARGE_CONTINUOUS,
                   float(-np.min(res.bus_kw, initial=0.0)) * 1000.0 / v / C_RATE_CHARGE_CONTINUOUS)
    return worst_ah * v / 1000.0


def capacity_for(cycle: DutyCycle, engine: Engine, t_llim_nm: float, *, k_h: float = 1.0, soc0: float = 0.8,
                 start_kwh: float = 5.0, rel_tol: float = 1e-3, max_rounds: int = 30, cell: Cell = GENERIC_CELL,
                 electric_only: bool = False) -> tuple[float, CycleResult]:
    """Fig. 8's inner loop: the battery [kWh] the cycle needs at this T_Llim (Eq. 5 and the C-rate limits), and
    the cycle simulated with it."""
    cap = start_kwh
    for _ in range(max_rounds):
        try:
            res = simulate_cycle(cycle.t_req_nm, cycle.speed_rad_s, cycle.dt_s, engine, capacity_kwh=cap,
                                 t_llim_nm=t_llim_nm, k_h=k_h, soc0=soc0, electric_only=electric_only, cell=cell)
        except PhysicsError:  # the pack cannot give the power at all: double it
            cap *= 2.0
            continue
        need = max(capacity_required(res, cycle, cell, soc0), c_rate_capacity_kwh(res, cell), 1e-3)
        if abs(need - cap) <= rel_tol * max(cap, need):
            return need, res
        cap = need
    raise PhysicsError(f"{cycle.name}: the battery size did not settle in {max_rounds} rounds at T_Llim "
                       f"{t_llim_nm:.1f} N m (last {cap:.3f} kWh)")


def min_capacity_threshold(cycle: DutyCycle, engine: Engine, t_max_nm: float, *, xatol: float = 1.0,
                           cell: Cell = GENERIC_CELL) -> tuple[float, float]:
    """Fig. 8: the T_Llim in [0, ``t_max_nm``] that minimises the cycle's battery, and that battery [kWh]."""
    from scipy.optimize import minimize_scalar

    def cap(t: float) -> float:
        return capacity_for(cycle, engine, t, cell=cell)[0]

    out = minimize_scalar(cap, bounds=(0.0, t_max_nm), method="bounded", options={"xatol": xatol})
    best_t = float(out.x)
    at_zero = cap(0.0)
    return (0.0, at_zero) if at_zero <= out.fun else (best_t, float(out.fun))


def lowest_threshold(cycle: DutyCycle, engine: Engine, capacity_kwh: float, upper_nm: float, *, xatol: float = 1.0,
                     cell: Cell = GENERIC_CELL) -> float:
    """Fig. 9: the lowest T_Llim in [0, ``upper_nm``] whose required battery is at most ``capacity_kwh`` (the
    required battery falls as T_Llim rises towards the cycle's own optimum ``upper_nm``): bisection."""
    fits: Callable[[float], bool] = lambda t: capacity_for(cycle, engine, t, cell=cell)[0] <= capacity_kwh * (1 + 1e-9)
    if fits(0.0):
        return 0.0
    if not fits(upper_nm):
        raise PhysicsError(f"{cycle.name}: even T_Llim {upper_nm:.1f} N m needs more than {capacity_kwh:.2f} kWh")
    lo, hi = 0.0, upper_nm
    while hi - lo > xatol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if fits(mid) else (mid, hi)
    return hi


def lowest_k_h(cycle: DutyCycle, engine: Engine, capacity_kwh: float, *, step: float = 0.01, cell: Cell = GENERIC_CELL,
               soc0: float = 0.8) -> float:
    """Fig. 10: with T_Llim = 0, lower k_H from 1 in steps of ``step`` while the cycle's required battery fits
    ``capacity_kwh`` and its currents (in that battery) respect the C-rate limits; the last k_H that did."""
    best = 1.0
    k = 1.0 - step
    while k > step / 2:
        need, _ = capacity_for(cycle, engine, 0.0, k_h=k, cell=cell, soc0=soc0)
        if need > capacity_kwh * (1 + 1e-9):
            break
        res = simulate_cycle(cycle.t_req_nm, cycle.speed_rad_s, cycle.dt_s, engine, capacity_kwh=capacity_kwh,
                             t_llim_nm=0.0, k_h=k, soc0=soc0, cell=cell)
        if res.c_rate_problem is not None:
            break
        best = k
        k = round(k - step, 10)
    return best


def machine_rating_nm(results: list[CycleResult], dt_s: float, tau_s: float) -> tuple[float, float]:
    """§V-B: the machine's rated torque, the largest thermal-equivalent torque of Eq. 6 over the cycles, and its
    peak torque [N m]."""
    rated = max(float(thermal_equivalent_torque_nm(r.t_em_nm, dt_s, tau_s).max()) for r in results)
    peak = max(float(np.abs(r.t_em_nm).max()) for r in results)
    return rated, peak
