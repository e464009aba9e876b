"""The series-hybrid DP (fleetsim.powertrain.series_hybrid.dp) against brute force and constructed cases.

Synthetic ``ControlOutcomes``-like objects are built here so that every number is known. Controls are flat
indices c = 2 (u1 − 1) + gear (gear 0 = road, 1 = work). Every test that solves a DP runs on both backends
(the compiled kernels and the numpy reference, fixture ``backend``); the last section checks that the two
agree on the model's outcomes of a slice of the generated vineyard day.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pytest

from fleetsim.powertrain.series_hybrid.dp import (
    BACKENDS,
    CONTROL_GEAR,
    CONTROL_U1,
    DPPrices,
    DPResult,
    DPSettings,
    dp_prices,
    soc_grid,
    solve_dp,
)
from fleetsim.powertrain.series_hybrid.dp.band import feasible_band as _feasible_band
from fleetsim.powertrain.series_hybrid.dp.stage import outcome_arrays as _outcome_arrays
from fleetsim.powertrain.series_hybrid.duty_cycle import generate_vineyard_day
from fleetsim.powertrain.series_hybrid.model import (
    ControlOutcomes,
    DutyCycle,
    SeriesHybridConfig,
    control_outcomes,
    ice_start_fuel_g,
    load_parameters,
)

PRICES = DPPrices(
    fuel_eur_per_g=0.87 / 850.0,  # 0.87 €/L, 0.85 kg/L
    battery_eur_per_kwh=(0.26 + 265e-6 * 87.0) / 0.86,  # (c_EE + α WC) / η = 0.32913 €/kWh
    beta1_eur=1e-3,
    beta2_eur=1e-6,
    eta_charge_grid=0.86,
    fuel_density_kg_per_l=0.85,
)
SETTINGS = DPSettings()


@pytest.fixture(params=BACKENDS)
def backend(request: pytest.FixtureRequest) -> str:
    """The DP implementation under test: the compiled kernels ("numba") and the numpy reference."""
    return str(request.param)


@dataclass(frozen=True)
class Outcomes:
    """The (T, 4, 2) arrays the DP reads (the model's ``ControlOutcomes`` has more)."""

    fuel_g: np.ndarray
    battery_chem_kwh: np.ndarray
    feasible: np.ndarray
    dissipated_kw: np.ndarray
    ice_on: np.ndarray
    regen_kwh: np.ndarray
    dt_s: float = 1.0


@dataclass(frozen=True)
class PairOutcomes(Outcomes):
    """Outcomes with a pair-dependent fuel (as the model's Eq. 6 transient term)."""

    pair_fuel_g: np.ndarray = None  # type: ignore[assignment]

    def transition_fuel_g(self, start_fuel_g: float = 0.0) -> np.ndarray:
        on = self.ice_on.reshape(-1, 8)
        starts = (~on[:-1])[:, :, None] & on[1:, None, :]
        out = self.pair_fuel_g.copy()
        out[1:] += start_fuel_g * starts
        return out


def flat(a: np.ndarray) -> np.ndarray:
    """(T, 8) → (T, 4, 2)."""
    return a.reshape(a.shape[0], 4, 2)


def make(fuel, chem, feas=None, diss=None, regen=None, pair_fuel=None) -> Outcomes:  # type: ignore[no-untyped-def]
    fuel = np.asarray(fuel, float)
    t = fuel.shape[0]
    on = np.broadcast_to(CONTROL_U1 != 1, (t, 8)).copy()
    kw = dict(
        fuel_g=flat(fuel),
        battery_chem_kwh=flat(np.asarray(chem, float)),
        feasible=flat(np.ones((t, 8), bool) if feas is None else np.asarray(feas, bool)),
        dissipated_kw=flat(np.zeros((t, 8)) if diss is None else np.asarray(diss, float)),
        ice_on=flat(on),
        regen_kwh=flat(np.zeros((t, 8)) if regen is None else np.asarray(regen, float)),
    )
    if pair_fuel is not None:
        return PairOutcomes(**kw, pair_fuel_g=np.asarray(pair_fuel, float))
    return Outcomes(**kw)


_ENUMERATED: dict[tuple, tuple] = {}  # brute-force answers, so that the second backend does not enumerate again


def brute_force(o: Outcomes, e_kwh: float, soc0: float, start_g: float, sustain_tol: float | None = None):
    """Minimum of Eq. 15 over all 8^T control sequences (memoised on the problem's bytes)."""
    key = (type(o).__name__, *(np.asarray(v).tobytes() for v in vars(o).values()), e_kwh, soc0, start_g,
           sustain_tol)  # fmt: skip
    if key not in _ENUMERATED:
        _ENUMERATED[key] = _enumerate(o, e_kwh, soc0, start_g, sustain_tol)
    return _ENUMERATED[key]


def _enumerate(o: Outcomes, e_kwh: float, soc0: float, start_g: float, sustain_tol: float | None = None):
    """Minimum of Eq. 15 over all 8^T control sequences, simulating the continuous SoC exactly."""
    t_n = o.fuel_g.shape[0]
    fuel = o.fuel_g.reshape(t_n, 8)
    chem = o.battery_chem_kwh.reshape(t_n, 8)
    regen = o.regen_kwh.reshape(t_n, 8)
    feas = o.feasible.reshape(t_n, 8)
    diss = o.dissipated_kw.reshape(t_n, 8)
    on = o.ice_on.reshape(t_n, 8)
    pair = o.transition_fuel_g(start_g) if isinstance(o, PairOutcomes) else None
    best, best_seq = np.inf, None
    for seq in itertools.product(range(8), repeat=t_n):
        s, j, ok = soc0, 0.0, True
        for t, c in enumerate(seq):
            hi = s >= SETTINGS.soc_regen_max - 1e-12
            if not feas[t, c]:
                ok = False
                break
            e = chem[t, c] + (regen[t, c] if hi else 0.0)
            if t == 0:
                f = fuel[0, c] + start_g * on[0, c]
            elif pair is not None:
                f = pair[t, seq[t - 1], c]
            else:
                f = fuel[t, c] + start_g * (on[t, c] and not on[t - 1, seq[t - 1]])
            j += f * PRICES.fuel_eur_per_g + e * PRICES.battery_eur_per_kwh
            j += 100.0 * (diss[t, c] > 0 and CONTROL_U1[c] != 1)
            j += 0.01 * (CONTROL_U1[c] == 1 and s < 0.5 - 1e-12)
            if t > 0:
                p = seq[t - 1]
                j += 1e-3 * (CONTROL_U1[c] - CONTROL_U1[p]) ** 2 + 1e-6 * (CONTROL_GEAR[c] - CONTROL_GEAR[p]) ** 2
            s = s - e / e_kwh
            if not (0.15 - 1e-9 <= s <= 1.0 + 1e-9):
                ok = False
                break
        if ok and sustain_tol is not None and abs(s - soc0) > sustain_tol + 1e-9:
            ok = False
        if ok and j < best:
            best, best_seq = j, seq
    return best, best_seq


def random_case(rng: np.random.Generator, t_n: int, step: float, e_kwh: float, pair: bool = False) -> Outcomes:
    """A random problem whose ΔSoC are multiples of ``step`` (exact interpolation on that grid)."""
    chem = rng.integers(-2, 3, size=(t_n, 8)) * step * e_kwh
    fuel = np.where(CONTROL_U1 == 1, 0.0, rng.uniform(0.5, 5.0, size=(t_n, 8)))
    feas = rng.random((t_n, 8)) > 0.15
    diss = np.where(rng.random((t_n, 8)) > 0.9, 3.0, 0.0)
    regen = np.where(chem < 0, rng.integers(0, 2, size=(t_n, 8)) * -chem, 0.0)  # all or none of the charge
    pair_fuel = fuel[:, None, :] * (1 + rng.uniform(0, 0.3, size=(t_n, 8, 8))) if pair else None
    return make(fuel, chem, feas, diss, regen, pair_fuel)


# --------------------------------------------------------------------------------------- brute force
@pytest.mark.parametrize("seed", range(12))
def test_dp_equals_brute_force_on_exact_grid(seed: int, backend: str) -> None:
    # ΔSoC ∈ {0, ±0.05, ±0.1}: on the 0.05 grid the interpolation is exact, so DP = enumeration of 8^4
    # sequences to round-off (tolerance 1e-9 €, sums of a dozen terms of ≤ 100 €).
    rng = np.random.default_rng(seed)
    o = random_case(rng, 4, 0.05, 2.0, pair=seed % 2 == 1)
    soc0 = [0.2, 0.5, 0.85, 1.0, 0.55, 0.9][seed % 6]  # near the window edges and the 0.5 / 0.85 thresholds
    expected, _ = brute_force(o, 2.0, soc0, start_g=1.5)
    r = solve_dp(o, 2.0, PRICES, soc_step=0.05, soc_initial=soc0, start_fuel_g=1.5, settings=SETTINGS, backend=backend)
    if not np.isfinite(expected):
        assert not r.feasible
        return
    assert r.feasible
    assert r.cost_to_go_eur == pytest.approx(expected, abs=1e-9)
    assert r.j_control_eur == pytest.approx(expected, abs=1e-9)
    assert r.forward_corrections == 0


@pytest.mark.parametrize("seed", range(6))
def test_dp_charge_sustaining_equals_brute_force(seed: int, backend: str) -> None:
    # Terminal constraint |SoC_T − SoC_0| ≤ one grid step (0.05), checked against the same enumeration.
    rng = np.random.default_rng(100 + seed)
    o = random_case(rng, 4, 0.05, 1.0)
    expected, _ = brute_force(o, 1.0, 0.6, start_g=0.8, sustain_tol=0.05)
    r = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.6, start_fuel_g=0.8, charge_sustaining=True,
                 terminal_soc_tol=0.05, settings=SETTINGS, backend=backend)  # fmt: skip
    if not np.isfinite(expected):
        assert not r.feasible
        return
    assert r.j_control_eur == pytest.approx(expected, abs=1e-9)
    assert abs(r.soc[-1] - 0.6) <= 0.05 + 1e-9


