"""The vineyard working day of PE2024 §2 (Table 4, Table 5), generated because the measured loads are confidential.

SPEC §12.4. Per operation of Table 4 a seeded 1-s series of vehicle speed, traction, PTO and hydraulic power
with Table 4's duration, mean speed, mean traction and PTO power and peak system power. The mean hydraulic
(auxiliary) power is what makes the mean system power equal fuel · ρ · HV · η_PW-t / duration (Table 5), clipped
at 0: for the atomizer and the weeder Table 4's traction + PTO alone already exceed that power, so their
hydraulic power is 0 and the measured fuel implies a conventional efficiency above 0.25
(:attr:`OperationSpec.conventional_efficiency`). How the series are built: ``data/duty_cycles/README.md``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np
from numpy.typing import NDArray

from fleetsim.exceptions import DataError
from fleetsim.physics.noise import ar1_standardised
from fleetsim.powertrain.series_hybrid.cycle_files import CYCLE_COLUMNS, read_duty_cycle_csv, write_duty_cycle_csv
from fleetsim.powertrain.series_hybrid.model import DutyCycle, SeriesHybridParameters, default_parameters
from fleetsim.refdata.table4 import (
    DEFAULT_TABLE4_PATH,
    HEAVY_PART,
    LIGHT_MEDIUM_PART,
    OperationSpec,
    load_table4,
)

__all__ = [
    "CYCLE_COLUMNS",
    "DEFAULT_TABLE4_PATH",
    "HEAVY_PART",
    "LIGHT_MEDIUM_PART",
    "REST_LABEL",
    "OperationSpec",
    "conventional_fuel_l",
    "day_plan",
    "generate_operation",
    "generate_vineyard_day",
    "load_table4",
    "read_duty_cycle_csv",
    "write_duty_cycle_csv",
]

REST_LABEL = "rest"


def day_plan(seed: int, params: SeriesHybridParameters, table: dict[str, OperationSpec]) -> list[str]:
    """The day's sequence of operation blocks (SPEC §12.4): light-medium part in a seeded random order, then
    the atomizer cycles, then the weeder cycles. Rests are not listed (they are added around each block).
    """
    light = sorted(name for name, spec in table.items() if spec.part == LIGHT_MEDIUM_PART)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0]))
    order = [light[i] for i in rng.permutation(len(light))]
    heavy = ["atomizer"] * int(params.cycle_heavy_atomizer_cycles) + ["weeder"] * int(params.cycle_heavy_weeder_cycles)
    return order + heavy


def _positive_shape(z: NDArray[np.float64], cv: float) -> NDArray[np.float64]:
    """Positive series of sample mean exactly 1 and coefficient of variation ≈ cv (lognormal) [-]."""
    s = np.exp(cv * z)
    return s / s.mean()


def generate_operation(
    spec: OperationSpec, params: SeriesHybridParameters, rng: np.random.Generator, dt_s: float = 1.0
) -> dict[str, NDArray[np.float64]]:
    """One operation's 1-s series (SPEC §12.4).

    Parameters
    ----------
    spec : OperationSpec
        The Table 4 row.
    params : SeriesHybridParameters
        Fuel properties (Table 5) and the ``cycle_*`` generator settings.
    rng : numpy.random.Generator
        The block's random stream.
    dt_s : float
        Step [s].

    Returns
    -------
    dict
        ``speed_m_s`` [m/s], ``traction_kw``, ``pto_kw``, ``hydraulic_kw`` [kW]; exact means (speed, traction,
        PTO, hydraulic) and exact maximum of the system power, up to rounding.
    """
    n = int(round(spec.duration_s / dt_s))
    rho, hv, eta = params.diesel_density_kg_per_l, params.diesel_heating_value_mj_per_kg, params.traditional_powertrain_efficiency
    means = {
        "traction_kw": spec.traction_kw_mean,
        "pto_kw": spec.pto_kw_mean,
        "hydraulic_kw": spec.hydraulic_kw_mean(rho, hv, eta),
    }
    v_mean = spec.speed_kmh_mean / 3.6
    tau = params.cycle_correlation_time_s
    rho_vs = params.cycle_load_speed_correlation

    z_speed = ar1_standardised(rng, n, tau, dt_s)

    def correlated() -> NDArray[np.float64]:
        z = rho_vs * z_speed + np.sqrt(1.0 - rho_vs**2) * ar1_standardised(rng, n, tau, dt_s)
        return (z - z.mean()) / z.std()

    if spec.speed_profile == "trapezoid":
        return _transport(spec, params, means, v_mean, n, rng, correlated)

    shape = np.maximum(_positive_shape(z_speed, params.cycle_speed_cv), params.cycle_min_speed_ratio)
    speed = v_mean * shape / shape.mean()
    # Fluctuations: traction additive (may go negative = braking), PTO and hydraulic multiplicative (≥ 0).
    dev = {
        "traction_kw": spec.traction_kw_sd * correlated(),
        "pto_kw": means["pto_kw"] * (_positive_shape(correlated(), spec.pto_cv) - 1.0),
        "hydraulic_kw": means["hydraulic_kw"] * (_positive_shape(correlated(), spec.hydraulic_cv) - 1.0),
    }
    total_mean = sum(means.values())
    room = params.cycle_peak_headroom * (spec.system_kw_max - total_mean)
    if room <= 0.0:
        raise DataError(DEFAULT_TABLE4_PATH, f"operation '{spec.name}'", spec.system_kw_max, "peak must exceed the mean power")
    total_dev = dev["traction_kw"] + dev["pto_kw"] + dev["hydraulic_kw"]
    factor = min(1.0, room / total_dev.max()) if total_dev.max() > 0.0 else 1.0
    series = {k: means[k] + factor * dev[k] for k in means}
    _add_peak(series, spec, params, speed, v_mean, rng)
    return {"speed_m_s": speed, **series}


def _add_peak(
    series: dict[str, NDArray[np.float64]],
    spec: OperationSpec,
    params: SeriesHybridParameters,
    speed: NDArray[np.float64],
    v_mean: float,
    rng: np.random.Generator,
    peak_index: int | None = None,
) -> None:
    """Add a raised-cosine peak to the peak channel so that max(system power) = Table 4's maximum exactly, and
    restore the channel's mean outside the peak window (in place)."""
    n = speed.size
    w = int(params.cycle_peak_half_width_s)
    if peak_index is None:
        candidates = np.flatnonzero(speed[w : n - w] >= v_mean) + w
        peak_index = int(rng.choice(candidates)) if candidates.size else n // 2
    idx = np.arange(max(peak_index - w + 1, 0), min(peak_index + w, n))
    bump = 0.5 * (1.0 + np.cos(np.pi * (idx - peak_index) / w))
    total = series["traction_kw"] + series["pto_kw"] + series["hydraulic_kw"]
    amplitude = float(np.min((spec.system_kw_max - total[idx]) / bump))
    channel = series[spec.peak_channel]
    mean = channel.mean()
    channel[idx] += amplitude * bump
    outside = np.ones(n, dtype=bool)
    outside[idx] = False
    if spec.peak_channel == "traction_kw":
        channel[outside] -= (channel.sum() - mean * n) / outside.sum()
    else:  # keep the power channel ≥ 0
        channel[outside] *= (mean * n - channel[idx].sum()) / channel[outside].sum()


