"""``fleetsim run`` (SPEC §13): the table it prints, exit codes, nothing written on a bad experiment."""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "batch"))
from batch_helpers import tiny_season, write_experiment  # noqa: E402

from fleetsim.cli import main  # noqa: E402
from fleetsim.weather.dataset import WeatherDataset  # noqa: E402


@pytest.fixture(scope="module")
def weather(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("weather") / "tiny"
    WeatherDataset("tiny", tuple(tiny_season(str(2001 + i), 2001 + i, seed=100 + i) for i in range(2)),
                   {"kind": "observed"}).save(folder)
    return folder


def test_run_prints_the_table_and_writes_the_store(tmp_path: Path, weather: Path, capsys: pytest.CaptureFixture[str]) -> None:
    exp = write_experiment(tmp_path, weather)
    out = tmp_path / "out"
    assert main(["run", str(exp), "--out", str(out), "--executor", "serial", "--no-figures"]) == 0
    stdout = capsys.readouterr().out
    assert "6 scenario-years (6 ok, 0 error)" in stdout
    for header in ("T_D mean [d]", "T_D median [d]", "T_D std [d]", "T_spring mean [d]"):
        assert header in stdout
    lines = [ln.split() for ln in stdout.splitlines()]
    assert [ln[0] for ln in lines if ln and ln[0] in ("CC", "BES", "Diesel")] == ["CC", "BES", "Diesel"]
    summary = pd.read_csv(out / "summary.csv")
    cc_line = next(ln for ln in lines if ln and ln[0] == "CC")
    assert float(cc_line[2]) == pytest.approx(summary.loc[0, "t_d_days_mean"], abs=0.05)  # printed to 0.1 d
    # a second run resumes: nothing left to do
    assert main(["run", str(exp), "--out", str(out), "--executor", "serial", "--no-figures"]) == 0
    assert "6 resumed" in capsys.readouterr().out


def test_quiet_prints_nothing(tmp_path: Path, weather: Path, capsys: pytest.CaptureFixture[str]) -> None:
    exp = write_experiment(tmp_path, weather)
    assert main(["run", str(exp), "--out", str(tmp_path / "out"), "--workers", "1", "--quiet", "--no-figures"]) == 0
    assert capsys.readouterr().out == ""
    assert (tmp_path / "out" / "runs.parquet").is_file()


@pytest.mark.parametrize(
    ("body", "args", "field"),
    [
        ("colour: blue\n", [], "colour"),
        ("replicates: 0\n", [], "replicates"),
        ("sweep:\n  parameters:\n    vehicles.wheels: [3, 4]\n", [], "sweep.parameters.vehicles.wheels"),
        ("", ["--seasons", "1990-1991"], "--seasons"),
        ("", ["--workers", "0"], "--workers"),
        ("", ["--scheduler", "tcp://127.0.0.1:1"], "--scheduler"),
    ],
)
def test_a_bad_experiment_exits_2_naming_the_field_and_writes_nothing(
    tmp_path: Path, weather: Path, capsys: pytest.CaptureFixture[str], body: str, args: list[str], field: str
) -> None:
    exp = write_experiment(tmp_path, weather, body)
    out = tmp_path / "out"
    assert main(["run", str(exp), "--out", str(out), "--executor", "serial", *args]) == 2
    err = capsys.readouterr().err
    assert f"field '{field}'" in err
    assert not out.exists()


def test_a_missing_farm_is_named(tmp_path: Path, weather: Path, capsys: pytest.CaptureFixture[str]) -> None:
    exp = write_experiment(tmp_path, weather)
    exp.write_text(exp.read_text().replace("farm: tiny_farm.yaml", "farm: no_such_farm.yaml"))
    assert main(["run", str(exp), "--out", str(tmp_path / "out")]) == 2
    assert "field 'farm'" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_resume_of_a_changed_experiment_exits_2(tmp_path: Path, weather: Path, capsys: pytest.CaptureFixture[str]) -> None:
    exp = write_experiment(tmp_path, weather)
    out = tmp_path / "out"
    assert main(["run", str(exp), "--out", str(out), "--executor", "serial", "--quiet", "--no-figures"]) == 0
    exp.write_text(exp.read_text().replace("seed: 7", "seed: 9"))
    before = (out / "runs.parquet").read_bytes()
    assert main(["run", str(exp), "--out", str(out), "--executor", "serial", "--quiet", "--no-figures"]) == 2
    assert "--no-resume" in capsys.readouterr().err
    assert (out / "runs.parquet").read_bytes() == before
    assert main(["run", str(exp), "--out", str(out), "--no-resume", "--executor", "serial", "--quiet", "--no-figures"]) == 0


def test_a_sizing_experiment_runs_through_the_same_batch(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    from fleetsim.powertrain.series_hybrid.duty_cycle import generate_vineyard_day, write_duty_cycle_csv
    from fleetsim.powertrain.series_hybrid.model import DutyCycle, load_parameters

    day = generate_vineyard_day(3, load_parameters())
    n = 120
    csv = write_duty_cycle_csv(DutyCycle(day.time_s[:n], day.speed_m_s[:n], day.traction_kw[:n], day.pto_kw[:n],
                                         day.hydraulic_kw[:n], day.operation[:n], day.dt_s), tmp_path / "cycle.csv")
    exp = tmp_path / "sizing.yaml"
    exp.write_text(f"name: sizing\nkind: series_hybrid_sizing\nduty_cycle_csv: {csv}\nsoc_step: 0.05\n"
                   "grid: {ice_kw: [50, 55], generator_kw: [50], battery_kwh: [20], gear_ratio: [0.25]}\n",
                   encoding="utf-8")
    out = tmp_path / "o"
    assert main(["run", str(exp), "--out", str(out), "--workers", "2"]) == 0
    printed = capsys.readouterr().out
    summary = json.loads(printed[: printed.rindex("}") + 1])  # the summary, then the figures line
    assert summary == json.loads((out / "summary.json").read_text()) and summary["n_configurations"] == 2
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["kind"] == "series_hybrid_sizing" and manifest["workers"] == 2
    assert (out / "figures" / "j_by_configuration.png").is_file()