def test_charge_sustaining_returns_to_the_start_soc(backend: str) -> None:
    # Every step: electric discharges 0.01 kWh (E = 1 kWh) for free, u1 = 2 charges 0.01 kWh for 1 g.
    # Free end: charging is worth 0.01 × 0.329 = 0.00329 € against 1 g = 0.00102 €, so the DP charges all
    # 6 steps (SoC 0.6 → 0.66). Soft charge-sustaining (10 €/kWh × |ΔSoC|): it ends at 0.6 (3 up, 3 down).
    chem = np.tile([0.01, 0.01, -0.01, -0.01, 0.0, 0.0, 0.0, 0.0], (6, 1))
    fuel = np.tile([0.0, 0.0, 1.0, 1.0, 9.0, 9.0, 9.0, 9.0], (6, 1))
    free = solve_dp(make(fuel, chem), 1.0, PRICES, soc_step=0.01, soc_initial=0.6, settings=SETTINGS, backend=backend)
    held = solve_dp(make(fuel, chem), 1.0, PRICES, soc_step=0.01, soc_initial=0.6, charge_sustaining=True,
                    terminal_penalty_eur_per_kwh=10.0, settings=SETTINGS, backend=backend)  # fmt: skip
    hard = solve_dp(make(fuel, chem), 1.0, PRICES, soc_step=0.01, soc_initial=0.6, charge_sustaining=True,
                    settings=SETTINGS, backend=backend)  # fmt: skip
    assert free.soc[-1] == pytest.approx(0.66)
    assert held.soc[-1] == pytest.approx(0.6) and held.penalty_eur == pytest.approx(0.0, abs=1e-12)
    # hard form, tolerance one grid step (0.59 … 0.61): six ±0.01 steps give an even number of hundredths,
    # and 0.61 would need a u1 = 4 step (9 g = 0.0092 € > the 0.0023 € a charging step saves): it ends at 0.6
    assert hard.soc[-1] == pytest.approx(0.6)