def _transport(
    spec: OperationSpec,
    params: SeriesHybridParameters,
    means: dict[str, float],
    v_mean: float,
    n: int,
    rng: np.random.Generator,
    correlated: Callable[[], NDArray[np.float64]],
) -> dict[str, NDArray[np.float64]]:
    """The transport cycle: an acceleration test to the top speed, a short cruise and braking (PE2024 §2)."""
    n_acc = max(int(round(params.cycle_transport_accel_share * n)), 1)
    n_dec = max(int(round(params.cycle_transport_decel_share * n)), 1)
    n_cruise = n - n_acc - n_dec
    ramp_up = np.arange(1, n_acc + 1) / n_acc
    ramp_down = np.arange(n_dec, 0, -1) / (n_dec + 1)
    shape = np.concatenate([ramp_up, np.ones(n_cruise), ramp_down])
    speed = v_mean * shape / shape.mean()
    hydraulic = means["hydraulic_kw"] * _positive_shape(correlated(), spec.hydraulic_cv)
    # traction: constant force while accelerating (power ∝ speed, peak a at the top speed), a constant cruise
    # power c, braking −brake_ratio·a·v/v_top; a and c solve max(system) = P_max and mean(traction) = Table 4.
    peak_index = n_acc - 1
    a = spec.system_kw_max - hydraulic[peak_index] - means["pto_kw"]
    up = a * ramp_up
    down = -params.cycle_transport_brake_ratio * a * ramp_down
    c = (means["traction_kw"] * n - up.sum() - down.sum()) / n_cruise
    traction = np.concatenate([up, np.full(n_cruise, c), down])
    pto = np.full(n, means["pto_kw"])
    total = traction + pto + hydraulic
    if total.max() > spec.system_kw_max + 1e-9:  # a hydraulic fluctuation elsewhere tops the peak: cut it
        excess = np.maximum(total - spec.system_kw_max, 0.0)
        excess[peak_index] = 0.0
        hydraulic = hydraulic - excess
        hydraulic *= means["hydraulic_kw"] * n / hydraulic.sum()
    return {"speed_m_s": speed, "traction_kw": traction, "pto_kw": pto, "hydraulic_kw": hydraulic}


