"""B2022's duty cycles (issue 14, part 3): generated from data/parallel_hybrid/tractors.yaml with the printed mean
powers exactly, under the engine's full-load curve, deterministic, shipped, and the ICE model calibrated so that the
conventional fuel per hour is what B2022 Table 4's conventional Opex implies at 0.9 EUR/L."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest
import yaml

from fleetsim.exceptions import DataError
from fleetsim.powertrain.parallel_hybrid.cycles import (
    CYCLES_DIR_NAME,
    RPM_TO_RAD_S,
    calibrated_efficiency,
    conventional_fuel_l_per_h,
    target_fuel_l_per_h,
    tractor_cycles,
)
from fleetsim.powertrain.parallel_hybrid.simulate import Engine
from fleetsim.powertrain.series_hybrid.components import ice_max_power_kw
from fleetsim.refdata.parallel_hybrid import (
    DEFAULT_TRACTORS_PATH,
    default_tractors,
    read_tractors,
)

TRACTORS = default_tractors()


@pytest.mark.parametrize("name", list(TRACTORS.tractors))
def test_every_operation_has_its_printed_mean_power_under_the_engine_curve(name):
    tractor = TRACTORS.tractors[name]
    for op, cyc in zip(tractor.operations, tractor_cycles(TRACTORS, name), strict=True):
        power_kw = cyc.t_req_nm * cyc.speed_rad_s / 1000.0
        assert power_kw.mean() == pytest.approx(op.mean_kw, rel=1e-9), op.name  # B2022 §III
        assert cyc.speed_rad_s.mean() == pytest.approx(op.speed_ratio * tractor.rated_speed_rpm * RPM_TO_RAD_S)
        limit = ice_max_power_kw(cyc.speed_rad_s / (tractor.rated_speed_rpm * RPM_TO_RAD_S), tractor.rated_kw)
        assert np.all(power_kw <= limit) and np.all(power_kw >= 0.0)
        assert len(cyc.t_req_nm) == TRACTORS.trace_s


def test_the_traces_are_deterministic_and_shipped():
    for name in TRACTORS.tractors:
        again = tractor_cycles(TRACTORS, name)
        first = tractor_cycles(TRACTORS, name)
        assert all(np.array_equal(a.t_req_nm, b.t_req_nm) for a, b in zip(first, again, strict=True))
        shipped = pd.read_csv(DEFAULT_TRACTORS_PATH.parent / CYCLES_DIR_NAME / f"{name}.csv")
        for cyc in first:
            rows = shipped[shipped["operation"] == cyc.name]
            assert np.allclose(rows["torque_nm"], cyc.t_req_nm, rtol=1e-8)  # (9 significant digits in the file)
            assert np.allclose(rows["speed_rad_s"], cyc.speed_rad_s, rtol=1e-8)


@pytest.mark.parametrize("name", list(TRACTORS.tractors))
def test_the_calibration_meets_b2022_table4_conventional_fuel(name):
    """Table 4 conventional Opex / (hours × 0.9 EUR/L): orchard 4,980 / (1000 × 0.9) = 5.53 L/h, row crop medium
    16,258 / (850 × 0.9) = 21.25 L/h, heavy 16,771 / (850 × 0.9) = 21.92 L/h; the calibrated engine gives it."""
    tractor = TRACTORS.tractors[name]
    cycles = tractor_cycles(TRACTORS, name)
    eta = calibrated_efficiency(tractor, cycles, TRACTORS)
    engine = Engine(tractor.rated_kw, tractor.rated_speed_rpm * RPM_TO_RAD_S, 1.0, eta)
    target = target_fuel_l_per_h(tractor, TRACTORS.diesel_eur_per_l)
    assert target == pytest.approx({"orchard": 4980 / 900, "row_crop_medium": 16258 / 765,
                                    "row_crop_heavy": 16771 / 765}[name])
    assert conventional_fuel_l_per_h(tractor, cycles, engine) == pytest.approx(target, rel=1e-12)
    assert 0.3 < eta < 0.6


def test_the_heavy_tractors_printed_shares_are_renormalised():
    heavy = TRACTORS.tractors["row_crop_heavy"]
    assert sum(o.share for o in heavy.operations) == pytest.approx(0.825)  # as printed
    assert sum(heavy.shares) == pytest.approx(1.0)


@pytest.mark.parametrize(("change", "needle"), [
    (lambda d: d["tractors"]["orchard"]["operations"][0].update(mean_kw=-1.0), "operations[0].mean_kw"),
    (lambda d: d["tractors"]["orchard"]["operations"][1].update(share=1.5), "operations[1].share"),
    (lambda d: d["tractors"]["orchard"].update(operations=[]), "tractors.orchard.operations"),
    (lambda d: d["tractors"]["orchard"].update(rated_kw="big"), "tractors.orchard.rated_kw"),
])
def test_a_bad_tractor_file_is_refused_naming_the_field(tmp_path, change, needle):
    data = yaml.safe_load(DEFAULT_TRACTORS_PATH.read_text(encoding="utf-8"))
    change(data)
    path = tmp_path / "tractors.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(DataError) as err:
        read_tractors(path)
    assert "tractors.yaml" in str(err.value) and needle in str(err.value)


def test_operations_are_frozen_records():
    op = TRACTORS.tractors["orchard"].operations[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        op.mean_kw = 1.0  # type: ignore[misc]
