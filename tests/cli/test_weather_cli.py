"""``fleetsim weather …`` in-process: exit codes, output, and nothing written on failure."""

from __future__ import annotations

import sys
import types
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import fleetsim.weather
from fleetsim.cli import main
from fleetsim.weather.dataset import WeatherDataset, WeatherSeason
from fleetsim.weather.stats import COLUMNS

FIXTURES = Path(__file__).parents[1] / "weather" / "fixtures"
T_PRECIP = FIXTURES / "table_precipitation.csv"
T_TEMP = FIXTURES / "table_temperature.csv"
T_SUN = FIXTURES / "table_sunshine.csv"
S_PRECIP = FIXTURES / "smhi-opendata_7_97510_precipitation.csv"
S_PRECIP_DAILY = FIXTURES / "smhi-opendata_5_97530_precipitation_daily.csv"
S_TEMP = FIXTURES / "smhi-opendata_22_97510_temperature.csv"


def table_args(out: Path, precipitation: Path = T_PRECIP) -> list[str]:
    return ["weather", "import-table", "--precipitation", str(precipitation), "--temperature", str(T_TEMP), "--sunshine", str(T_SUN), "--out", str(out)]


def smhi_args(out: Path, *extra: str, precipitation: Path = S_PRECIP) -> list[str]:
    return [
        "weather", "import-smhi", "--precipitation", str(precipitation), "--temperature", str(S_TEMP),
        "--sunshine-table", str(T_SUN), "--hours", "8", "--out", str(out), *extra,
    ]  # fmt: skip