@pytest.mark.parametrize("seed", range(4))
def test_finer_grids_keep_the_exact_optimum(seed: int, backend: str) -> None:
    # ΔSoC multiples of 0.05 are multiples of every finer step too: every grid is exact, so refining the grid
    # must give the same optimum (tolerance 1e-9 €).
    rng = np.random.default_rng(200 + seed)
    o = random_case(rng, 4, 0.05, 1.0)
    expected, _ = brute_force(o, 1.0, 0.85, start_g=1.0)
    for step in (0.05, 0.01, 0.005, 0.001):
        r = solve_dp(o, 1.0, PRICES, soc_step=step, soc_initial=0.85, start_fuel_g=1.0,
                     settings=SETTINGS, backend=backend)  # fmt: skip
        assert r.j_control_eur == pytest.approx(expected, abs=1e-9), step


@pytest.mark.parametrize("seed", range(6))
def test_off_grid_problems_admissible_and_converging(seed: int, backend: str) -> None:
    # ΔSoC arbitrary (off-grid). The forward trajectory is simulated exactly, so its cost is that of an
    # admissible sequence: never below the enumerated optimum J*. Its excess over J* is the interpolation
    # error; we test the bound excess ≤ 2 T h E_bat · 0.329 €/kWh (+1e-9), i.e. twice the largest change of
    # the electricity term over one grid cell per step, on problems that stay clear of the SoC-dependent
    # penalties (start 0.7, |ΔSoC| ≤ 0.03 per step, T = 4: SoC stays in (0.58, 0.82)).
    rng = np.random.default_rng(300 + seed)
    t_n, e_kwh = 4, 1.0
    chem = rng.uniform(-0.03, 0.03, size=(t_n, 8)) * e_kwh
    fuel = np.where(CONTROL_U1 == 1, 0.0, rng.uniform(0.5, 5.0, size=(t_n, 8)))
    o = make(fuel, chem, rng.random((t_n, 8)) > 0.2)
    j_star, _ = brute_force(o, e_kwh, 0.7, start_g=1.0)
    for step in (0.05, 0.01, 0.001):
        r = solve_dp(o, e_kwh, PRICES, soc_step=step, soc_initial=0.7, start_fuel_g=1.0,
                     settings=SETTINGS, backend=backend)  # fmt: skip
        bound = 2 * t_n * step * e_kwh * PRICES.battery_eur_per_kwh
        assert j_star - 1e-9 <= r.j_control_eur <= j_star + bound + 1e-9, step


