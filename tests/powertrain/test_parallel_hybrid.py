"""The parallel hybrid of B2022 (issue 14, parts 1-2): Eq. 1-6 by hand and in closed form, the C-rate limits, the
energy balances of a simulated cycle and the sizing searches of Figs. 8-10."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetsim.exceptions import PhysicsError
from fleetsim.powertrain.parallel_hybrid.components import (
    battery_energy_kwh,
    c_rate_violation,
    cell_current_a,
    machine_electric_power_kw,
    required_capacity_kwh,
    soc_after,
    thermal_equivalent_torque_nm,
    torque_split,
)
from fleetsim.powertrain.parallel_hybrid.simulate import GENERIC_CELL, Engine, simulate_cycle
from fleetsim.powertrain.parallel_hybrid.sizing import (
    DutyCycle,
    capacity_for,
    lowest_k_h,
    lowest_threshold,
    machine_rating_nm,
    min_capacity_threshold,
)

RPM = 2 * math.pi / 60


def test_eq4_regions_on_hand_made_torque_steps():
    t_req = np.array([50.0, 100.0, 250.0, 400.0, 600.0, -30.0])
    t_ice, t_em = torque_split(t_req, 100.0, 400.0)
    # below T_Llim: engine at T_Llim, machine generates; between: engine alone; above T_Hlim: machine boosts
    assert t_ice.tolist() == [100.0, 100.0, 250.0, 400.0, 400.0, 100.0]
    assert t_em.tolist() == [-50.0, 0.0, 0.0, 0.0, 200.0, -130.0]
    with pytest.raises(ValueError, match="T_Llim"):
        torque_split(t_req, 500.0, 400.0)


def test_eq1_in_both_directions():
    u, r = 3.3, 0.0025
    for p in (50.0, -50.0, 0.0):  # discharge, charge, idle [W]
        i = float(cell_current_a(u, r, p))
        assert u * i - r * i * i == pytest.approx(p, abs=1e-9)  # the terminal power it was asked for
        assert math.copysign(1.0, i) == math.copysign(1.0, p) or p == 0.0
    assert math.isnan(float(cell_current_a(u, r, u * u / (4 * r) * 1.01)))  # beyond what the cell can give
    # Eq. 2-3: 20 A for 1 h out of 20 Ah from SoC 0.8 is SoC 0.75 after 36 steps... (discharge positive)
    soc = soc_after(0.8, np.full(3600, 20.0), 1.0, 400.0)
    assert soc[-1] == pytest.approx(0.75)
    assert battery_energy_kwh(0.5, 3.3, 20.0, 100) == pytest.approx(3.3)


def test_eq5_on_a_hand_computed_cycle():
    # a 2-h cycle from 8 to 6 kWh, at most 8.5 and at least 5.5 kWh: 8 h need 4 repetitions (ceil(8/2), SPEC §18)
    cap = required_capacity_kwh(8.0, 6.0, 8.5, 5.5, 2 * 3600, 8 * 3600, 0.6)
    assert cap == pytest.approx((2.0 * 4 + 0.5 + 0.5) / 0.6)
    # a 3-h cycle: ceil(8/3) = 3 repetitions
    assert required_capacity_kwh(8.0, 6.0, 8.0, 6.0, 3 * 3600, 8 * 3600, 0.6) == pytest.approx(2.0 * 3 / 0.6)
    with pytest.raises(ValueError, match="depth of discharge"):
        required_capacity_kwh(8, 6, 8, 6, 1, 1, 0.0)


def test_eq6_constant_and_square_wave_in_closed_form():
    tau, dt = 200.0, 1.0
    # a constant torque T from rest: T_eq(t) = T sqrt(1 - e^(-t/tau)) at the step ends (exact discretisation)
    t = np.arange(1, 2001) * dt
    teq = thermal_equivalent_torque_nm(np.full(2000, 100.0), dt, tau)
    assert teq == pytest.approx(100.0 * np.sqrt(1 - np.exp(-t / tau)), rel=1e-12)
    # a square wave 0 / T with a period much shorter than tau settles at its RMS, T / sqrt(2)
    wave = np.tile(np.r_[np.full(5, 100.0), np.zeros(5)], 1000)
    settled = thermal_equivalent_torque_nm(wave, dt, tau)[-2000:]
    assert settled.mean() == pytest.approx(100.0 / math.sqrt(2), rel=0.01)
    assert settled.max() < 100.0 / math.sqrt(2) * 1.02  # the ripple left by a 10-s period at tau = 200 s


def test_machine_power_at_0p85_both_ways():
    assert float(machine_electric_power_kw(100.0, 200.0)) == pytest.approx(20.0 / 0.85)  # motoring: 20 kW shaft
    assert float(machine_electric_power_kw(-100.0, 200.0)) == pytest.approx(-20.0 * 0.85)  # generating


def test_c_rate_limits():
    cap = 20.0
    assert c_rate_violation(np.full(100, 3.0 * cap), 1.0, cap) is None  # 3C discharge, continuous: allowed
    assert c_rate_violation(np.full(100, -1.0 * cap), 1.0, cap) is None  # 1C charge, continuous: allowed
    assert c_rate_violation(np.r_[np.full(10, 5.0 * cap), np.zeros(5)], 1.0, cap) is None  # a 10-s 5C peak
    assert "continuous" in c_rate_violation(np.full(11, 5.0 * cap), 1.0, cap)  # 11 s above 3C
    assert "peak" in c_rate_violation(np.array([6.5 * cap]), 1.0, cap)  # above 6C at all
    assert "peak" in c_rate_violation(np.array([-3.5 * cap]), 1.0, cap)  # above 3C charging at all


ENGINE = Engine(rated_kw=100.0, rated_speed_rad_s=2200 * RPM, downsizing=0.85)


def _cycle(seed: int = 1, n: int = 1800) -> DutyCycle:
    rng = np.random.default_rng(seed)
    w = np.full(n, 1800 * RPM)
    t_req = np.clip(250.0 + 150.0 * np.sin(np.arange(n) / 60.0) + rng.normal(0, 40, n), 0.0, None)
    return DutyCycle("test", t_req, w)


def test_a_simulated_cycle_balances_and_follows_eq4():
    cyc = _cycle()
    res = simulate_cycle(cyc.t_req_nm, cyc.speed_rad_s, 1.0, ENGINE, capacity_kwh=10.0, t_llim_nm=200.0)
    # (simulate_cycle checks the shaft, battery and machine balances itself; here by hand too)
    assert np.allclose(res.t_ice_nm + res.t_em_nm, cyc.t_req_nm)
    assert res.net_battery_kwh == pytest.approx(res.bus_discharge_kwh - res.bus_charge_kwh + res.battery_loss_kwh)
    soc_before = np.r_[0.8, res.soc[:-1]]
    room = soc_before < 1.0
    low = cyc.t_req_nm <= 200.0
    # Eq. 4 where the battery can take charge; a full battery takes none: the engine follows the load
    assert np.all(res.t_ice_nm[low & room] == 200.0) and np.all(res.t_em_nm[low & room] <= 0.0)
    assert (low & ~room).any() and np.all(res.t_em_nm[low & ~room] == 0.0)
    assert res.fuel_l > 0 and res.soc.max() < 1.0 + 1e-3
    # the SoC moves with the chemical energy: ΔE (Eq. 3) ≈ the energy drawn (the OCV is near nominal)
    assert res.n_cells == GENERIC_CELL.cells_for(10.0)


def test_purely_electric_running_stops_at_the_soc_floor():
    n = 3600
    w = np.full(n, 1500 * RPM)
    t_req = np.full(n, 60.0)  # a light load (9.4 kW at the shaft)
    res = simulate_cycle(t_req, w, 1.0, ENGINE, capacity_kwh=4.0, electric_only=True, soc0=0.8, soc_min=0.2)
    electric = res.t_ice_nm == 0.0
    assert electric[0] and not electric[-1]  # electric first, then the engine from the SoC floor on
    first_engine = int(np.argmin(electric))
    assert res.soc[first_engine - 1] <= 0.2 + 1e-3 and np.all(electric[:first_engine])


def test_a_battery_too_small_for_the_boost_is_refused():
    n = 10
    w = np.full(n, 1800 * RPM)
    with pytest.raises(PhysicsError, match="larger battery"):
        simulate_cycle(np.full(n, 2000.0), w, 1.0, ENGINE, capacity_kwh=0.05)


def test_bad_traces_are_refused():
    with pytest.raises(ValueError, match="non-negative"):
        simulate_cycle(np.ones(3), np.array([1.0, -1.0, 1.0]), 1.0, ENGINE, capacity_kwh=5.0)
    with pytest.raises(ValueError, match="finite"):
        simulate_cycle(np.array([1.0, np.nan]), np.ones(2), 1.0, ENGINE, capacity_kwh=5.0)
    with pytest.raises(ValueError, match="k_H"):
        simulate_cycle(np.ones(2), np.ones(2), 1.0, ENGINE, capacity_kwh=5.0, k_h=1.5)


def test_the_sizing_searches_fig8_to_fig10():
    cyc = _cycle(n=3600)
    t_max = 500.0
    t_best, cap_best = min_capacity_threshold(cyc, ENGINE, t_max, xatol=2.0)
    cap0, _ = capacity_for(cyc, ENGINE, 0.0)
    assert cap_best <= cap0 + 1e-9  # Fig. 8 minimises the battery over T_Llim
    # every T_Llim on a coarse grid needs at least the minimum found (within the search tolerance's effect)
    grid = [capacity_for(cyc, ENGINE, t)[0] for t in np.linspace(0, t_max, 11)]
    assert cap_best <= min(grid) * 1.02
    # Fig. 9: with a battery 20 % larger than this cycle's minimum, a lower T_Llim already fits
    fleet_cap = cap_best * 1.2
    t_low = lowest_threshold(cyc, ENGINE, fleet_cap, max(t_best, 1.0), xatol=1.0)
    assert t_low <= t_best + 1e-9
    assert capacity_for(cyc, ENGINE, t_low)[0] <= fleet_cap * (1 + 1e-9)
    if t_low > 1.0:
        assert capacity_for(cyc, ENGINE, t_low - 1.0)[0] > fleet_cap  # (the bisection's tolerance)
    # Fig. 10: a light cycle with T_Llim = 0 and a generous battery lowers k_H below 1
    light = DutyCycle("light", np.full(1800, 120.0), np.full(1800, 1800 * RPM))
    k = lowest_k_h(light, ENGINE, 30.0, step=0.05)
    assert 0.0 < k < 1.0
    # the machine rating (Eq. 6) of the sized cycles
    _, res = capacity_for(cyc, ENGINE, t_low)
    rated, peak = machine_rating_nm([res], 1.0, 300.0)
    assert 0.0 < rated <= peak