def test_import_table_writes_a_loadable_dataset(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "weather" / "fixture"
    assert main(table_args(out)) == 0
    assert "3 season(s) (2018, 2019, gotland_2016), 6 h each" in capsys.readouterr().out
    ds = WeatherDataset.load(out)
    assert ds.name == "fixture" and ds.labels == ["2018", "2019", "gotland_2016"]
    assert sorted(p.name for p in out.parent.iterdir()) == ["fixture"]  # no temporary sibling left


def test_import_table_failure_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text(T_PRECIP.read_text().replace("0,0.0,0.0,0.1", "0,0.0,-1.0,0.1"))
    out = tmp_path / "out" / "ds"
    assert main(table_args(out, bad)) == 2
    err = capsys.readouterr().err
    assert f"{bad}: line 2, column '2019': value '-1.0'" in err and "negative" in err
    assert not out.exists() and not out.parent.exists()


def test_existing_folder_is_kept_unless_overwrite(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ds"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    assert main(table_args(out)) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
    # a failing import with --overwrite leaves the old folder as it was
    bad = tmp_path / "bad.csv"
    bad.write_text("hour;2018\n0;0.0\n")
    assert main(table_args(out, bad) + ["--overwrite"]) == 2
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
    assert main(table_args(out) + ["--overwrite"]) == 0
    assert not (out / "keep.txt").exists() and WeatherDataset.load(out).labels == ["2018", "2019", "gotland_2016"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.csv", "ds"]


def test_import_smhi(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "smhi"
    assert main(smhi_args(out)) == 0
    assert "2 season(s) (2018, 2019), 8 h each" in capsys.readouterr().out
    ds = WeatherDataset.load(out)
    assert ds.season("2018").precipitation_mm.tolist() == [0.2, 0.0, 1.5, 0.0, 0.0, 0.3, 0.0, 0.1]
    assert ds.metadata["licence"] == "SMHI open data, CC BY 4.0"


def test_import_smhi_gap_fails_unless_filled(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lines = S_PRECIP.read_text(encoding="utf-8").splitlines()
    del lines[15]  # line 16: 2018-03-16;03:00:00
    gap = tmp_path / "gap.csv"
    gap.write_text("\n".join(lines) + "\n", encoding="utf-8")
    out = tmp_path / "smhi"
    assert main(smhi_args(out, precipitation=gap)) == 2
    err = capsys.readouterr().err
    assert f"{gap}: line 15: value 'hour 2018-03-16 02:00–03:00 UTC': gap" in err
    assert not out.exists()
    assert main(smhi_args(out, "--fill", "zero", precipitation=gap)) == 0
    assert "filled with 0 mm: 1 hour(s) in 1 season(s)" in capsys.readouterr().out
    assert WeatherDataset.load(out).metadata["filled_hours"]["per_season"] == {"2018": 1}


def test_import_smhi_daily_precipitation_needs_the_flag(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "daily"
    assert main(smhi_args(out, precipitation=S_PRECIP_DAILY)) == 2
    assert "--spread-daily" in capsys.readouterr().err
    assert not out.exists()
    assert main(smhi_args(out, "--spread-daily", precipitation=S_PRECIP_DAILY)) == 0


def test_stats_prints_the_table_and_writes_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ds"
    assert main(table_args(out)) == 0
    capsys.readouterr()
    csv = tmp_path / "stats" / "s.csv"
    assert main(["weather", "stats", str(out), "--csv", str(csv)]) == 0
    printed = capsys.readouterr().out
    assert "precipitation_total_mm" in printed and "longest_dry_spell_h" in printed
    lines = printed.splitlines()
    assert lines[0] == "ds: 3 season(s), soil clay loam"
    assert lines[-2].split()[0] == "all"
    table = pd.read_csv(csv, dtype={"season": str})
    assert list(table.columns) == list(COLUMNS)
    # 2018 column of the fixture: 0.2 + 0.7 = 0.9 mm; 2 wet hours of 6; the longest dry run is hours 2–3
    row = table.iloc[0]
    assert (row["season"], row["precipitation_total_mm"], row["wet_hour_fraction"], row["longest_dry_spell_h"]) == ("2018", pytest.approx(0.9), pytest.approx(2 / 6), 2)


def test_stats_of_a_missing_folder_fails(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["weather", "stats", str(tmp_path / "nope")]) == 2
    assert "not a folder" in capsys.readouterr().err


@pytest.fixture
def fake_generator(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Path:
    """A stand-in for the generator's interface in fleetsim.weather (load_parameters, generate)."""
    module = types.ModuleType("fake_generator")
    calls: list[tuple[object, int, int]] = []

    def load_parameters(path: Path) -> dict[str, object]:
        return {"path": str(path)}

    def generate(params: object, n_seasons: int, seed: int) -> WeatherDataset:
        calls.append((params, n_seasons, seed))
        if seed < 0:
            raise ValueError("negative seed")
        rng = np.random.default_rng(seed)
        seasons = tuple(
            WeatherSeason(str(k + 1), None, "03-16", rng.random(10), np.full(12, 10.0), np.full(12, 0.5), 30.0) for k in range(n_seasons)
        )
        return WeatherDataset("synthetic", seasons, {"provenance": {"kind": "synthetic", "seed": seed}})

    module.load_parameters = load_parameters  # type: ignore[attr-defined]
    module.generate = generate  # type: ignore[attr-defined]
    module.calls = calls  # type: ignore[attr-defined]
    monkeypatch.setattr(fleetsim.weather, "load_parameters", load_parameters)
    monkeypatch.setattr(fleetsim.weather, "generate", generate)
    monkeypatch.setitem(sys.modules, "fake_generator", module)
    params = tmp_path / "generator.yaml"
    params.write_text("{}\n")
    return params


def test_synth_writes_the_generated_seasons(tmp_path: Path, fake_generator: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "synth"
    assert main(["weather", "synth", "--seasons", "3", "--seed", "7", "--params", str(fake_generator), "--out", str(out)]) == 0
    assert "3 season(s) (1, 2, 3), 10 h each" in capsys.readouterr().out
    ds = WeatherDataset.load(out)
    assert ds.labels == ["1", "2", "3"] and ds.name == "synth"
    assert sys.modules["fake_generator"].calls == [({"path": str(fake_generator)}, 3, 7)]  # type: ignore[attr-defined]


def test_synth_failure_writes_nothing(tmp_path: Path, fake_generator: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "synth"
    with pytest.raises(ValueError, match="negative seed"):  # not a FleetsimError: a bug, so it propagates
        main(["weather", "synth", "--seasons", "2", "--seed", "-1", "--params", str(fake_generator), "--out", str(out)])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["generator.yaml"]
    assert main(["weather", "synth", "--seasons", "0", "--seed", "1", "--params", str(fake_generator), "--out", str(out)]) == 2
    assert "--seasons" in capsys.readouterr().err
    assert main(["weather", "synth", "--seasons", "2", "--seed", "1", "--params", str(tmp_path / "none.yaml"), "--out", str(out)]) == 2
    assert not out.exists()
