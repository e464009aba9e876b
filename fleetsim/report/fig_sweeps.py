"""Figures of a sweep: T_D against each swept path, and the factorial panels and gains."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.figure import Figure

from fleetsim.report.results import Results
from fleetsim.report.style import (
    PANEL_PRIORITY,
    REF_GREYS,
    REF_STYLES,
    TD,
    TSPRING,
    common_notes,
    fmt_value,
    is_numeric,
    note,
    path_label,
    path_parts,
    sorted_values,
    system_colour,
    value_label,
)
from fleetsim.report.tables import (
    reference_rows,
    season_means,
    step_gains,
    sweep_rows,
    sweep_stats,
)


# --------------------------------------------------------------------------- 3. sweeps
def _x_positions(values: list[Any]) -> tuple[np.ndarray, list[str] | None]:
    """Numeric values are their own positions; others are spaced evenly with their text as tick labels."""
    if is_numeric(values):
        return np.asarray(values, dtype=float), None
    return np.arange(len(values), dtype=float), [fmt_value(v) for v in values]


def fig_sweep(res: Results, path: str) -> Figure | None:
    """Mean T_D and T_spring [days] against one swept path, a line per system, IQR over seasons as a band."""
    swept_systems = [s for s in res.systems if res.applies(s, path)]
    if not swept_systems:
        return None
    all_values = sorted_values(pd.concat([sweep_rows(res, s, path)[path] for s in swept_systems]))
    if not all_values:
        return None
    xs, ticklabels = _x_positions(all_values)
    fig = Figure(figsize=(11.0, 4.6), layout="constrained")
    axes = fig.subplots(1, 2, sharex=True)
    any_open = False
    for ax, col, name in ((axes[0], "t_d_days", TD), (axes[1], "t_spring_days", TSPRING)):
        marked = False
        for s in swept_systems:
            if _sweep_line(ax, res, s, path, col, all_values, xs, ring_label=not marked):
                marked = any_open = True
        for s in res.systems:
            if s in swept_systems:
                continue
            rows = reference_rows(res, s)
            if rows.empty:
                continue
            level = season_means(rows, [col])[col].mean()
            ax.axhline(level, color=system_colour(res, s), linestyle="--", linewidth=1.2, label=f"{s} (not swept)")
        ax.set_xlabel(path_label(path))
        ax.set_ylabel(f"mean {name} [days]")
        ax.set_title(name, fontsize=10)
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
        if ticklabels is not None:
            ax.set_xticks(xs, ticklabels)
        elif len(xs) <= 12:
            ax.set_xticks(xs, [fmt_value(v) for v in all_values])
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize=8, frameon=False)
    how = ("factorial sweep: mean over all values of the other swept parameters" if res.mode == "factorial"
           else "one-at-a-time sweep: the other swept parameters at their base values")
    if len(res.swept) == 1:
        how = "single swept parameter"
    fig.suptitle(res.title(f"{res.experiment}: {TD} and {TSPRING} against {path_parts(path)[0]}\n({how})"), fontsize=11)
    notes = ["Lines: mean over seasons; bands: interquartile range over seasons."]
    if any_open:
        notes.append(f"Red rings: points where some seasons did not finish all work; their {TD} counts to the end of "
                     "the weather record (a lower bound).")
    if any(s not in swept_systems for s in res.systems):
        notes.append("Dashed: systems this parameter does not apply to, "
                     + ("averaged over all their sweep points." if res.mode == "factorial" else "at their base point."))
    note(fig, notes + common_notes(res, used_base=False))
    return fig


def _sweep_line(ax: Any, res: Results, system: str, path: str, col: str, all_values: list[Any], xs: np.ndarray, *,
                ring_label: bool) -> bool:
    """One system's line of :func:`fig_sweep`: the mean of ``col`` [days] over seasons with its IQR band, and an open
    red ring where some seasons left work undone (labelled when ``ring_label``). Returns whether it drew a ring."""
    stats = sweep_stats(res, system, path, col)
    if stats.empty:
        return False
    # Every value of the path, so that a value where every run failed is a gap in the line.
    stats = stats.set_index(path).reindex(all_values)
    mean, q1, q3 = (stats[c].to_numpy(dtype=float) for c in ("mean", "q1", "q3"))
    colour = system_colour(res, system)
    ax.plot(xs, mean, marker="o", ms=4, color=colour, label=system)
    ax.fill_between(xs, q1, q3, color=colour, alpha=0.15, linewidth=0)
    # points over seasons that left work undone: a large open red ring, in the legend
    rows = sweep_rows(res, system, path)
    done = rows.assign(c=rows["complete"].astype(float)).groupby(path)["c"].mean().reindex(all_values)
    open_ = done.to_numpy(dtype=float) < 1.0
    if not open_.any():
        return False
    ax.scatter(xs[open_], mean[open_], s=90, facecolors="none", edgecolors="#d62728", linewidths=1.6,
               zorder=5, label="not every season finished" if ring_label else None)
    return True


# --------------------------------------------------------------------------- 4. factorial panels
def _panel_roles(res: Results) -> tuple[list[str], str, str | None, str] | None:
    """(row systems, x path, column path or None, line path) of the factorial panels, or None."""
    ranked = sorted(res.swept, key=lambda p: (PANEL_PRIORITY.index(p) if p in PANEL_PRIORITY else len(PANEL_PRIORITY),
                                              res.swept.index(p)))
    best: tuple[list[str], list[str]] | None = None
    for x in ranked:
        rows = [s for s in res.systems if res.applies(s, x)]
        common = [p for p in ranked if rows and all(res.applies(s, p) for s in rows)]
        if len(common) >= 2 and (best is None or len(common) > len(best[1])):
            best = (rows, common)
        if best is not None:
            break
    if best is None:
        return None
    rows, common = best
    x = common[0]
    if len(common) >= 3:
        return rows, x, common[1], common[2]
    return rows, x, None, common[1]


def fig_factorial_panels(res: Results) -> Figure | None:
    """Small multiples of mean T_D [days] against the first swept path, one panel per system (row) and value of
    the second path (column), a line per value of the third; the rest averaged over all their values."""
    if res.mode != "factorial":
        return None
    roles = _panel_roles(res)
    if roles is None:
        return None
    systems, x_path, col_path, line_path = roles
    ok = res.ok
    col_values: list[Any] = sorted_values(ok[col_path]) if col_path else [None]
    line_values = sorted_values(ok[line_path])
    x_values = sorted_values(ok[x_path])
    xs, ticklabels = _x_positions(x_values)
    if col_path is None:
        n_rows, n_cols = 1, len(systems)
    else:
        n_rows, n_cols = len(systems), len(col_values)
    fig = Figure(figsize=(2.6 * n_cols + 2.2, 2.4 * n_rows + 1.6), layout="constrained")
    axes = np.atleast_2d(fig.subplots(n_rows, n_cols, sharex=True, sharey=True, squeeze=False))
    cmap_values = np.linspace(0.15, 0.95, max(len(line_values), 2))
    line_colours = {v: _viridis(c) for v, c in zip(line_values, cmap_values)}
    averaged = sorted({p for s in systems for p in res.applying[s]} - {x_path, col_path, line_path})
    ref_levels = _reference_levels(res, systems, line_path)
    for i, s in enumerate(systems):
        rows_s = ok[(ok["system"] == s) & ok[x_path].notna()]
        for j, cv in enumerate(col_values):
            ax = axes[0, i] if col_path is None else axes[i, j]
            sub = rows_s if col_path is None else rows_s[rows_s[col_path] == cv]
            _panel_lines(ax, sub, x_path, x_values, xs, line_path, line_values, line_colours)
            for k, (r, level) in enumerate(ref_levels.items()):
                ax.axhline(level, color=REF_GREYS[k % len(REF_GREYS)], linestyle=REF_STYLES[k % len(REF_STYLES)],
                           linewidth=1.1, label=f"{r} (reference)")
            title = s if col_path is None else f"{s}, {value_label(col_path, cv)}"
            ax.set_title(title, fontsize=9)
            ax.grid(alpha=0.3)
            if ticklabels is not None:
                ax.set_xticks(xs, ticklabels)
            elif len(xs) <= 8:
                ax.set_xticks(xs, [fmt_value(v) for v in x_values], fontsize=8)
            if (col_path is None and i == 0) or (col_path is not None and j == 0):
                ax.set_ylabel(f"mean {TD} [days]")
            if col_path is None or i == n_rows - 1:
                ax.set_xlabel(path_label(x_path), fontsize=9)
    axes[0, 0].set_ylim(bottom=0)
    _merged_legend(fig, axes)
    title = f"{res.experiment}: mean {TD} over seasons across the factorial"
    if averaged:
        title += ("\n(averaged over all values of " + ", ".join(path_parts(p)[1] for p in averaged)
                  + " where they apply)")
    fig.suptitle(res.title(title), fontsize=11)
    notes = []
    if ref_levels:
        notes.append("Grey lines: reference systems the x parameter does not apply to, averaged over their other "
                     "sweep values (" + "; ".join(f"{r}: {level:.0f} d" for r, level in ref_levels.items()) + ").")
    notes.append("Where the lines flatten, more of that parameter no longer shortens the season; the gap between "
                 "lines is what one more of the line parameter buys.")
    note(fig, notes + common_notes(res, used_base=False))
    return fig


def _reference_levels(res: Results, systems: list[str], line_path: str) -> dict[str, float]:
    """Mean T_D [days] of each reference system (one the x parameter does not apply to, e.g. diesel against
    charger power), drawn as one flat line: at the base value of the line parameter when it applies to it,
    averaged over its other sweep values. Keyed by the legend name."""
    levels: dict[str, float] = {}
    for s in res.systems:
        if s in systems:
            continue
        rows = res.ok[res.ok["system"] == s]
        if res.applies(s, line_path) and line_path in res.base.get(s, {}):
            rows = rows[rows[line_path] == res.base[s][line_path]]
            ref_name = f"{s}, {value_label(line_path, res.base[s][line_path])}"
        else:
            ref_name = s
        if not rows.empty:
            levels[ref_name] = float(season_means(rows, ["t_d_days"])["t_d_days"].mean())
    return levels


def _panel_lines(ax: Any, sub: pd.DataFrame, x_path: str, x_values: list[Any], xs: np.ndarray, line_path: str,
                 line_values: list[Any], line_colours: dict[Any, Any]) -> None:
    """One panel's lines: mean T_D [days] against the x path per value of the line path, an open red circle
    where not every season finished."""
    for lv in line_values:
        part = sub[sub[line_path] == lv]
        if part.empty:
            continue
        per = season_means(part.assign(complete=part["complete"].astype(float)), ["t_d_days", "complete"],
                           by=[x_path])
        # Every x value, so that a point where every run failed is a gap in the line, not bridged.
        mean = per.groupby(x_path)["t_d_days"].mean().reindex(x_values).to_numpy(dtype=float)
        ax.plot(xs, mean, marker="o", ms=3, color=line_colours[lv], label=value_label(line_path, lv))
        open_ = per.groupby(x_path)["complete"].mean().reindex(x_values).to_numpy(dtype=float) < 1.0
        if open_.any():
            ax.scatter(xs[open_], mean[open_], s=40, facecolors="none", edgecolors="#d62728",
                       linewidths=1.2, zorder=5, label="not every season finished")


def _merged_legend(fig: Figure, axes: np.ndarray) -> None:
    """One legend for all panels, right of them: every label once, in first-seen order."""
    handles, labels = {}, []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    fig.legend([handles[lab] for lab in labels], labels, loc="outside right center", fontsize=8, frameon=False)


def _viridis(x: float) -> tuple[float, float, float, float]:
    return colormaps["viridis"](x)


def fig_factorial_gains(res: Results) -> Figure | None:
    """Days of T_D saved by each step up of every numeric swept path, per system: paired over seasons,
    replicates and every combination of the other swept values, then averaged."""
    if res.mode != "factorial":
        return None
    ok = res.ok
    panels = []
    for path in res.swept:
        values = sorted_values(ok[path])
        if len(values) >= 2 and is_numeric(values):
            panels.append((path, values))
    if not panels or len(res.swept) < 2:
        return None
    n_cols = min(3, len(panels))
    n_rows = math.ceil(len(panels) / n_cols)
    fig = Figure(figsize=(4.2 * n_cols + 1.6, 3.0 * n_rows + 1.2), layout="constrained")
    axes = fig.subplots(n_rows, n_cols, squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (path, values) in zip(axes.flat, panels):
        systems = [s for s in res.systems if res.applies(s, path)]
        width = min(0.8 / max(len(systems), 1), 0.3)
        steps = [f"{fmt_value(a)}→{fmt_value(b)}" for a, b in zip(values[:-1], values[1:])]
        for k, s in enumerate(systems):
            gains = step_gains(res, s, path, values)
            x = np.arange(len(steps)) + width * (k + 0.5 - len(systems) / 2)
            ax.bar(x, gains, width=width, color=system_colour(res, s), label=s)
            for xi, g in zip(x, gains):
                if not np.isnan(g):
                    ax.annotate(f"{g:.0f}" if abs(g) >= 10 else f"{g:.1f}", (xi, g), xytext=(0, 2 if g >= 0 else -2), textcoords="offset points",
                                ha="center", va="bottom" if g >= 0 else "top", fontsize=7)
        ax.axhline(0.0, color="black", linewidth=0.8)
        ax.set_xlim(-0.5, len(steps) - 0.5)
        ax.set_xticks(np.arange(len(steps)), steps, fontsize=8, rotation=0 if len(steps) <= 5 else 30)
        ax.set_xlabel(f"step of {path_label(path)}", fontsize=9)
        ax.set_ylabel(f"{TD} saved [days]")
        ax.margins(y=0.12)
        ax.grid(axis="y", alpha=0.3)
    handles, labels = {}, []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    fig.legend([handles[lab] for lab in labels], labels, loc="outside right center", fontsize=8, frameon=False)
    fig.suptitle(res.title(f"{res.experiment}: days of {TD} saved by each step up of a swept parameter"), fontsize=11)
    note(fig, [
        f"Each bar: mean of {TD}(lower value) − {TD}(higher value) over seasons, replicates and every combination of "
        "the other swept values (paired differences). Near zero or negative: the extra charger, battery capacity "
        "or vehicle no longer pays off in season length.",
    ] + common_notes(res, used_base=False))
    return fig

