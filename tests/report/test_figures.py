"""make_report writes the figures of SPEC §13 for each kind of experiment, non-empty and atomically."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from fake_results import write_fake_results

from fleetsim.report import NotFleetResults, ReportError, Results, load_results, make_report
from fleetsim.report.figures import (
    draw_figures,
    fig_distribution,
    fig_energy,
    fig_factorial_panels,
    fig_sweep,
    path_label,
    save_figure,
    value_label,
)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
ALWAYS = {"t_d_distribution.png", "spring_by_date.png", "time_split.png", "energy.png"}


def _check_pngs(paths: list[Path]) -> None:
    for p in paths:
        data = p.read_bytes()
        assert data[:8] == PNG_MAGIC, p
        # A blank 150-dpi figure of this size is already ~20 kB; 10 kB guards against an empty or truncated file.
        assert len(data) > 10_000, (p, len(data))


def test_base_case_figures(loaded: dict[str, Results]) -> None:
    assert [stem for stem, _ in draw_figures(loaded["base"])] == ["t_d_distribution", "spring_by_date", "time_split", "energy"]


def test_factorial_figures(reports: dict[str, list[Path]], results_dirs: dict[str, Path]) -> None:
    written = reports["factorial"]
    assert {p.name for p in written} == ALWAYS | {
        "sweep_energy_supply.charger_power_kw.png",
        "sweep_vehicles.count.png",
        "factorial_panels.png",
        "factorial_gains.png",
    }
    assert all(p.parent == results_dirs["factorial"] / "figures" for p in written)
    _check_pngs(written)


def test_four_parameter_factorial_figures(loaded: dict[str, Results]) -> None:
    names = {stem for stem, _ in draw_figures(loaded["factorial3"])}
    assert names == {n.removesuffix(".png") for n in ALWAYS} | {
        "sweep_energy_supply.charger_power_kw",
        "sweep_vehicles.battery.rated_kwh",
        "sweep_vehicles.count",
        "sweep_energy_supply.additional_batteries",
        "factorial_panels",
        "factorial_gains",
    }


def test_one_at_a_time_has_sweeps_but_no_factorial_panels(loaded: dict[str, Results]) -> None:
    names = {stem for stem, _ in draw_figures(loaded["one_at_a_time"])}
    assert names == {n.removesuffix(".png") for n in ALWAYS} | {
        "sweep_energy_supply.charger_power_kw",
        "sweep_vehicles.battery.rated_kwh",
        "sweep_vehicles.count",
        "sweep_farm.fields.distance_km",
    }


def test_no_temporary_files_left(reports: dict[str, list[Path]], results_dirs: dict[str, Path]) -> None:
    for kind in reports:
        left = sorted(p.name for p in (results_dirs[kind] / "figures").iterdir() if p.name.startswith(".") or p.suffix == ".tmp")
        assert left == [], kind


def test_save_figure_other_formats(loaded: dict[str, Results], tmp_path: Path) -> None:
    fig = fig_energy(loaded["base"])
    written = save_figure(fig, tmp_path / "figures", "energy", ("png", "pdf", "svg"))
    assert [p.name for p in written] == ["energy.png", "energy.pdf", "energy.svg"]
    assert written[1].read_bytes()[:4] == b"%PDF"
    assert b"<svg" in written[2].read_bytes()[:500]
    assert sorted(p.name for p in (tmp_path / "figures").iterdir()) == ["energy.pdf", "energy.png", "energy.svg"]


def test_unknown_format_rejected_before_anything_is_written(tmp_path: Path) -> None:
    write_fake_results(tmp_path, "base", n_seasons=3)
    with pytest.raises(ReportError, match="not supported"):
        make_report(tmp_path, formats=("gif2",))
    assert not (tmp_path / "figures").exists()


def test_series_hybrid_folder_is_not_fleet_results(tmp_path: Path) -> None:
    # A sizing folder is not read as fleet results (NotFleetResults); since the sizing became an experiment kind of
    # the one batch, make_report draws its own figures (report/sizing.py; tests/cli/test_run_cli.py runs one), so a
    # folder with an empty configurations.parquet is an error there, not silently skipped.
    (tmp_path / "configurations.parquet").write_bytes(b"")
    (tmp_path / "summary.json").write_text(json.dumps({"optimum": {}}))
    with pytest.raises(NotFleetResults, match="series-hybrid sizing results"):
        load_results(tmp_path)
    with pytest.raises(Exception):  # noqa: B017 - pyarrow's error for an empty file
        make_report(tmp_path)
    figures = tmp_path / "figures"
    assert not figures.exists() or not any(figures.iterdir())  # nothing half-drawn


def test_partitioned_dataset_and_no_manifest(tmp_path: Path) -> None:
    # runs.parquet as a dataset folder partitioned by system (SPEC §14), and no manifest.json: the swept columns
    # are inferred as the columns with a dot.
    write_fake_results(tmp_path, "factorial", n_seasons=3, partitioned=True, manifest=False)
    res = load_results(tmp_path)
    assert res.experiment == tmp_path.name
    assert set(res.systems) == {"CC", "BES", "Diesel-24", "Diesel-10"}
    names = {stem for stem, _ in draw_figures(res)}
    assert {"factorial_panels", "sweep_vehicles.count", "sweep_energy_supply.charger_power_kw"} <= names


def test_sweep_figure_has_a_line_per_system(loaded: dict[str, Results]) -> None:
    res = loaded["factorial"]
    fig = fig_sweep(res, "energy_supply.charger_power_kw")
    assert fig is not None
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    # CC and BES are swept in charger power; the diesel systems are flat references.
    assert labels == ["CC", "BES", "Diesel-24 (not swept)", "Diesel-10 (not swept)"]
    cc = fig.axes[0].get_lines()[0]
    assert list(cc.get_xdata()) == [10.0, 25.0, 50.0, 100.0]
    assert "factorial sweep: mean over all values of the other swept parameters" in fig.get_suptitle()


def test_factorial_panel_layout(loaded: dict[str, Results]) -> None:
    # 4 swept paths: rows = CC, BES (charger power applies), columns = 3 battery sizes, a line per vehicle count.
    res = loaded["factorial3"]
    fig = fig_factorial_panels(res)
    assert fig is not None
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 2 * 3
    titles = [ax.get_title() for ax in visible]
    assert titles[0].startswith("CC, ") and titles[3].startswith("BES, ")
    lines = [ln.get_label() for ln in visible[0].get_lines()]
    assert sum(lab.startswith("$N_\\mathrm{V}$") for lab in lines) == 3
    assert any("Diesel-24" in lab for lab in lines)
    assert "N_\\mathrm{B}" in fig.get_suptitle()  # N_B is averaged over


def test_distribution_counts_seasons(loaded: dict[str, Results]) -> None:
    res = loaded["base"]
    fig = fig_distribution(res)
    assert fig is not None
    assert "over 5 seasons" in fig.get_suptitle()


def test_labels_carry_units() -> None:
    assert path_label("energy_supply.charger_power_kw") == r"charger power $P_\mathrm{C}$ [kW]"
    assert path_label("vehicles.count") == r"vehicles per system $N_\mathrm{V}$ [-]"
    assert path_label("energy_supply.swap_time_min") == "swap time [min]"
    assert value_label("vehicles.battery.rated_kwh", 50.0) == r"$E_\mathrm{R}$ = 50 kWh"


def test_sweep_over_text_values(tmp_path: Path) -> None:
    # A swept path with text values (schedule.kind) is drawn at evenly spaced positions labelled by the values.
    records = [{"system": "Diesel", "schedule.kind": kind, "season": str(season), "replicate": 0, "status": "ok",
                "complete": True, "t_d_days": t + season, "t_spring_days": 10.0}
               for kind, t in (("manned", 90.0), ("autonomous", 30.0)) for season in (1, 2)]
    pd.DataFrame.from_records(records).to_parquet(tmp_path / "runs.parquet")
    res = load_results(tmp_path)
    fig = fig_sweep(res, "schedule.kind")
    assert fig is not None
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["autonomous", "manned"]
    # means over seasons 1, 2: autonomous (31 + 32) / 2 = 31.5, manned (91 + 92) / 2 = 91.5
    assert list(ax.get_lines()[0].get_ydata()) == [31.5, 91.5]
    assert ax.get_xlabel() == "kind [-]"


def test_energy_with_the_mean_outside_the_interquartile_range(tmp_path: Path) -> None:
    # Grid energy 0, 10, 10, 10, 10 kWh (one season with no work): mean 8 lies below the first quartile 10.
    records = [{"system": "CC", "season": str(s), "replicate": 0, "status": "ok", "complete": True,
                "t_d_days": 100.0, "t_spring_days": 30.0, "grid_energy_kwh": e, "diesel_l": 0.0}
               for s, e in enumerate([0.0, 10.0, 10.0, 10.0, 10.0])]
    pd.DataFrame.from_records(records).to_parquet(tmp_path / "runs.parquet")
    # Error bars taken as mean − q1 would be negative here, which matplotlib refuses (ValueError).
    fig = fig_energy(load_results(tmp_path))
    assert fig is not None
    assert fig.axes[0].patches[0].get_height() == pytest.approx(8.0 / 1000.0)  # MWh


def test_sweep_rings_the_points_with_incomplete_seasons(tmp_path: Path) -> None:
    # Item 2 of the robustness issue: a point whose seasons left work undone is drawn distinctly (a red ring, in
    # the legend), not only named in a footnote; complete points are not ringed.
    records = [{"system": "CC", "energy_supply.charger_power_kw": pc, "season": str(season), "replicate": 0,
                "status": "ok", "complete": not (pc == 10.0 and season == 1), "t_d_days": 300.0 / pc * 10 + season,
                "t_spring_days": 10.0}
               for pc in (10.0, 50.0) for season in (1, 2)]
    pd.DataFrame.from_records(records).to_parquet(tmp_path / "runs.parquet")
    fig = fig_sweep(load_results(tmp_path), "energy_supply.charger_power_kw")
    assert fig is not None
    ax = fig.axes[0]
    handles, labels = ax.get_legend_handles_labels()
    assert "not every season finished" in labels
    ring = handles[labels.index("not every season finished")]
    assert [tuple(x) for x in ring.get_offsets()] == [(10.0, 300.0 + 1.5)]
