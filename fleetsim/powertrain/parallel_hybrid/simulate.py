"""One duty cycle through the parallel hybrid (B2022 §IV, backward-facing, quasi-static): the load's torque and speed
at the engine shaft, the rule-based split of Eq. 4, the machine at 0.85, the battery of Eq. 1–3 and the engine's
fuel; and the checks that the cycle's energy balances close (docs/parallel_hybrid.md).

The battery is ``n_cells`` identical cells of :class:`Cell` (a generic lithium-ion cell: B2022's cell data are not
published, SPEC §18). A variant may run **purely electric** (the orchard tractor's "hybrid 2", §V-C): the engine is
off and the machine carries the load until the SoC reaches ``soc_min``; the split of Eq. 4 resumes from there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fleetsim.exceptions import InvariantError, PhysicsError
from fleetsim.powertrain.parallel_hybrid.components import (
    EM_CONVERTER_EFFICIENCY,
    c_rate_violation,
    engine_fuel_g_per_s,
    engine_torque_limit_nm,
    machine_electric_power_kw,
    torque_split,
)


@dataclass(frozen=True)
class Cell:
    """A generic lithium-ion cell (fleetsim's, documented): the open-circuit voltage linear in SoC between
    ``ocv_empty_v`` and ``ocv_full_v``, a constant series resistance, a nominal voltage and a capacity."""

    capacity_ah: float = 20.0
    nominal_v: float = 3.3
    ocv_empty_v: float = 3.0
    ocv_full_v: float = 3.45
    resistance_ohm: float = 0.0025

    def ocv(self, soc: float) -> float:
        return self.ocv_empty_v + (self.ocv_full_v - self.ocv_empty_v) * soc

    def cells_for(self, capacity_kwh: float) -> int:
        """Cells for a pack of at least ``capacity_kwh`` at nominal voltage (Eq. 3 at SoC 1)."""
        return max(1, math.ceil(capacity_kwh * 1000.0 / (self.nominal_v * self.capacity_ah) - 1e-9))


#: fleetsim's generic cell (20 Ah, 3.3 V nominal; B2022's cells are not published, SPEC §18).
GENERIC_CELL = Cell()


@dataclass(frozen=True)
class Engine:
    """The (downsized) engine: fleetsim's ICE model at ``downsizing`` × ``rated_kw`` (SPEC §18)."""

    rated_kw: float
    rated_speed_rad_s: float
    downsizing: float = 1.0
    nominal_efficiency: float = 0.38
    heating_value_mj_per_kg: float = 43.1
    density_kg_per_l: float = 0.83


@dataclass(frozen=True)
class CycleResult:
    """What one cycle gives: per step the torques, the bus power, the cell current and the SoC after the step;
    totals of fuel and of electric energy; the C-rate check."""

    t_ice_nm: NDArray[np.float64]
    t_em_nm: NDArray[np.float64]
    bus_kw: NDArray[np.float64]
    cell_current_a: NDArray[np.float64]
    soc: NDArray[np.float64]
    fuel_l: float
    bus_discharge_kwh: float
    bus_charge_kwh: float
    battery_loss_kwh: float
    c_rate_problem: str | None
    n_cells: int

    @property
    def net_battery_kwh(self) -> float:
        """Chemical energy drawn from the battery over the cycle [kWh] (negative: it was charged)."""
        return self.bus_discharge_kwh - self.bus_charge_kwh + self.battery_loss_kwh


def simulate_cycle(t_req_nm: NDArray[np.float64], speed_rad_s: NDArray[np.float64], dt_s: float, engine: Engine, *,
                   capacity_kwh: float, t_llim_nm: float = 0.0, k_h: float = 1.0, soc0: float = 0.8,
                   electric_only: bool = False, soc_min: float = 0.2, soc_max: float = 1.0,
                   cell: Cell = GENERIC_CELL) -> CycleResult:
    """Run one cycle (load torque and speed at the engine shaft, a step of ``dt_s``) through the hybrid.

    The engine gives T_ICE of Eq. 4 with T_Hlim(ω) = k_H × its full-load torque; the machine the rest. A full
    battery (SoC ≥ ``soc_max``) takes no charge: the engine follows the load alone (or brakes it) for that step.
    A discharge the battery cannot give (beyond Eq. 1's maximum, or from an empty battery) is a PhysicsError naming
    the step: the battery is too small for the cycle.
    """
    t_req = np.asarray(t_req_nm, dtype=float)
    w = np.asarray(speed_rad_s, dtype=float)
    if t_req.shape != w.shape or t_req.ndim != 1 or not len(t_req):
        raise ValueError("torque and speed traces must be one-dimensional and of the same length")
    if np.any(~np.isfinite(t_req)) or np.any(~np.isfinite(w)) or np.any(w < 0.0):
        raise ValueError("the traces must be finite and the speeds non-negative")
    if not 0.0 < k_h <= 1.0:
        raise ValueError(f"k_H {k_h}: must be in (0, 1]")
    t_max = engine_torque_limit_nm(w, engine.rated_kw, engine.rated_speed_rad_s, engine.downsizing)
    t_ice, t_em = torque_split(t_req, np.minimum(t_llim_nm, k_h * t_max), k_h * t_max)
    n_cells = cell.cells_for(capacity_kwh)
    r = cell.resistance_ohm
    n = len(t_req)
    current = np.empty(n)
    soc = np.empty(n)
    bus = machine_electric_power_kw(t_em, w)
    s = soc0
    electric = electric_only
    loss_kwh = 0.0
    for k in range(n):
        if electric and s <= soc_min:
            electric = False  # the battery has reached the purely electric run's floor: the split resumes
        if electric:  # the engine is off: the machine carries the load
            t_em[k] += t_ice[k]
            t_ice[k] = 0.0
            bus[k] = machine_electric_power_kw(t_em[k], w[k])
        if bus[k] < 0.0 and s >= soc_max:  # full: no charging this step
            t_ice[k] += t_em[k]
            t_em[k] = 0.0
            bus[k] = 0.0
        elif bus[k] > 0.0 and s <= 0.0:
            raise PhysicsError(f"step {k}: the battery ({n_cells} cells) is empty and cannot give {bus[k]:.1f} kW: a "
                               "larger battery is needed")
        p_cell_w = bus[k] * 1000.0 / n_cells
        u = cell.ocv(s)
        disc = u * u - 4.0 * r * p_cell_w
        if disc < 0.0:
            raise PhysicsError(f"step {k}: the battery ({n_cells} cells) cannot give {bus[k]:.1f} kW (at most "
                               f"{u * u / (4 * r) * n_cells / 1000:.1f} kW): a larger battery is needed")
        i = (u - math.sqrt(disc)) / (2.0 * r)
        current[k] = i
        loss_kwh += r * i * i * n_cells * dt_s / 3.6e6
        s -= i * dt_s / 3600.0 / cell.capacity_ah
        soc[k] = s
    fuel_g = engine_fuel_g_per_s(t_ice, w, engine.rated_kw, engine.rated_speed_rad_s, engine.downsizing,
                                 engine.nominal_efficiency, engine.heating_value_mj_per_kg)
    result = CycleResult(
        t_ice_nm=t_ice, t_em_nm=t_em, bus_kw=bus, cell_current_a=current, soc=soc,
        fuel_l=float(fuel_g.sum() * dt_s / 1000.0 / engine.density_kg_per_l),
        bus_discharge_kwh=float(np.clip(bus, 0.0, None).sum() * dt_s / 3600.0),
        bus_charge_kwh=float(-np.clip(bus, None, 0.0).sum() * dt_s / 3600.0),
        battery_loss_kwh=loss_kwh, c_rate_problem=c_rate_violation(current, dt_s, cell.capacity_ah),
        n_cells=n_cells)
    check_cycle(result, t_req, w, dt_s, cell, soc0)
    return result


def check_cycle(res: CycleResult, t_req: NDArray[np.float64], w: NDArray[np.float64], dt_s: float, cell: Cell,
                soc0: float) -> None:
    """The cycle's balances, or an InvariantError with the numbers: the shaft (engine + machine = load, every
    step) and the battery (its chemical energy, Σ OCV I dt over the cells, = the bus energy + the Joule losses)."""
    if not np.allclose(res.t_ice_nm + res.t_em_nm, t_req, rtol=1e-12, atol=1e-9):
        raise InvariantError("shaft balance broken: engine + machine torque differs from the load")
    soc_before = np.r_[soc0, res.soc[:-1]]
    chemical_kwh = float(np.sum([cell.ocv(s) for s in soc_before] * res.cell_current_a) * res.n_cells * dt_s / 3.6e6)
    bus_kwh = res.bus_discharge_kwh - res.bus_charge_kwh
    if abs(chemical_kwh - bus_kwh - res.battery_loss_kwh) > 1e-6 * max(1.0, abs(chemical_kwh)):
        raise InvariantError(f"battery energy balance broken: chemical {chemical_kwh:.9g} kWh, bus {bus_kwh:.9g} + "
                             f"losses {res.battery_loss_kwh:.9g} kWh")
    shaft_em_kwh = float(np.sum(res.t_em_nm * w) * dt_s / 3.6e6)
    eta = EM_CONVERTER_EFFICIENCY
    motoring = float(np.sum(np.clip(res.t_em_nm * w, 0.0, None)) * dt_s / 3.6e6)
    generating = motoring - shaft_em_kwh
    if abs(res.bus_discharge_kwh - motoring / eta) > 1e-9 * max(1.0, motoring) or \
            abs(res.bus_charge_kwh - generating * eta) > 1e-9 * max(1.0, generating):
        raise InvariantError("machine energy balance broken: bus energy differs from shaft energy at 0.85")
