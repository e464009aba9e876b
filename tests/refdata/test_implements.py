"""The implement-set reader (data/implements/*.csv, SPEC §5): the shipped sets and the errors of a bad file.

Every error must name the file, the line and column, and the value (data/implements/README.md).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fleetsim.exceptions import DataError
from fleetsim.physics.fieldwork import ImplementSpec
from fleetsim.refdata.implements import (
    IMPLEMENTS_DIR,
    LAGNELOV2020_TABLE_A2_IMPLEMENTS,
    LAGNELOV_MODEL_IMPLEMENTS,
    implements_file,
    load_implements,
)


@pytest.fixture(scope="module")
def model_set() -> dict[str, ImplementSpec]:
    return load_implements(LAGNELOV_MODEL_IMPLEMENTS)


@pytest.fixture(scope="module")
def table_a2() -> dict[str, ImplementSpec]:
    return load_implements(LAGNELOV2020_TABLE_A2_IMPLEMENTS)


def test_shipped_sets_name_the_seven_operations(model_set: dict[str, ImplementSpec],
                                                 table_a2: dict[str, ImplementSpec]) -> None:
    operations = {"cultivate", "harrow", "fertilise", "sow", "roll", "plough", "spray"}
    assert set(model_set) == operations and set(table_a2) == operations
    assert model_set["cultivate"].b == 28 and table_a2["cultivate"].b == 28  # SPEC §16, not the printed 2.8
    assert {k: v.draft_range_pct for k, v in table_a2.items()} == {
        "cultivate": 30, "harrow": 30, "roll": 50, "sow": 25, "plough": 40, "fertilise": None, "spray": None}
    assert {k: v.max_width_m for k, v in model_set.items()} == {
        "cultivate": 5.67, "harrow": 10, "fertilise": 24, "sow": 6, "roll": 12.3, "plough": 6, "spray": 24}


HEADER = ("operation,name,model,a,b,c,depth_cm,uses_soil_factor,power_kw_per_m,width_m,max_width_m,"
          "tool_spacing_m,draft_range_pct\n")
GOOD = "harrow,harrow,empirical,,,,,false,9,,10,,30\n"


def write(tmp_path: Path, body: str, header: str = HEADER) -> Path:
    path = tmp_path / "set.csv"
    path.write_text(header + body, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "row, location, value, problem",
    [
        ("roll,roller,asae_per_acre,600,0,0,1,false,,,12.3,,50\n", "line 3, column 'model'", "asae_per_acre",
         "unknown model"),
        ("roll,roller,asae_per_m,600,,0,1,false,,,12.3,,50\n", "line 3, column 'b'", "''", "missing parameter"),
        ("roll,roller,asae_per_m,600,0,0,1,false,,,-12.3,,50\n", "line 3, column 'max_width_m'", "-12.3",
         "negative"),
        ("roll,roller,asae_per_m,six hundred,0,0,1,false,,,12.3,,50\n", "line 3, column 'a'", "six hundred",
         "not a number"),
        ("harrow,harrow,empirical,,,,,false,9,,10,,30\n", "line 3, column 'operation'", "harrow",
         "duplicate operation (first on line 2)"),
        ("roll,roller,asae_per_m,600,0,0,1,false,2.5,,12.3,,50\n", "line 3, column 'power_kw_per_m'", "2.5",
         "not used by model"),
        ("roll,roller,asae_per_m,600,0,0,1,false,,13,12.3,,50\n", "line 3, column 'width_m'", "13",
         "above max_width_m"),
        ("roll,roller,asae_per_m,600,0,0,1,maybe,,,12.3,,50\n", "line 3, column 'uses_soil_factor'", "maybe",
         "true or false"),
        ("spray,sprayer,empirical,,,,,false,,,24,,\n", "line 3, column 'power_kw_per_m'", "''",
         "missing parameter for model 'empirical'"),
    ],
)
def test_loader_errors_name_file_line_column_value(tmp_path: Path, row: str, location: str, value: str,
                                                   problem: str) -> None:
    path = write(tmp_path, GOOD + row)
    with pytest.raises(DataError) as err:
        load_implements(path)
    message = str(err.value)
    assert str(path) in message and location in message and problem in message
    assert f"value {value}" in message or f"value '{value}'" in message


def test_loader_rejects_missing_and_unknown_columns(tmp_path: Path) -> None:
    with pytest.raises(DataError, match=r"line 1 \(header\).*draft_range_pct.*missing column"):
        load_implements(write(tmp_path, GOOD, header=HEADER.replace(",draft_range_pct", "")))
    with pytest.raises(DataError, match=r"line 1 \(header\).*colour.*unknown column"):
        load_implements(write(tmp_path, GOOD.rstrip() + ",red\n", header=HEADER.rstrip() + ",colour\n"))


def test_loader_reads_defaults_of_optional_cells(tmp_path: Path) -> None:
    specs = load_implements(write(tmp_path, "sow,drill,asae_per_row,300,0,0,1,false,,3,3,,25\n"))
    assert specs["sow"].tool_spacing_m == 0.2 and specs["sow"].draft_range_pct == 25


def test_unreadable_file_names_the_file(tmp_path: Path) -> None:
    missing = tmp_path / "none.csv"
    with pytest.raises(DataError, match="cannot read the implement set") as err:
        load_implements(missing)
    assert str(missing) in str(err.value)


def test_empirical_implement_with_a_soil_factor_is_rejected(tmp_path: Path) -> None:
    with pytest.raises(DataError, match=r"line 2, column 'uses_soil_factor'.*no soil factor"):
        load_implements(write(tmp_path, "harrow,harrow,empirical,,,,,true,9,,10,,30\n"))


def test_per_tool_spacing_is_read_and_per_m_spacing_rejected(tmp_path: Path) -> None:
    specs = load_implements(write(tmp_path, "cultivate,tines,asae_per_tool,46,28,0,10,true,,,5,0.25,30\n"))
    assert specs["cultivate"].tool_spacing_m == 0.25
    with pytest.raises(DataError, match=r"column 'tool_spacing_m'.*not used by model 'asae_per_m'"):
        load_implements(write(tmp_path, "roll,roller,asae_per_m,600,0,0,1,false,,,12.3,0.3,50\n"))


def test_implements_file_looks_up_bare_names_in_the_data_folder(tmp_path: Path) -> None:
    assert implements_file("lagnelov_model.csv") == IMPLEMENTS_DIR / "lagnelov_model.csv"
    assert implements_file(LAGNELOV_MODEL_IMPLEMENTS) == LAGNELOV_MODEL_IMPLEMENTS
    assert implements_file(tmp_path / "mine.csv") == tmp_path / "mine.csv"  # absolute: as given, even if missing
