"""The generated vineyard day against PE2024 Table 4 / Table 5 (SPEC §12.4) and the cycle CSV format."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from fleetsim.exceptions import DataError
from fleetsim.powertrain.series_hybrid.duty_cycle import (
    conventional_fuel_l,
    generate_vineyard_day,
    load_table4,
    read_duty_cycle_csv,
    write_duty_cycle_csv,
)
from fleetsim.powertrain.series_hybrid.model import SeriesHybridConfig, control_outcomes, load_parameters

PARAMS = load_parameters()
TABLE = load_table4()
DAY = generate_vineyard_day(seed=7, params=PARAMS)
RHO, HV, ETA = 0.85, 44.0, 0.25  # Table 5


def blocks(cycle):
    """(label, start, stop) of every run of equal operation labels."""
    op = cycle.operation
    edges = np.flatnonzero(op[1:] != op[:-1]) + 1
    starts = np.concatenate([[0], edges])
    stops = np.concatenate([edges, [op.size]])
    return [(op[a], a, b) for a, b in zip(starts, stops)]


def test_day_structure_and_duration():
    runs = blocks(DAY)
    labels = [r[0] for r in runs]
    # 20 s rest, then 10 operation blocks each followed by 120 s of rest
    assert labels[0] == "rest" and runs[0][2] - runs[0][1] == 20
    work = labels[1::2]
    assert labels[2::2] == ["rest"] * 10
    assert all(b - a == 120 for lab, a, b in runs[2::2])
    assert sorted(work[:4]) == ["grape_harvester", "plant_lifting_plough", "transport", "tying"]
    assert work[4:] == ["atomizer"] * 4 + ["weeder"] * 2
    # 20 + (4359 + 152 + 3317 + 4303) + (4 × 1593 + 2 × 4370) + 10 × 120 = 28 463 s = 7.91 h (PE2024: 7.92 h)
    assert len(DAY) == 28_463
    assert DAY.duration_s / 3600 == pytest.approx(7.92, abs=0.02)


def test_block_statistics_match_table4():
    for label, a, b in blocks(DAY):
        if label == "rest":
            assert not DAY.total_kw[a:b].any() and not DAY.speed_m_s[a:b].any()
            continue
        spec = TABLE[label]
        sl = slice(a, b)
        assert b - a == spec.duration_s
        # means and the peak are imposed exactly by construction; 1e-6 kW covers floating-point rounding
        assert DAY.traction_kw[sl].mean() == pytest.approx(spec.traction_kw_mean, abs=1e-6)
        assert DAY.pto_kw[sl].mean() == pytest.approx(spec.pto_kw_mean, abs=1e-6)
        assert DAY.speed_m_s[sl].mean() * 3.6 == pytest.approx(spec.speed_kmh_mean, abs=1e-6)
        assert DAY.total_kw[sl].max() == pytest.approx(spec.system_kw_max, abs=1e-6)
        assert DAY.hydraulic_kw[sl].mean() == pytest.approx(spec.hydraulic_kw_mean(RHO, HV, ETA), abs=1e-6)
        assert DAY.speed_m_s[sl].min() > 0.0  # never at standstill while working (the EM needs speed)


def test_hydraulic_residual_by_hand():
    # grape harvester: 7.63 L × 0.85 × 44 MJ/kg × 0.25 / 4359 s = 71.34 MJ / 4359 s = 16.366 kW − 2 − 10 = 4.366 kW
    assert TABLE["grape_harvester"].hydraulic_kw_mean(RHO, HV, ETA) == pytest.approx(4.366, abs=1e-3)
    # tying: 1.72 × 9.35 MJ / 3317 s = 4.848 kW − (−0.1) = 4.948 kW
    assert TABLE["tying"].hydraulic_kw_mean(RHO, HV, ETA) == pytest.approx(4.948, abs=1e-3)
    # atomizer: 5.06 × 9.35 MJ / 1593 s = 29.70 kW < 9 + 24 → clipped to 0; implied η = 33 × 1593 / 47.311 MJ = 0.2777
    atomizer = TABLE["atomizer"]
    assert atomizer.hydraulic_kw_mean(RHO, HV, ETA) == 0.0
    assert atomizer.conventional_efficiency(RHO, HV, ETA) == pytest.approx(0.2777, abs=1e-4)


def test_conventional_fuel_is_58_31_l():
    # Σ of Table 4's fuels over the day: 7.63 + 0.23 + 4.49 + 1.72 + 4 × 5.06 + 2 × 12.00 = 58.31 L
    assert conventional_fuel_l(DAY, PARAMS) == pytest.approx(58.31, abs=1e-6)
    # the four operations with a non-negative residual honour it at η_PW-t = 0.25 exactly:
    for name in ("grape_harvester", "transport", "tying", "plant_lifting_plough"):
        mask = DAY.operation == name
        fuel = DAY.total_kw[mask].sum() / (RHO * HV * 1000 * ETA)
        assert fuel == pytest.approx(TABLE[name].fuel_l, abs=1e-9)


def test_seeded_determinism_and_order():
    again = generate_vineyard_day(seed=7, params=PARAMS)
    for name in ("speed_m_s", "traction_kw", "pto_kw", "hydraulic_kw"):
        assert np.array_equal(getattr(DAY, name), getattr(again, name))
    assert np.array_equal(DAY.operation, again.operation)
    other = generate_vineyard_day(seed=8, params=PARAMS)
    assert not np.array_equal(DAY.traction_kw, other.traction_kw)
    orders = {tuple(r[0] for r in blocks(generate_vineyard_day(seed=s, params=PARAMS))[1:9:2]) for s in range(6)}
    assert len(orders) > 1  # the light-medium order is random across seeds


def test_every_step_drivable_by_the_reference_em():
    # all-electric with a big battery: every step must be feasible in at least one gear (else the cycle
    # itself, not the sizing, would make configurations infeasible)
    out = control_outcomes(SeriesHybridConfig(55.0, 55.0, 80.0, 0.25), DAY, PARAMS)
    assert out.feasible[:, 0, :].any(axis=1).all()


def test_csv_round_trip(tmp_path):
    path = write_duty_cycle_csv(DAY, tmp_path / "day.csv")
    back = read_duty_cycle_csv(path)
    assert len(back) == len(DAY) and back.dt_s == 1.0
    # written with 10 significant digits
    assert np.allclose(back.traction_kw, DAY.traction_kw, rtol=1e-9, atol=1e-9)
    assert np.array_equal(back.operation, DAY.operation)


def test_csv_missing_column_names_file_and_column(tmp_path):
    path = tmp_path / "bad.csv"
    pd.DataFrame({"time_s": [0, 1], "speed_m_s": [1, 1], "traction_kw": [1, 1], "pto_kw": [0, 0],
                  "operation": ["a", "a"]}).to_csv(path, index=False)
    with pytest.raises(DataError) as info:
        read_duty_cycle_csv(path)
    assert "hydraulic_kw" in str(info.value) and "bad.csv" in str(info.value)


def test_csv_negative_speed_is_rejected(tmp_path):
    path = tmp_path / "neg.csv"
    pd.DataFrame({"time_s": [0, 1], "speed_m_s": [1, -1], "traction_kw": [1, 1], "pto_kw": [0, 0],
                  "hydraulic_kw": [0, 0], "operation": ["a", "a"]}).to_csv(path, index=False)
    with pytest.raises(DataError, match="speed_m_s"):
        read_duty_cycle_csv(path)
