"""The sizing experiment (``kind: series_hybrid_sizing`` through fleetsim.batch): schema errors, outputs (SPEC §13.1),
determinism, atomic writing, its figures (fleetsim.report)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from fleetsim.batch import plan_batch, run_batch
from fleetsim.batch.kinds.sizing import finish as sizing_kind
from fleetsim.exceptions import ConfigError
from fleetsim.paths import EXPERIMENTS_DIR
from fleetsim.powertrain.series_hybrid.duty_cycle import generate_vineyard_day, write_duty_cycle_csv
from fleetsim.powertrain.series_hybrid.model import DutyCycle, load_parameters
from fleetsim.report import make_report

CONFIG_COLUMNS = [
    "ice_kw", "generator_kw", "battery_kwh", "gear_ratio", "feasible", "infeasible_reason", "volume_m3",
    "j_total_eur", "j_control_eur", "j_components_eur", "fuel_l_per_day", "grid_kwh_per_day", "co2_t_lifetime",
]  # fmt: skip
SUMMARY_KEYS = {"j_total_eur", "j_components_eur", "j_control_eur", "co2_t_lifetime", "fuel_l_per_day",
                "grid_kwh_per_day"}  # fmt: skip


@pytest.fixture(scope="module")
def cycle_csv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 300-s slice of the generated day as a CSV file."""
    day = generate_vineyard_day(3, load_parameters())
    n = 300
    short = DutyCycle(day.time_s[:n], day.speed_m_s[:n], day.traction_kw[:n], day.pto_kw[:n], day.hydraulic_kw[:n],
                      day.operation[:n], day.dt_s)  # fmt: skip
    return write_duty_cycle_csv(short, tmp_path_factory.mktemp("cycle") / "short.csv")


def run_sizing_experiment(path: Path, out: Path, *, workers: int) -> dict:
    """Plan and run a sizing experiment as ``fleetsim run`` does; returns its summary."""
    return run_batch(plan_batch(path, out=out), workers=workers).summary


def write_yaml(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "exp.yaml"
    path.write_text(text, encoding="utf-8")
    return path


SMALL = """\
kind: series_hybrid_sizing
name: small
duty_cycle_csv: {csv}
soc_step: 0.05
grid: {{ice_kw: [50, 55], generator_kw: [50], battery_kwh: [20], gear_ratio: [0.25]}}
sweep: {{soc_step: 0.05, parameters: {{battery_cost_eur_per_kwh: [100, 250]}}}}
"""


def test_bundled_experiment_validates() -> None:
    exp = plan_batch(EXPERIMENTS_DIR / "series_hybrid_vineyard.yaml")
    assert exp.kind == "series_hybrid_sizing" and exp.grid.size == 648 and exp.spec.soc_step == 0.01
    # the generated day of SPEC §12.4: 20 s + operations + 2-min rests ≈ 7.9 h
    assert 7.8 * 3600 <= len(exp.cycle.time_s) <= 8.0 * 3600


def test_outputs_and_determinism(tmp_path: Path, cycle_csv: Path) -> None:
    path = write_yaml(tmp_path, SMALL.format(csv=cycle_csv))
    s1 = run_sizing_experiment(path, tmp_path / "a", workers=1)
    run_sizing_experiment(path, tmp_path / "b", workers=2)
    out = tmp_path / "a"
    assert json.loads((out / "manifest.json").read_text())["kind"] == "series_hybrid_sizing"
    assert len(make_report(out)) == 3
    conf = pd.read_parquet(out / "configurations.parquet")
    assert list(conf.columns[: len(CONFIG_COLUMNS)]) == CONFIG_COLUMNS and len(conf) == 2
    summary = json.loads((out / "summary.json").read_text())
    assert summary == s1
    for key in ("optimum", "traditional", "electric"):
        assert SUMMARY_KEYS <= set(summary[key])
    traj = pd.read_parquet(out / "trajectory.parquet")
    assert len(traj) == 300 and {"time_s", "u1", "u2", "soc", "traction_kw", "pto_kw", "hydraulic_kw", "ice_kw",
                                 "generator_kw", "battery_kw"} <= set(traj.columns)  # fmt: skip
    assert set(traj["u1"]) <= {1, 2, 3, 4} and set(traj["u2"]) <= {"road", "work"}
    sweep = pd.read_parquet(out / "sweep.parquet")
    assert list(sweep["value"]) == [100.0, 250.0]
    for name in ("j_by_configuration.png", "optimum_trajectory.png", "sweep.png"):
        assert (out / "figures" / name).stat().st_size > 1000
    # 1 worker and 2 workers write identical tables
    for name in ("configurations.parquet", "trajectory.parquet", "sweep.parquet"):
        pd.testing.assert_frame_equal(pd.read_parquet(out / name), pd.read_parquet(tmp_path / "b" / name))
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temporary folder left


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("kind: series_hybrid_sizing\nname: x\nsoc_stepp: 0.05\n", "soc_stepp"),
        ("kind: series_hybrid_sizing\nname: x\nsoc_step: 0.03\n", "soc_step"),
        ("kind: series_hybrid_sizing\nname: x\ngrid: {ice_kw: [50, -1]}\n", "grid.ice_kw"),
        ("kind: series_hybrid_sizing\nname: x\nparams: {fuel_price: 1.0}\n", "params"),
        ("kind: series_hybrid_sizing\nname: x\nsweep: {parameters: {nope: [1]}}\n", "sweep.parameters"),
        ("kind: series_hybrid_sizing\nname: x\nduty_cycle_csv: missing.csv\n", "duty_cycle_csv"),
    ],
)
def test_bad_input_names_file_and_field_and_writes_nothing(tmp_path: Path, text: str, field: str) -> None:
    path = write_yaml(tmp_path, text)
    out = tmp_path / "out"
    with pytest.raises(ConfigError) as err:
        run_sizing_experiment(path, out, workers=1)
    assert str(path) in str(err.value) and f"'{field}" in str(err.value)
    assert not out.exists()


