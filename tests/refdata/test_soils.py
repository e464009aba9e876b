"""The soil table reader (data/soils.csv, SPEC §4.3): names, spellings, defaults and the errors of a bad table."""

from __future__ import annotations

import pytest

from fleetsim.exceptions import ConfigError, DataError
from fleetsim.physics.soil_parameters import SOIL_COLUMNS, SoilParameters
from fleetsim.refdata.soils import get_soil, load_soils

SOIL_NAMES = ("clay_loam", "loam", "sandy_loam")


@pytest.fixture()
def clay_loam() -> SoilParameters:
    return get_soil("clay_loam")


def test_bundled_table_holds_the_three_soils_of_spec() -> None:
    assert sorted(load_soils()) == sorted(SOIL_NAMES)


def test_get_soil_accepts_spellings_and_passes_parameters_through(clay_loam: SoilParameters) -> None:
    assert get_soil("Clay loam") == clay_loam
    assert get_soil("clay-loam") == clay_loam
    assert get_soil(clay_loam) is clay_loam


def test_get_soil_unknown_names_field_and_allowed() -> None:
    with pytest.raises(ConfigError) as info:
        get_soil("peat", file="farms/uppsala_200ha.yaml")
    assert info.value.file == "farms/uppsala_200ha.yaml"
    assert info.value.field == "soil"
    assert info.value.value == "peat"
    for name in SOIL_NAMES:
        assert name in str(info.value)


def test_load_soils_default_depth_when_column_absent(tmp_path) -> None:
    path = tmp_path / "soils.csv"
    path.write_text(
        "name,bulk_density_g_cm3,field_capacity_pct,saturation_pct,wilting_point_pct,plastic_limit_pct,"
        "k_fc_mm_per_d,k_sat_mm_per_d\nclay loam,1.1,27.2,46,17,28.3,0.5,21.3\n"
    )
    soils = load_soils(path)
    assert list(soils) == ["clay_loam"]
    assert soils["clay_loam"].depth_mm == 300.0
    assert soils["clay_loam"] == get_soil("clay_loam")


@pytest.mark.parametrize(
    ("row", "location"),
    [
        ("clay,1.1,27.2,46,17,28.3,abc,21.3,300", "column k_fc_mm_per_d"),
        ("clay,1.1,50,46,17,28.3,0.5,21.3,300", "column field_capacity_pct"),  # FC above SAT
        ("clay,1.1,27.2,46,17,28.3,0.5,0.4,300", "column k_sat_mm_per_d"),  # K_SAT below K_FC
        ("clay,-1.1,27.2,46,17,28.3,0.5,21.3,300", "column bulk_density_g_cm3"),
    ],
)
def test_load_soils_bad_row_names_row_and_column(tmp_path, row: str, location: str) -> None:
    path = tmp_path / "soils.csv"
    header = ",".join(SOIL_COLUMNS)
    path.write_text(f"{header}\n{row}\n")
    with pytest.raises(DataError) as info:
        load_soils(path)
    assert "row 2 (clay)" in info.value.location
    assert location in info.value.location


def test_load_soils_missing_column(tmp_path) -> None:
    path = tmp_path / "soils.csv"
    path.write_text("name,bulk_density_g_cm3\nclay,1.1\n")
    with pytest.raises(DataError, match="missing column"):
        load_soils(path)
