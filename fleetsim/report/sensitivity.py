"""Global sensitivity indices from stored runs (issue 13, part 4): ``sobol.parquet`` or ``morris.parquet`` and the
figure ``sensitivity``.

An experiment with ``analysis:`` (:mod:`fleetsim.config.analysis`) ran one sweep point per sample row. Here the
sample is drawn again from the spec the manifest keeps; each row's output is the mean of a metric over its seasons
and replicates (a season where the metric is undefined, e.g. T_spring of an unfinished spring, is left out of the
mean); SALib computes the indices per system and output metric:

- ``sobol``: first-order S1 and total ST with their 95 % confidence half-widths (SALib's bootstrap, seeded);
- ``morris``: μ* (mean absolute elementary effect), its confidence half-width, μ and σ.

A system's row whose parameters are not all applied (a parameter the system lacks is inert for it) keeps the
sample's value for the analysis: its index is then ≈ 0, as it should be. Reads only stored results.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from fleetsim.config.analysis import AnalysisSpec, analysis_sample, sample_values
from fleetsim.report.results import Results, per_results


def analysis_spec(res: Results) -> AnalysisSpec | None:
    """The analysis of the results (None for any other experiment)."""
    data = res.manifest.get("analysis")
    return AnalysisSpec.model_validate(data) if isinstance(data, dict) else None


def sobol_indices(problem: dict[str, Any], y: np.ndarray, seed: int) -> dict[str, np.ndarray]:
    """SALib's first-order and total Sobol' indices of ``y`` (the outputs of :func:`analysis_sample`'s rows)."""
    from SALib.analyze import sobol

    out = sobol.analyze(problem, np.asarray(y, dtype=float), calc_second_order=False, seed=seed)
    return {k: np.asarray(out[k]) for k in ("S1", "S1_conf", "ST", "ST_conf")}


def morris_indices(problem: dict[str, Any], x: np.ndarray, y: np.ndarray, levels: int, seed: int) -> dict[str, np.ndarray]:
    """SALib's Morris screening of ``y``: μ*, its confidence half-width, μ and σ per input."""
    from SALib.analyze import morris

    out = morris.analyze(problem, np.asarray(x, dtype=float), np.asarray(y, dtype=float), num_levels=levels, seed=seed)
    return {k: np.asarray(out[k]) for k in ("mu_star", "mu_star_conf", "mu", "sigma")}


def row_outputs(res: Results, spec: AnalysisSpec, system: str, output: str,
                sample: np.ndarray | None = None) -> np.ndarray:
    """Per sample row, the mean of ``output`` over the system's runs at that row's values (NaN when none);
    ``sample``: the spec's sample when the caller has drawn it already."""
    runs = res.ok[res.ok["system"] == system]
    applying = [p for p in spec.parameters if p in runs.columns and runs[p].notna().any()]
    means = runs.groupby(applying, dropna=False)[output].mean() if applying else None
    sample = analysis_sample(spec) if sample is None else sample
    out = np.full(len(sample), np.nan)
    for i, row in enumerate(sample):
        values = dict(sample_values(spec, row))
        if means is None:
            out[i] = runs[output].mean()
            continue
        key = tuple(values[p] for p in applying)
        out[i] = means.get(key if len(key) > 1 else key[0], np.nan)
    return out


@per_results
def sensitivity_table(res: Results) -> pd.DataFrame:
    """One row per system, output metric and parameter: the indices of the method (empty without an analysis, or
    for an output that is undefined at some sample row)."""
    spec = analysis_spec(res)
    if spec is None:
        return pd.DataFrame()
    problem = spec.problem()
    x = analysis_sample(spec)
    rows = []
    for system in res.systems:
        for output in spec.outputs:
            if output not in res.ok.columns:
                continue
            y = row_outputs(res, spec, system, output, x)
            if not np.all(np.isfinite(y)):  # (the indices need every row: this output is left out)
                continue
            if spec.method == "sobol":
                ix = sobol_indices(problem, y, spec.seed)
            else:
                ix = morris_indices(problem, x, y, spec.levels, spec.seed)
            for j, name in enumerate(problem["names"]):
                rows.append({"system": system, "output": output, "parameter": name,
                             **{k: float(v[j]) for k, v in ix.items()}})
    return pd.DataFrame(rows)


def write_sensitivity(res: Results) -> list[Path]:
    """``sobol.parquet`` or ``morris.parquet`` in the results folder (nothing without an analysis)."""
    spec = analysis_spec(res)
    table = sensitivity_table(res)
    if spec is None or table.empty:
        return []
    path = res.out_dir / f"{spec.method}.parquet"
    tmp = path.with_suffix(".parquet.tmp")
    table.to_parquet(tmp, index=False)
    tmp.replace(path)
    return [path]


def fig_sensitivity(res: Results) -> Figure | None:
    """Per system and output metric, the indices of each parameter as horizontal bars (Sobol': S1 and ST with
    their confidence half-widths; Morris: μ* with its half-width, σ as a marker)."""
    spec = analysis_spec(res)
    table = sensitivity_table(res)
    if spec is None or table.empty:
        return None
    panels = list(table.groupby(["system", "output"], sort=False))
    fig = Figure(figsize=(5.0 * min(len(panels), 3), 0.5 + 2.6 * ((len(panels) + 2) // 3)), layout="constrained")
    axes = fig.subplots((len(panels) + 2) // 3, min(len(panels), 3), squeeze=False).ravel()
    for ax, ((system, output), rows) in zip(axes, panels, strict=False):
        y = np.arange(len(rows))
        if spec.method == "sobol":
            ax.barh(y - 0.2, rows["S1"], 0.4, xerr=rows["S1_conf"], label="S1 (first order)", color="#4c72b0")
            ax.barh(y + 0.2, rows["ST"], 0.4, xerr=rows["ST_conf"], label="ST (total)", color="#dd8452")
            ax.set_xlabel("Sobol' index [-]")
        else:
            ax.barh(y, rows["mu_star"], 0.5, xerr=rows["mu_star_conf"], label="μ* (mean |effect|)", color="#4c72b0")
            ax.plot(rows["sigma"], y, "kd", label="σ (interaction, non-linearity)")
            ax.set_xlabel(f"Morris effect on {output}")
        ax.set_yticks(y, rows["parameter"], fontsize=8)
        ax.invert_yaxis()
        ax.set_title(f"{system}: {output}", fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    axes[0].legend(fontsize=8, loc="lower right")
    runs = len(analysis_sample(spec))
    fig.suptitle(f"{res.experiment}: global sensitivity ({spec.method}, {runs} sample rows × seasons)", fontsize=11)
    return fig
