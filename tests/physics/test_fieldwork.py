"""Field work physics (SPEC §5, L2020 Eq. 9–13, Table A.2) against the papers' own numbers and hand calculations.

Tolerances: the papers print 3 significant figures (4 for a few widths of SPEC §5), so a printed value is met
when the computed value lies within ±0.5 of its last printed digit. Hand calculations are checked to 1e-9
relative (floating point only).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fleetsim.exceptions import PhysicsError
from fleetsim.physics.fieldwork import (
    ImplementSpec,
    asae_draft_n,
    field_operation,
    field_power_kw,
    implement_power_kw,
    power_limited_width_m,
    soil_texture_factor,
    work_rate_ha_per_h,
)
from fleetsim.physics.forces import no_task_force_n, no_task_power_kw
from fleetsim.refdata.implements import LAGNELOV2020_TABLE_A2_IMPLEMENTS, LAGNELOV_MODEL_IMPLEMENTS, load_implements
from fleetsim.refdata.physics_defaults import soil_texture_factors

HAND = dict(rel=1e-9)


def printed(value: float, decimals: int) -> dict[str, float]:
    """pytest.approx keywords for a value printed with ``decimals`` decimals: ±0.5 in the last digit."""
    return dict(abs=0.5 * 10.0**-decimals + 1e-12)


@pytest.fixture(scope="module")
def model_set() -> dict[str, ImplementSpec]:
    return load_implements(LAGNELOV_MODEL_IMPLEMENTS)


@pytest.fixture(scope="module")
def table_a2() -> dict[str, ImplementSpec]:
    return load_implements(LAGNELOV2020_TABLE_A2_IMPLEMENTS)


def test_asae_draft_equation_11() -> None:
    # Cultivator, 13 tools, 10 cm, 5 km/h: (46 + 28·5) × 1 × 13 × 10 = 186 × 130 = 24 180 N
    assert asae_draft_n(46, 28, 0, 5, 1.0, 13, 10) == pytest.approx(24180.0, **HAND)
    # Plough, 1.55 m, 20 cm: (652 + 5.1·25) × 1.55 × 20 = 779.5 × 31 = 24 164.5 N; loam f_i = 0.85
    assert asae_draft_n(652, 0, 5.1, 5, 0.85, 1.55, 20) == pytest.approx(24164.5 * 0.85, **HAND)
    assert asae_draft_n(600, 0, 0, 5, 1.0, 12.3) == pytest.approx(7380.0, **HAND)


def test_field_power_adds_no_task_and_implement() -> None:
    # 5938.9 N × 5/3.6 m/s = 8.2485 kW, + 10 kW
    f = no_task_force_n(3200, 5)
    assert field_power_kw(f, 5, 10.0) == pytest.approx(f * 5 / 3.6 / 1000 + 10.0, **HAND)


# ------------------------------------------------------------------------------------------------ Table A.2


@pytest.mark.parametrize(
    "operation, width_m, rate_ha_per_h, decimals",
    [("cultivate", 2.6, 1.04, 2), ("harrow", 5, 2.0, 1), ("roll", 12.3, 4.92, 2), ("sow", 3.0, 1.2, 1),
     ("plough", 1.55, 0.62, 2), ("fertilise", 24, 9.6, 1), ("spray", 24, 9.6, 1)],
)
def test_table_a2_work_rates(table_a2: dict[str, ImplementSpec], operation: str, width_m: float,
                             rate_ha_per_h: float, decimals: int) -> None:
    # C_o = W S η / 10, e.g. cultivate 2.6 × 5 × 0.8 / 10 = 1.04 ha/h
    spec = table_a2[operation]
    assert spec.fixed_width_m == width_m
    assert work_rate_ha_per_h(width_m, 5, 0.8) == pytest.approx(width_m * 5 * 0.8 / 10, **HAND)
    op = field_operation(spec, vehicle_power_kw=50, mass_kg=3200, width_rule="fixed")
    assert op.work_rate_ha_per_h == pytest.approx(rate_ha_per_h, **printed(rate_ha_per_h, decimals))


@pytest.mark.parametrize(
    "operation, power_kw",
    # cultivate (46 + 140) × 13 tools × 10 cm = 24 180 N × 1.3889 m/s = 33.58 kW
    # harrow 2000 × 5 m = 10 000 N → 13.89 kW; sow 300 × 15 rows = 4500 N → 6.25 kW
    # plough 779.5 × 1.55 × 20 = 24 164.5 N → 33.56 kW; fertilise, spray 24 m × 17.2/24 kW/m = 17.2 kW
    [("cultivate", 33.6), ("harrow", 13.9), ("sow", 6.3), ("plough", 33.6), ("fertilise", 17.2), ("spray", 17.2)],
)
def test_table_a2_implement_powers(table_a2: dict[str, ImplementSpec], operation: str, power_kw: float) -> None:
    spec = table_a2[operation]
    assert implement_power_kw(spec, spec.fixed_width_m, 5.0, 1.0) == pytest.approx(power_kw, **printed(power_kw, 1))


def test_table_a2_roller_power_is_10_25_kw(table_a2: dict[str, ImplementSpec]) -> None:
    # 600 N/m × 12.3 m × 5/3.6 m/s = 7380 N × 1.38889 m/s = 10.25 kW. SPEC's table prints 10.2, the paper's
    # Table A.2 and SPEC §15 print 10.3: both are roundings of 10.25, so each is met within ±0.05 kW.
    power = implement_power_kw(table_a2["roll"], 12.3, 5.0, 1.0)
    assert power == pytest.approx(10.25, **HAND)
    for printed_kw in (10.2, 10.3):
        assert abs(power - printed_kw) <= 0.05 + 1e-9


def test_table_a2_fixed_widths_fit_50_kw(table_a2: dict[str, ImplementSpec]) -> None:
    # The largest field power of the printed set: cultivate 33.58 + 8.25 = 41.83 kW ≤ 50 kW.
    powers = [field_operation(s, vehicle_power_kw=50, mass_kg=3200, width_rule="fixed").field_power_kw
              for s in table_a2.values()]
    assert max(powers) == pytest.approx(33.583 + 8.2485, abs=1e-3)


def test_table_a2_tools_and_rows(table_a2: dict[str, ImplementSpec]) -> None:
    # SPEC §16: tools/rows = width / 0.2 m → 2.6 m = 13 tools, 3.0 m = 15 rows.
    assert table_a2["cultivate"].units(2.6) == pytest.approx(13.0, **HAND)
    assert table_a2["sow"].units(3.0) == pytest.approx(15.0, **HAND)
    assert table_a2["plough"].units(1.55) == pytest.approx(1.55, **HAND)


# ------------------------------------------------------------------------------------------------ power-limited set


# W, P_field, C_o at P_V = 50 kW, 3200 kg (SPEC §5), with the printed decimals of W.
POWER_LIMITED = [
    ("cultivate", 3.23, 2, 50.0, 1.29),
    ("harrow", 4.64, 2, 50.0, 1.86),
    ("fertilise", 13.40, 2, 50.0, 5.36),
    ("sow", 3.80, 2, 50.0, 1.52),
    ("roll", 12.3, 1, 18.5, 4.92),
    ("plough", 1.93, 2, 50.0, 0.77),
    ("spray", 18.22, 2, 50.0, 7.29),
]


@pytest.mark.parametrize("operation, width_m, w_decimals, field_kw, rate", POWER_LIMITED)
def test_power_limited_set_at_50_kw(model_set: dict[str, ImplementSpec], operation: str, width_m: float,
                                    w_decimals: int, field_kw: float, rate: float) -> None:
    op = field_operation(model_set[operation], vehicle_power_kw=50, mass_kg=3200, width_rule="power_limited")
    assert op.operation == operation
    assert op.width_m == pytest.approx(width_m, **printed(width_m, w_decimals))
    assert op.field_power_kw == pytest.approx(field_kw, **printed(field_kw, 1))
    assert op.work_rate_ha_per_h == pytest.approx(rate, **printed(rate, 2))
    assert op.field_power_kw == pytest.approx(op.no_task_power_kw + op.implement_power_kw, **HAND)


def test_power_limited_hand_calculation_cultivator(model_set: dict[str, ImplementSpec]) -> None:
    # per metre: 186 N/tool × 5 tools/m × 10 cm = 9300 N/m → × 1.38889 m/s = 12.917 kW/m
    # W = (50 − 8.2485) / 12.917 = 3.2324 m (< W_max 5.67 m)
    p_nt = no_task_power_kw(3200, 5)
    per_m = 186 * 5 * 10 * 5 / 3.6 / 1000
    width = power_limited_width_m(model_set["cultivate"], 50.0, p_nt, 5.0, 1.0)
    assert width == pytest.approx((50 - p_nt) / per_m, **HAND)


def test_power_limited_roller_is_capped(model_set: dict[str, ImplementSpec]) -> None:
    # (50 − 8.25) / 0.8333 kW/m = 50.1 m > W_max 12.3 m → 12.3 m, 10.25 + 8.25 = 18.5 kW
    op = field_operation(model_set["roll"], vehicle_power_kw=50, mass_kg=3200)
    assert op.width_m == 12.3
    assert op.field_power_kw < 50


def test_soil_factor_widens_soil_dependent_implements_only(model_set: dict[str, ImplementSpec]) -> None:
    # Plough on sandy loam (f_i 0.65): W = 41.75 / (21.65 × 0.65) = 2.97 m; the roller has no soil factor.
    clay = field_operation(model_set["plough"], vehicle_power_kw=50, mass_kg=3200, soil_factor=1.0)
    sand = field_operation(model_set["plough"], vehicle_power_kw=50, mass_kg=3200, soil_factor=0.65)
    assert sand.width_m == pytest.approx(clay.width_m / 0.65, **HAND)
    roll = model_set["roll"]
    assert implement_power_kw(roll, 10, 5, 0.65) == implement_power_kw(roll, 10, 5, 1.0)


def test_draft_correction_scales_implement_power(model_set: dict[str, ImplementSpec]) -> None:
    for spec in model_set.values():
        assert implement_power_kw(spec, 3.0, 5, 1.0, 1.3) == pytest.approx(
            1.3 * implement_power_kw(spec, 3.0, 5, 1.0), **HAND)


@settings(max_examples=60, deadline=None)
@given(
    vehicle_power_kw=st.floats(15.0, 200.0),
    mass_kg=st.floats(1000.0, 8000.0),
    soil_factor=st.sampled_from([0.65, 0.85, 1.0]),
    draft_correction=st.floats(0.5, 1.5),
    operation=st.sampled_from(["cultivate", "harrow", "fertilise", "sow", "roll", "plough", "spray"]),
)
def test_power_limited_width_meets_the_power_or_the_cap(
    vehicle_power_kw: float, mass_kg: float, soil_factor: float, draft_correction: float, operation: str
) -> None:
    spec = load_implements(LAGNELOV_MODEL_IMPLEMENTS)[operation]
    if no_task_power_kw(mass_kg, 5.0) >= vehicle_power_kw:
        with pytest.raises(PhysicsError):
            field_operation(spec, vehicle_power_kw=vehicle_power_kw, mass_kg=mass_kg)
        return
    op = field_operation(spec, vehicle_power_kw=vehicle_power_kw, mass_kg=mass_kg, soil_factor=soil_factor,
                         draft_correction=draft_correction)
    assert op.width_m <= spec.max_width_m
    assert op.field_power_kw <= vehicle_power_kw * (1 + 1e-9)
    if op.width_m < spec.max_width_m:
        assert op.field_power_kw == pytest.approx(vehicle_power_kw, rel=1e-9)


def test_power_limited_width_is_vectorised(model_set: dict[str, ImplementSpec]) -> None:
    p_nt = no_task_power_kw(3200, 5)
    widths = power_limited_width_m(model_set["harrow"], np.array([30.0, 50.0, 200.0]), p_nt)
    # (30 − 8.25)/9 = 2.42 m; (50 − 8.25)/9 = 4.64 m; 200 kW → capped at 10 m
    assert widths == pytest.approx([(30 - p_nt) / 9, (50 - p_nt) / 9, 10.0], **HAND)


# ------------------------------------------------------------------------------------------------ rejections


def test_fixed_rule_rejects_field_power_above_vehicle_power(table_a2: dict[str, ImplementSpec]) -> None:
    # Cultivator at 2.6 m needs 33.58 + 8.25 = 41.83 kW > 30 kW.
    with pytest.raises(PhysicsError) as err:
        field_operation(table_a2["cultivate"], vehicle_power_kw=30, mass_kg=3200, width_rule="fixed")
    message = str(err.value)
    assert "cultivate" in message and "41.83 kW" in message and "30.00 kW" in message


def test_fixed_rule_accepts_field_power_within_the_limit(table_a2: dict[str, ImplementSpec]) -> None:
    op = field_operation(table_a2["cultivate"], vehicle_power_kw=42, mass_kg=3200, width_rule="fixed")
    assert op.width_m == 2.6


def test_fixed_rule_without_listed_width_uses_max_width(model_set: dict[str, ImplementSpec]) -> None:
    op = field_operation(model_set["harrow"], vehicle_power_kw=200, mass_kg=3200, width_rule="fixed")
    assert op.width_m == 10.0 and op.implement_power_kw == pytest.approx(90.0, **HAND)


def test_unknown_width_rule(model_set: dict[str, ImplementSpec]) -> None:
    with pytest.raises(ValueError, match="power_limited, fixed"):
        field_operation(model_set["harrow"], vehicle_power_kw=50, mass_kg=3200,
                        width_rule="widest")  # type: ignore[arg-type]


def test_vehicle_that_cannot_move_itself(model_set: dict[str, ImplementSpec]) -> None:
    with pytest.raises(PhysicsError, match="harrow"):
        field_operation(model_set["harrow"], vehicle_power_kw=8.0, mass_kg=3200)


# ------------------------------------------------------------------------------------------------ defaults


def test_soil_texture_factors() -> None:
    factors = soil_texture_factors()
    assert soil_texture_factor("clay_loam", factors) == 1.0
    assert soil_texture_factor("Clay loam", factors) == 1.0
    assert soil_texture_factor("Clay-Loam", factors) == 1.0
    assert soil_texture_factor("loam", factors) == 0.85
    assert soil_texture_factor("sandy loam", factors) == 0.65
    with pytest.raises(KeyError, match="clay_loam"):
        soil_texture_factor("peat", factors)
