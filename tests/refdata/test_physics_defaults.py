"""The physics defaults reader (data/physics_defaults.yaml, SPEC §5–§8) and its keyword tables."""

from __future__ import annotations

from pathlib import Path

import pytest

from fleetsim.exceptions import DataError
from fleetsim.refdata.physics_defaults import (
    FIELD_CONSTANT_KEYS,
    field_constants,
    load_physics_defaults,
    road_constants,
    soil_texture_factors,
)


def test_physics_defaults_reject_non_numbers(tmp_path: Path) -> None:
    path = tmp_path / "defaults.yaml"
    path.write_text("mass_kg: heavy\n", encoding="utf-8")
    with pytest.raises(DataError, match="mass_kg.*heavy"):
        load_physics_defaults(path)


def test_physics_defaults_reject_a_list(tmp_path: Path) -> None:
    path = tmp_path / "defaults.yaml"
    path.write_text("- 1\n- 2\n", encoding="utf-8")
    with pytest.raises(DataError, match="top level"):
        load_physics_defaults(path)


def test_nested_tables_are_checked_too(tmp_path: Path) -> None:
    path = tmp_path / "defaults.yaml"
    path.write_text("soil_texture_factor:\n  clay_loam: -1\n", encoding="utf-8")
    with pytest.raises(DataError, match="soil_texture_factor.*clay_loam"):
        load_physics_defaults(path)


def test_keyword_tables_take_the_file_values() -> None:
    d = load_physics_defaults()
    assert field_constants(d) == {kw: float(d[key]) for key, kw in FIELD_CONSTANT_KEYS.items()}
    assert field_constants() == field_constants(d)
    assert road_constants()["accel_time_h"] == d["accel_time_min"] / 60.0
    assert dict(soil_texture_factors()) == d["soil_texture_factor"]
    with pytest.raises(TypeError):
        soil_texture_factors()["clay_loam"] = 2.0  # type: ignore[index]  # shared: read-only