# ------------------------------------------------------------------------------- constructed penalties
def two_step(chem_row, fuel_row=None, **kw):  # type: ignore[no-untyped-def]
    """Two identical steps with the given per-control battery energy and fuel."""
    chem = np.array([chem_row, chem_row], float)
    fuel = np.array([fuel_row, fuel_row], float) if fuel_row is not None else np.zeros((2, 8))
    return make(fuel, chem, **kw)


def test_infeasible_control_is_never_used(backend: str) -> None:
    # All-electric (c = 0) is free of fuel but marked infeasible; the DP must pay for fuel instead.
    fuel = [0.0, 9.0, 2.0, 9.0, 9.0, 9.0, 9.0, 9.0]
    feas = np.ones((2, 8), bool)
    feas[:, 0] = feas[:, 1] = False
    r = solve_dp(two_step([0.0] * 8, fuel, feas=feas), 10.0, PRICES, soc_step=0.05, soc_initial=0.8,
                 settings=SETTINGS, backend=backend)  # fmt: skip
    assert list(r.u1) == [2, 2] and list(r.u2) == [0, 0]
    # 2 steps × 2 g × 0.87/850 €/g = 0.0040941 €
    assert r.fuel_eur == pytest.approx(4.0 * 0.87 / 850.0, rel=1e-12)


