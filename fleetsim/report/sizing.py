"""Figures of a series-hybrid sizing results folder (``kind: series_hybrid_sizing``; matplotlib, Agg backend).

:func:`make_sizing_report` reads only what the run stored — ``configurations.parquet``, ``summary.json`` (the
optimum and the traditional and electric references), ``trajectory.parquet`` and ``sweep.parquet`` — and draws
``j_by_configuration``, ``optimum_trajectory`` and ``sweep`` into ``<out_dir>/figures/``.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

#: Seconds averaged per plotted point of the power split (the 1-s series is too dense for a figure).
POWER_MEAN_WINDOW_S = 60


def _block_mean(x: np.ndarray, n: int) -> np.ndarray:
    m = (x.size // n) * n
    head = x[:m].reshape(-1, n).mean(axis=1)
    return np.append(head, x[m:].mean()) if x.size > m else head


def plot_trajectory(traj: pd.DataFrame, path: Path, title: str = "") -> Path:
    """u1, u2, SoC and the power split of the optimum over the day (PE2024 Fig. 4 and beyond)."""
    t_h = traj["time_s"].to_numpy() / 3600.0
    fig, axes = plt.subplots(4, 1, figsize=(11, 9), sharex=True, gridspec_kw={"height_ratios": [1, 0.6, 1, 1.6]})
    axes[0].step(t_h, traj["u1"], where="post", lw=0.6, color="tab:blue")
    axes[0].set_yticks([1, 2, 3, 4], ["1 electric", "2 ICE η-max", "3 ICE P-max", "4 ICE load"])
    axes[0].set_ylim(0.5, 4.5)
    axes[0].set_ylabel("u1")
    gear = (traj["u2"] == "work").astype(int)
    axes[1].step(t_h, gear, where="post", lw=0.6, color="tab:purple")
    axes[1].set_yticks([0, 1], ["road", "work"])
    axes[1].set_ylim(-0.3, 1.3)
    axes[1].set_ylabel("u2")
    axes[2].plot(t_h, traj["soc"], color="tab:green", lw=1.0)
    axes[2].axhline(0.5, color="grey", lw=0.6, ls=":")
    axes[2].axhline(0.15, color="grey", lw=0.6, ls="--")
    axes[2].set_ylim(0.1, 1.02)
    axes[2].set_ylabel("SoC [-]")
    n = POWER_MEAN_WINDOW_S
    tb = _block_mean(t_h, n)
    demand = (traj["traction_kw"] + traj["pto_kw"] + traj["hydraulic_kw"]).to_numpy()
    for col, label, color in (
        (demand, "load (traction + PTO + hydraulic)", "black"),
        (traj["ice_kw"].to_numpy(), "ICE", "tab:red"),
        (traj["generator_kw"].to_numpy(), "generator", "tab:orange"),
        (traj["battery_kw"].to_numpy(), "battery (> 0 discharge)", "tab:green"),
    ):
        axes[3].plot(tb, _block_mean(col, n), label=label, color=color, lw=0.9)
    axes[3].axhline(0, color="grey", lw=0.5)
    axes[3].set_ylabel(f"power [kW], {n}-s means")
    axes[3].set_xlabel("time of the working day [h]")
    axes[3].legend(loc="upper left", fontsize=8, ncol=2)
    for ax in axes:
        ax.grid(alpha=0.3)
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_configurations(conf: pd.DataFrame, refs: dict[str, dict[str, Any]], path: Path) -> Path:
    """J_total of every feasible configuration (sorted), split in control and components, with the references."""
    ok = conf[conf["feasible"]].sort_values("j_total_eur")
    fig, ax = plt.subplots(figsize=(11, 5))
    x = np.arange(len(ok))
    if len(ok):
        ax.bar(x, ok["j_components_eur"] / 1e3, color="tab:gray", label="J_components")
        ax.bar(x, ok["j_control_eur"] / 1e3, bottom=ok["j_components_eur"] / 1e3, color="tab:blue",
               label="J_control (lifetime)")  # fmt: skip
        labels = [
            f"{r.ice_kw:g}/{r.generator_kw:g}/{r.battery_kwh:g}/{r.gear_ratio:g}" for r in ok.itertuples()
        ]
        step = max(1, len(ok) // 40)
        ax.set_xticks(x[::step], labels[::step], rotation=90, fontsize=7)
    for (name, ref), color in zip(refs.items(), ("tab:red", "tab:green")):
        ax.axhline(ref["j_total_eur"] / 1e3, color=color, ls="--", lw=1.2,
                   label=f"{name}: {ref['j_total_eur'] / 1e3:.1f} k€")  # fmt: skip
    n_bad = int((~conf["feasible"]).sum())
    ax.set_title(f"J_global of the {len(ok)} feasible configurations ({n_bad} infeasible not shown); "
                 "labels ICE/GEN kW / battery kWh / G")  # fmt: skip
    ax.set_ylabel("J [k€]")
    ax.set_ylim(top=ax.get_ylim()[1] * 1.15)
    ax.legend(fontsize=8, loc="upper center", ncol=4)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_sweep(sweep: pd.DataFrame, path: Path) -> Path:
    """J_total of the hybrid optimum and the two references against each swept input."""
    names = list(dict.fromkeys(sweep["parameter"]))
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.8), squeeze=False)
    for ax, name in zip(axes[0], names):
        part = sweep[sweep["parameter"] == name].sort_values("value")
        for col, label, color in (
            ("hybrid_j_total_eur", "hybrid optimum", "tab:blue"),
            ("traditional_j_total_eur", "traditional", "tab:red"),
            ("electric_j_total_eur", "electric", "tab:green"),
        ):
            ax.plot(part["value"], part[col] / 1e3, marker="o", ms=3, label=label, color=color)
        ax.set_xlabel(name)
        ax.set_ylabel("J_total [k€]")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def optimum_title(summary: dict[str, Any]) -> str:
    """The optimum's sizes in one line (the trajectory figure's title); empty without an optimum."""
    o = summary.get("optimum")
    if not o:
        return ""
    return (f"optimum: ICE {o['ice_kw']:g} kW, GEN {o['generator_kw']:g} kW, battery {o['battery_kwh']:g} kWh, "
            f"G {o['gear_ratio']:g}")  # fmt: skip


def is_sizing_results(out_dir: Path) -> bool:
    """A sizing results folder: ``configurations.parquet`` and ``summary.json``."""
    return (Path(out_dir) / "configurations.parquet").is_file() and (Path(out_dir) / "summary.json").is_file()


def make_sizing_report(out_dir: Path, *, formats: Sequence[str] = ("png",),
                       progress: Callable[[str], None] | None = None) -> list[Path]:  # fmt: skip
    """Draw the figures of a sizing results folder into ``<out_dir>/figures/``; returns the written files."""
    out_dir = Path(out_dir)
    summary = json.loads((out_dir / "summary.json").read_text(encoding="utf-8"))
    refs = {name: summary[name] for name in ("traditional", "electric") if summary.get(name)}
    figdir = out_dir / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    if progress is not None:
        progress(f"drawing figures into {figdir} …")
    drawings: list[tuple[str, Callable[[Path], Path]]] = []
    conf = pd.read_parquet(out_dir / "configurations.parquet")
    drawings.append(("j_by_configuration", lambda p: plot_configurations(conf, refs, p)))
    if (out_dir / "trajectory.parquet").is_file():
        traj = pd.read_parquet(out_dir / "trajectory.parquet")
        drawings.append(("optimum_trajectory", lambda p: plot_trajectory(traj, p, title=optimum_title(summary))))
    if (out_dir / "sweep.parquet").is_file():
        sweep = pd.read_parquet(out_dir / "sweep.parquet")
        drawings.append(("sweep", lambda p: plot_sweep(sweep, p)))
    written = []
    for stem, draw in drawings:
        for fmt in formats:
            written.append(draw(figdir / f"{stem}.{fmt}"))
        if progress is not None:
            progress(f"drew {stem}")
    return written