def test_nothing_half_written_on_error(tmp_path: Path, cycle_csv: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = write_yaml(tmp_path, SMALL.format(csv=cycle_csv))

    def boom(*args: object, **kwargs: object) -> None:
        raise RuntimeError("figure failed")

    monkeypatch.setattr(sizing_kind, "trajectory_frame", boom)  # the last table but one is written
    with pytest.raises(RuntimeError):
        run_sizing_experiment(path, tmp_path / "out", workers=1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["exp.yaml"]


def test_the_batch_units_give_the_rows_of_the_direct_search(tmp_path: Path, cycle_csv: Path) -> None:
    """The work units of the batch (the base, a DP-independent sweep reusing it, a DP-dependent one solving anew)
    give exactly the rows of run_sizing and run_sweep called directly, on the serial and the Dask executor."""
    from fleetsim.powertrain.series_hybrid.sizing import run_sizing, run_sweep

    text = SMALL.format(csv=cycle_csv).replace("{battery_cost_eur_per_kwh: [100, 250]}",
                                               "{battery_cost_eur_per_kwh: [100, 250], fuel_cost_eur_per_l: [0.6]}")
    path = write_yaml(tmp_path, text)
    plan = plan_batch(path, out=tmp_path / "serial")
    assert [p.reuse_base for p in plan.sweep] == [True, True, False]
    base = run_sizing(plan.cycle, plan.params, plan.grid, 0.05, workers=1)
    sweep = run_sweep(plan.cycle, plan.params, plan.grid, plan.spec.sweep.parameters, 0.05, workers=1, base=base)
    run_batch(plan, executor="serial")
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        outcome = run_batch(plan_batch(path, out=tmp_path / "dask"), executor="dask", scheduler=cluster.scheduler_address)
    assert outcome.manifest["executor"] == "dask"
    for name in ("serial", "dask"):
        out = tmp_path / name
        pd.testing.assert_frame_equal(pd.read_parquet(out / "configurations.parquet"), pd.DataFrame(base.rows))
        pd.testing.assert_frame_equal(pd.read_parquet(out / "sweep.parquet"), pd.DataFrame(sweep))