def test_soc_window_is_a_hard_limit(backend: str) -> None:
    # From SoC 0.2 with E = 1 kWh, discharging 0.05 kWh per step for 2 steps would end at 0.1 < 0.15:
    # the DP must use the ICE control once although it costs more: 30 g = 0.0307 € against
    # 0.05 kWh × 0.329 €/kWh = 0.0165 € for the electric step.
    chem = [0.05, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    fuel = [0.0, 0.0, 30.0, 30.0, 30.0, 30.0, 30.0, 30.0]
    r = solve_dp(two_step(chem, fuel), 1.0, PRICES, soc_step=0.05, soc_initial=0.2, settings=SETTINGS, backend=backend)
    assert r.feasible and r.soc.min() >= 0.15 - 1e-12
    assert (r.u1 != 1).sum() == 1
    # every control discharging below the window: no admissible sequence
    r2 = solve_dp(two_step([0.05] * 8), 1.0, PRICES, soc_step=0.05, soc_initial=0.2, settings=SETTINGS, backend=backend)
    assert not r2.feasible and r2.j_control_eur == np.inf


def test_infeasibility_does_not_creep_on_a_coarse_grid(backend: str) -> None:
    # 300 steps that all discharge 1e-4 of the SoC from SoC 1 (total 0.03): trivially feasible. A plain
    # interpolating DP with ∞ at infeasible grid points loses one 0.05-cell per step and fails; the band of
    # the boundary-line treatment keeps it feasible.
    t_n = 300
    chem = np.full((t_n, 8), 1e-4)
    r = solve_dp(make(np.zeros((t_n, 8)), chem), 1.0, PRICES, soc_step=0.05, soc_initial=0.18,
                 settings=SETTINGS, backend=backend)  # fmt: skip
    # 0.18 − 300 × 1e-4 = 0.15: exactly at the window edge, still admissible
    assert r.feasible and r.soc[-1] == pytest.approx(0.15, abs=1e-9)


def test_dissipation_penalty(backend: str) -> None:
    # u1 = 2 charges but dissipates (2C limit reached): 100 € per 1-s step unless avoided.
    chem = [0.0, 0.0, -0.01, -0.01, 0.0, 0.0, 0.0, 0.0]
    diss = np.zeros((2, 8))
    diss[:, 2:4] = 5.0
    feas = np.zeros((2, 8), bool)
    feas[:, 2:4] = True  # only the dissipating control is possible
    r = solve_dp(two_step(chem, feas=feas, diss=diss), 1.0, PRICES, soc_step=0.01, soc_initial=0.5,
                 settings=SETTINGS, backend=backend)  # fmt: skip
    assert r.penalty_eur == pytest.approx(200.0)
    feas[:, 6:8] = True  # u1 = 4 without dissipation becomes possible and is taken
    r = solve_dp(two_step(chem, feas=feas, diss=diss), 1.0, PRICES, soc_step=0.01, soc_initial=0.5,
                 settings=SETTINGS, backend=backend)  # fmt: skip
    assert r.penalty_eur == 0.0 and set(r.u1) == {4}


def test_all_electric_below_half_soc_is_penalised(backend: str) -> None:
    # u1 = 1 costs nothing but 0.01 €/s below SoC 0.5; u1 = 4 burns 5 g (0.00512 €) per step.
    # At SoC 0.45 the DP prefers u1 = 4 (0.00512 < 0.01); at SoC 0.55 it stays electric.
    fuel = [0.0, 0.0, 50.0, 50.0, 50.0, 50.0, 5.0, 5.0]
    r_low = solve_dp(two_step([0.0] * 8, fuel), 1.0, PRICES, soc_step=0.05, soc_initial=0.45,
                     settings=SETTINGS, backend=backend)  # fmt: skip
    r_high = solve_dp(two_step([0.0] * 8, fuel), 1.0, PRICES, soc_step=0.05, soc_initial=0.55,
                      settings=SETTINGS, backend=backend)  # fmt: skip
    assert set(r_low.u1) == {4} and set(r_high.u1) == {1}
    # forcing electric at 0.45: 2 steps × 0.01 € of penalty
    feas = np.zeros((2, 8), bool)
    feas[:, 0] = True
    r = solve_dp(two_step([0.0] * 8, feas=feas), 1.0, PRICES, soc_step=0.05, soc_initial=0.45,
                 settings=SETTINGS, backend=backend)  # fmt: skip
    assert r.penalty_eur == pytest.approx(0.02)


def test_regeneration_only_below_085(backend: str) -> None:
    # A braking step recovers 0.05 kWh (E = 1 kWh) under every control: it charges at SoC 0.8, not at 0.9.
    chem = np.full((1, 8), -0.05)
    o = make(np.zeros((1, 8)), chem, regen=np.full((1, 8), 0.05))
    low = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.8, settings=SETTINGS, backend=backend)
    high = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.9, settings=SETTINGS, backend=backend)
    assert low.soc[-1] == pytest.approx(0.85) and high.soc[-1] == pytest.approx(0.9)
    # the recovered 0.05 kWh is credited at the grid value: −0.05 × 0.32913 €/kWh
    assert low.electricity_eur == pytest.approx(-0.05 * PRICES.battery_eur_per_kwh)
    assert high.electricity_eur == 0.0


