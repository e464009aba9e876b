"""Quickstart of the Python API: a variant of the base case built in code, run for 5 seasons, one figure.

The base case (experiments/uppsala_base.yaml, Lagnelöv et al. 2020) has one 50 kW charger for the CC system's two
vehicles. Here the CC system runs beside a copy of itself with a 100 kW charger, over seasons 1–5 of the bundled
Uppsala weather, and the T_D and T_spring distributions of the two are drawn with the report's own figure function.

Run it from anywhere: ``python examples/quickstart.py [OUT_DIR]`` (default ``quickstart_out``); it writes the
results store (runs.parquet …) into OUT_DIR/results and the figure into OUT_DIR/t_d_distribution.png.
"""

from __future__ import annotations

import sys
from pathlib import Path

import fleetsim
from fleetsim.paths import EXPERIMENTS_DIR
from fleetsim.report import fig_distribution, save_figure


def main(out_dir: str | Path = "quickstart_out", workers: int | None = 2) -> Path:
    """Run the variant and draw its figure; returns the figure's path."""
    out_dir = Path(out_dir)
    exp = fleetsim.load_experiment(EXPERIMENTS_DIR / "uppsala_base.yaml")
    cc = exp.system("CC")
    fast = cc.model_copy(update={
        "name": "CC-100kW",
        "energy_supply": cc.energy_supply.model_copy(update={"charger_power_kw": 100.0}),
    })
    variant = exp.model_copy(update={"name": "quickstart_cc_charger", "systems": (cc, fast)})

    res = fleetsim.run(variant, seasons="1-5", workers=workers, out=out_dir / "results")

    summary = res.summary()
    for _, row in summary.iterrows():
        print(f"{row['system']:>9}: T_D mean {row['t_d_days_mean']:.1f} d over {row['n_seasons']} seasons")
    fig = fig_distribution(res)
    (path,) = save_figure(fig, out_dir, "t_d_distribution", ["png"])
    print(f"figure: {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