def generate_vineyard_day(
    seed: int,
    params: SeriesHybridParameters | None = None,
    table_path: Path | str = DEFAULT_TABLE4_PATH,
    dt_s: float = 1.0,
) -> DutyCycle:
    """Generate PE2024's 8-h vineyard day (SPEC §12.4).

    20 s rest; the light-medium part (grape harvester, transport, tying, plant-lifting plough in a seeded
    random order); the heavy part (4 atomizer then 2 weeder cycles); 2 min rest after each operation block.
    28 463 s in all with the bundled Table 4 (PE2024 rounds to 7.92 h).

    Parameters
    ----------
    seed : int
        Seed of the day (order and every block's fluctuations); the same seed gives the same day.
    params : SeriesHybridParameters, optional
        Fuel properties and ``cycle_*`` settings; the bundled file when omitted.
    table_path : path, optional
        Table 4 with the generator settings.
    dt_s : float
        Step [s].

    Returns
    -------
    DutyCycle
    """
    p = params or default_parameters()
    table = load_table4(table_path)
    plan = day_plan(seed, p, table)
    block_seeds = np.random.SeedSequence([seed, 1]).spawn(len(plan))
    parts: list[dict[str, NDArray[np.float64]]] = []
    labels: list[NDArray[np.str_]] = []

    def rest(duration_s: float) -> None:
        n = int(round(duration_s / dt_s))
        parts.append({k: np.zeros(n) for k in ("speed_m_s", "traction_kw", "pto_kw", "hydraulic_kw")})
        labels.append(np.full(n, REST_LABEL))

    rest(p.cycle_rest_start_s)
    for name, block_seed in zip(plan, block_seeds):
        block = generate_operation(table[name], p, np.random.default_rng(block_seed), dt_s)
        parts.append(block)
        labels.append(np.full(block["speed_m_s"].size, name))
        rest(p.cycle_rest_after_operation_s)
    data = {k: np.concatenate([part[k] for part in parts]) for k in parts[0]}
    n = data["speed_m_s"].size
    return DutyCycle(
        time_s=np.arange(n) * dt_s,
        speed_m_s=data["speed_m_s"],
        traction_kw=data["traction_kw"],
        pto_kw=data["pto_kw"],
        hydraulic_kw=data["hydraulic_kw"],
        operation=np.concatenate(labels),
        dt_s=dt_s,
        source=f"generate_vineyard_day(seed={seed})",
    )


def conventional_fuel_l(
    cycle: DutyCycle, params: SeriesHybridParameters | None = None, table_path: Path | str = DEFAULT_TABLE4_PATH
) -> float:
    """Fuel of the conventional tractor on a cycle, Eq. 1 / Table 5 inverted: Σ_op E_op / (ρ HV η_op) [L].

    E_op is the generated signed system energy of each operation (braking counts negative, as in the rule that
    sets the hydraulic mean); η_op is η_PW-t (0.25) except for the operations whose hydraulic power was clipped
    at 0 (:meth:`OperationSpec.conventional_efficiency`). Operations not in Table 4 (e.g. rests) use η_PW-t.
    """
    p = params or default_parameters()
    table = load_table4(table_path)
    rho, hv, eta = p.diesel_density_kg_per_l, p.diesel_heating_value_mj_per_kg, p.traditional_powertrain_efficiency
    energy_kj = cycle.total_kw * cycle.dt_s
    fuel = 0.0
    for name in np.unique(cycle.operation):
        mask = cycle.operation == name
        eta_op = table[name].conventional_efficiency(rho, hv, eta) if name in table else eta
        fuel += float(energy_kj[mask].sum()) / (rho * hv * 1000.0 * eta_op)
    return fuel