def test_drivability_and_ice_start_are_exact(backend: str) -> None:
    # Step 0 must be electric (others infeasible), step 1 must be u1 = 4 in the work gear: one switch
    # Δu1 = 3, Δu2 = 1 → 9 × 1e-3 + 1e-6 €, and one ICE start of 2 g.
    feas = np.zeros((2, 8), bool)
    feas[0, 0] = True  # u1 = 1, road
    feas[1, 7] = True  # u1 = 4, work
    o = make(np.zeros((2, 8)), np.zeros((2, 8)), feas=feas)
    r = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.8, start_fuel_g=2.0, settings=SETTINGS, backend=backend)
    assert r.drivability_eur == pytest.approx(9e-3 + 1e-6, rel=1e-12)
    assert r.ice_starts == 1 and r.fuel_g.sum() == pytest.approx(2.0)


def test_dp_prices_from_parameters() -> None:
    # (0.26 + 265 g/kWh × 87 €/t × 1e-6 t/g) / 0.86 = (0.26 + 0.023055) / 0.86 = 0.329134 €/kWh
    p = dp_prices(
        {
            "fuel_cost_eur_per_l": 0.87,
            "electricity_cost_eur_per_kwh": 0.26,
            "grid_emission_factor_g_per_kwh": 265,
            "white_certificate_cost_eur_per_t": 87,
            "grid_charge_efficiency": 0.86,
            "diesel_density_kg_per_l": 0.85,
            "drivability_beta1_eur": 1e-3,
            "drivability_beta2_eur": 1e-6,
        }
    )
    assert p.battery_eur_per_kwh == pytest.approx(0.329134, abs=1e-6)
    assert p.fuel_eur_per_g == pytest.approx(0.87 / 850.0)


def test_soc_grid_rejects_bad_steps() -> None:
    assert soc_grid(0.05).size == 18 and soc_grid(0.001).size == 851
    with pytest.raises(ValueError):
        soc_grid(0.03)  # 0.85 / 0.03 is not an integer
    with pytest.raises(ValueError):
        soc_grid(0.0005)


def test_policy_mode_equals_stored_values_mode(backend: str) -> None:
    # With no memory for the cost table the forward pass uses the int8 policy of the nearest grid point; on an
    # exact-grid problem the trajectory stays on the grid, so both modes give the brute-force optimum.
    rng = np.random.default_rng(7)
    o = random_case(rng, 4, 0.05, 1.0)
    expected, _ = brute_force(o, 1.0, 0.85, start_g=1.0)
    a = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.85, start_fuel_g=1.0, settings=SETTINGS, backend=backend)
    b = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.85, start_fuel_g=1.0, settings=SETTINGS, backend=backend,
                 max_store_mb=0.0)  # fmt: skip
    assert a.j_control_eur == pytest.approx(expected, abs=1e-9)
    assert b.j_control_eur == pytest.approx(expected, abs=1e-9)


@dataclass(frozen=True)
class NoRegenOutcomes(Outcomes):
    """Outcomes carrying the model's explicit SoC ≥ 0.85 variants."""

    battery_chem_no_regen_kwh: np.ndarray = None  # type: ignore[assignment]
    feasible_no_regen: np.ndarray = None  # type: ignore[assignment]


def test_no_regen_variant_is_used_at_high_soc(backend: str) -> None:
    # One step. Control 0 is feasible with regeneration (charges 0.05 kWh) but not without (say the
    # discharge would then exceed 5C); control 6 (u1 = 4) costs 2 g in both. At SoC 0.8 the DP charges with
    # control 0 for free; at SoC 0.9 control 0 is infeasible and it must burn the 2 g.
    t_n = 1
    base = make(np.tile([0.0, 9, 9, 9, 9, 9, 2.0, 9], (t_n, 1)), np.zeros((t_n, 8)))
    chem = np.zeros((t_n, 8))
    chem[0, 0] = -0.05
    feas_nr = np.ones((t_n, 8), bool)
    feas_nr[0, 0] = False
    o = NoRegenOutcomes(base.fuel_g, flat(chem), base.feasible, base.dissipated_kw, base.ice_on,
                        flat(np.zeros((t_n, 8))), 1.0, flat(np.zeros((t_n, 8))), flat(feas_nr))  # fmt: skip
    low = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.8, settings=SETTINGS, backend=backend)
    high = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.9, settings=SETTINGS, backend=backend)
    assert list(low.u1) == [1] and low.soc[-1] == pytest.approx(0.85)
    assert list(high.u1) == [4] and high.fuel_g.sum() == pytest.approx(2.0)


# ---------------------------------------------------------- compiled kernels against the numpy reference
MODEL_PARAMS = load_parameters()
#: (ICE kW, generator kW, battery kWh, gear ratio): the bench configuration, a small battery that the
#: atomizer drains (the band's lower edge is active), a larger ICE with corrections under charge sustaining.
AGREEMENT_CONFIGS = ((50.0, 50.0, 40.0, 0.25), (40.0, 40.0, 20.0, 0.2), (60.0, 60.0, 20.0, 0.3))


@pytest.fixture(scope="module")
def heavy_outcomes() -> dict[tuple[float, ...], tuple[ControlOutcomes, float]]:
    """Model outcomes and ICE start fuel [g] of every agreement configuration on 600 s of the generated day.

    Steps 12 400 … 12 999 of seed 2024: the end of the grape-harvester run, a rest, then the atomizer
    (≈ 33 kW): regeneration, ICE starts, both band edges and the 0.5 / 0.85 thresholds all occur.
    """
    day = generate_vineyard_day(2024, MODEL_PARAMS)
    a, b = 12_400, 13_000
    cycle = DutyCycle(day.time_s[a:b] - day.time_s[a], day.speed_m_s[a:b], day.traction_kw[a:b],
                      day.pto_kw[a:b], day.hydraulic_kw[a:b], day.operation[a:b], day.dt_s)  # fmt: skip
    out = {}
    for sizes in AGREEMENT_CONFIGS:
        config = SeriesHybridConfig(*sizes)
        out[sizes] = (control_outcomes(config, cycle, MODEL_PARAMS), ice_start_fuel_g(config, MODEL_PARAMS))
    return out


def solve_both(outcomes: ControlOutcomes, battery_kwh: float, **kw: object) -> tuple[DPResult, DPResult]:
    """The same problem on the numpy reference and on the compiled kernels."""
    ref = solve_dp(outcomes, battery_kwh, MODEL_PARAMS, backend="numpy", **kw)
    fast = solve_dp(outcomes, battery_kwh, MODEL_PARAMS, backend="numba", **kw)
    return ref, fast


def assert_same_solution(ref: DPResult, fast: DPResult) -> None:
    # The kernels do the same IEEE-754 operations in the same order as the numpy path (no fastmath, no
    # fused multiply-add, first index on argmin ties), so the numbers are in fact identical; the tolerances
    # are the acceptance criteria: 1e-9 € on the costs, exact controls, SoC to 1e-12.
    assert fast.feasible == ref.feasible
    if not ref.feasible:
        return
    assert fast.j_control_eur == pytest.approx(ref.j_control_eur, abs=1e-9)
    assert fast.cost_to_go_eur == pytest.approx(ref.cost_to_go_eur, abs=1e-9)
    np.testing.assert_array_equal(fast.u1, ref.u1)
    np.testing.assert_array_equal(fast.u2, ref.u2)
    np.testing.assert_allclose(fast.soc, ref.soc, rtol=0.0, atol=1e-12)
    assert fast.forward_corrections == ref.forward_corrections


@pytest.mark.parametrize("max_store_mb", [200.0, 0.0], ids=["stored-costs", "int8-policy"])
@pytest.mark.parametrize("soc_step", [0.05, 0.01, 0.001])
@pytest.mark.parametrize("sizes", AGREEMENT_CONFIGS, ids=lambda s: "-".join(f"{v:g}" for v in s))
def test_numba_equals_numpy_free_end(
    heavy_outcomes: dict, sizes: tuple[float, ...], soc_step: float, max_store_mb: float
) -> None:
    # From SoC 1 (the PE2024 start): the regeneration region and the free final SoC.
    outcomes, start_g = heavy_outcomes[sizes]
    ref, fast = solve_both(outcomes, sizes[2], soc_step=soc_step, start_fuel_g=start_g, max_store_mb=max_store_mb)
    assert ref.feasible  # every configuration here can drive the slice; otherwise the comparison is empty
    assert_same_solution(ref, fast)


@pytest.mark.parametrize("max_store_mb", [200.0, 0.0], ids=["stored-costs", "int8-policy"])
@pytest.mark.parametrize("soc_step", [0.05, 0.01, 0.001])
def test_numba_equals_numpy_charge_sustaining(heavy_outcomes: dict, soc_step: float, max_store_mb: float) -> None:
    # Hard end window SoC 0.5 ± one grid step for 60/60/20: the trajectory rides the band edges, so the
    # forward corrections (both the W-ranked and the immediate-cost form) are exercised; and the soft form.
    sizes = (60.0, 60.0, 20.0, 0.3)
    outcomes, start_g = heavy_outcomes[sizes]
    ref, fast = solve_both(outcomes, sizes[2], soc_step=soc_step, start_fuel_g=start_g, max_store_mb=max_store_mb,
                           soc_initial=0.5, charge_sustaining=True)  # fmt: skip
    assert ref.feasible and abs(ref.soc[-1] - 0.5) <= soc_step + 1e-9
    assert_same_solution(ref, fast)
    ref, fast = solve_both(outcomes, sizes[2], soc_step=soc_step, start_fuel_g=start_g, max_store_mb=max_store_mb,
                           soc_initial=0.6, charge_sustaining=True, terminal_penalty_eur_per_kwh=1.0)  # fmt: skip
    assert_same_solution(ref, fast)


@pytest.mark.parametrize("window", [(0.15, 1.0), (0.49, 0.51), (0.86, 0.9)], ids=["free", "low", "high"])
def test_feasible_band_is_the_same_on_both_backends(heavy_outcomes: dict, window: tuple[float, float]) -> None:
    # The end windows 0.49–0.51 and 0.86–0.9 put one band edge on the other side of the regeneration limit
    # (0.85), which takes the region-by-region recursion (compiled on the numba backend); the free end takes
    # the closed form on both. Same operations in the same order: the bands must be identical.
    sizes = (60.0, 60.0, 20.0, 0.3)
    outcomes, _ = heavy_outcomes[sizes]
    arr = _outcome_arrays(outcomes)
    d_lo, d_hi = -arr["battery_chem_kwh"] / sizes[2], -arr["battery_chem_hi_kwh"] / sizes[2]
    bands = [_feasible_band(d_lo, d_hi, arr["feasible"], arr["feasible_hi"], *window, SETTINGS, b) for b in BACKENDS]
    assert bands[0] is not None and bands[1] is not None
    np.testing.assert_array_equal(bands[0][0], bands[1][0])
    np.testing.assert_array_equal(bands[0][1], bands[1][1])


def test_forward_corrections_occur_in_the_agreement_cases(heavy_outcomes: dict) -> None:
    # Guard of the test above: it must exercise the correction branch of the forward kernel in both modes
    # (counted on the reference when this test was written: 126 with stored costs, 61 with the policy).
    sizes = (60.0, 60.0, 20.0, 0.3)
    outcomes, start_g = heavy_outcomes[sizes]
    for max_store_mb in (200.0, 0.0):
        r = solve_dp(outcomes, sizes[2], MODEL_PARAMS, soc_step=0.01, start_fuel_g=start_g, soc_initial=0.5,
                     charge_sustaining=True, max_store_mb=max_store_mb, backend="numpy")  # fmt: skip
        assert r.forward_corrections > 0, max_store_mb


@pytest.mark.parametrize("max_store_mb", [200.0, 0.0], ids=["stored-costs", "int8-policy"])
def test_ties_go_to_the_first_control(backend: str, max_store_mb: float) -> None:
    # Every control is free and keeps the SoC (0.8, above the 0.5 penalty): all 8 tie at step 0 and staying
    # is free afterwards, so the first index wins every argmin (numpy.argmin's rule): u1 = 1, road, always.
    o = make(np.zeros((3, 8)), np.zeros((3, 8)))
    r = solve_dp(o, 1.0, PRICES, soc_step=0.05, soc_initial=0.8, settings=SETTINGS, max_store_mb=max_store_mb,
                 backend=backend)  # fmt: skip
    assert list(r.u1) == [1, 1, 1] and list(r.u2) == [0, 0, 0] and r.j_control_eur == 0.0


def test_unknown_backend_is_refused() -> None:
    o = make(np.zeros((1, 8)), np.zeros((1, 8)))
    with pytest.raises(ValueError, match="backend"):
        solve_dp(o, 1.0, PRICES, soc_step=0.05, settings=SETTINGS, backend="cython")
