"""Figures over the seasons: the distribution of T_D and T_spring, spring finished by date, the time split."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from fleetsim.report.results import Results
from fleetsim.report.style import (
    GOLDEN,
    STATE_COLOURS,
    TD,
    TSPRING,
    common_notes,
    note,
    system_colour,
)
from fleetsim.report.tables import (
    ACTIVE_STATES,
    IDLE_STATE,
    SPRING_DATES,
    SPRING_TARGET_DAYS,
    days_after_start,
    season_means,
    spring_done_share,
)


# --------------------------------------------------------------------------- 1. distribution
def fig_distribution(res: Results) -> Figure | None:
    """Per system, box plots of T_D and T_spring [days] over seasons with every season as a point."""
    systems = [s for s in res.systems if not res.base_rows(s).empty]
    if not systems:
        return None
    fig = Figure(figsize=(max(8.6, 3.8 + 1.6 * len(systems)), 4.6), layout="constrained")
    axes = fig.subplots(1, 2)
    n_incomplete = 0
    n_seasons = 0
    for ax, col, title in (
        (axes[0], "t_d_days", f"{TD}: active field season"),
        (axes[1], "t_spring_days", f"{TSPRING}: spring, from its first workable hour"),
    ):
        data, flags, marked = [], [], False
        for s in systems:
            rows = res.base_rows(s).assign(complete=lambda d: d["complete"].astype(float))
            per = season_means(rows, [col, "complete"])
            data.append(per[col].to_numpy(dtype=float))
            flags.append(per["complete"].to_numpy() < 1.0)
        pos = np.arange(1, len(systems) + 1)
        clean = [d[~np.isnan(d)] for d in data]
        ax.boxplot(clean, positions=pos, widths=0.55, showfliers=False, patch_artist=True,
                   boxprops={"facecolor": "#f2f2f2", "edgecolor": "#444444"},
                   medianprops={"color": "black", "linewidth": 1.5}, whiskerprops={"color": "#444444"},
                   capprops={"color": "#444444"})
        for i, (s, d, bad) in enumerate(zip(systems, data, flags)):
            jitter = ((np.arange(d.size) * GOLDEN) % 1.0 - 0.5) * 0.32
            x = pos[i] + jitter
            ax.scatter(x[~bad], d[~bad], s=14, color=system_colour(res, s), alpha=0.8, zorder=3, linewidths=0)
            if bad.any():
                ax.scatter(x[bad], d[bad], s=30, marker="x", color="#d62728", zorder=4,
                           label=None if marked else "season not completed")
                marked = True
            ax.scatter([pos[i]], [clean[i].mean() if clean[i].size else np.nan], marker="D", s=28, color="white",
                       edgecolors="black", zorder=5, label="mean" if i == 0 else None)
        if col == "t_d_days":
            n_incomplete = int(sum(b.sum() for b in flags))
            n_seasons = max(len(d) for d in data)
        if col == "t_spring_days":
            ax.axhline(SPRING_TARGET_DAYS, color="#d62728", linestyle="--", linewidth=1, zorder=2,
                       label=f"study's target:\nmean {TSPRING} ≤ {SPRING_TARGET_DAYS:.0f} d")
        ax.set_xticks(pos, systems, rotation=0 if len(systems) <= 5 else 30)
        ax.set_ylabel(f"{TD if col == 't_d_days' else TSPRING} [days]")
        ax.set_title(title, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
        ax.set_ylim(bottom=0)
    handles: dict[str, Any] = {}
    for ax in axes:  # one legend for both panels, beside them, where it hides no season
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="outside right upper", fontsize=8, frameon=False)
    fig.suptitle(res.title(f"{res.experiment}: {TD} and {TSPRING} over {n_seasons} seasons per system"), fontsize=12)
    notes = ["Boxes: quartiles and median over seasons; whiskers 1.5 IQR; points: one per season.",
             f"Dashed line: the criterion of the study's base case, a mean {TSPRING} of about "
             f"{SPRING_TARGET_DAYS:.0f} days or less over the 30 seasons (Lagnelöv et al. 2020, §2.9)."]
    if n_incomplete:
        notes.append(f"{n_incomplete} system-seasons did not finish all work (×, see unfinished_ha in runs.parquet).")
    note(fig, notes + common_notes(res, used_base=True))
    return fig


# --------------------------------------------------------------------------- 1b. spring finished by date
def _date_label(mm_dd: str) -> str:
    month, day = map(int, mm_dd.split("-"))
    return f"{day} {('Jan', 'Feb', 'Mar', 'Apr', 'May', 'Jun', 'Jul', 'Aug', 'Sep', 'Oct', 'Nov', 'Dec')[month - 1]}"


def fig_spring_by_date(res: Results) -> Figure | None:
    """Per system, the share of seasons whose spring work was done by each date (a cumulative curve over the
    calendar), with the shares at 1, 10 and 20 May written out."""
    systems = [s for s in res.systems if not res.base_rows(s).empty and "first_workable_h" in res.runs]
    if not systems:
        return None
    start = res.season_start
    marks = [(d, days_after_start(d, start)) for d in SPRING_DATES]
    if any(x <= 0 for _, x in marks):  # seasons that start after the dates: the view does not apply
        return None
    last = days_after_start("06-15", start)
    days = np.linspace(0.0, last, int(last * 4) + 1)
    fig = Figure(figsize=(9.0, 4.8), layout="constrained")
    ax = fig.subplots()
    n_seasons = 0
    lines = []
    for s in systems:
        rows = res.base_rows(s)
        n_seasons = max(n_seasons, int(rows["season"].nunique()))
        share = spring_done_share(rows, days)
        at = spring_done_share(rows, np.array([x for _, x in marks]))
        colour = system_colour(res, s)
        ax.step(days, 100 * share, where="post", color=colour, linewidth=1.8,
                label=f"{s}: " + " / ".join(f"{100 * v:.0f} %" for v in at))
        ax.scatter([x for _, x in marks], 100 * at, color=colour, s=22, zorder=4)
        lines.append((s, at))
    for d, x in marks:
        ax.axvline(x, color="#777777", linestyle=":", linewidth=1)
        ax.text(x, 101, _date_label(d), ha="center", va="bottom", fontsize=8, color="#444444")
    ticks = [(start, 0.0)] + [(d, days_after_start(d, start)) for d in ("04-01", "04-15", "05-01", "05-15", "06-01",
                                                                          "06-15") if days_after_start(d, start) > 7]
    ax.set_xticks([x for _, x in ticks], [_date_label(d) for d, _ in ticks])
    ax.set_xlim(0, last)
    ax.set_ylim(0, 108)
    ax.set_ylabel("seasons with spring work done [%]")
    ax.set_xlabel(f"date (the season starts on {_date_label(start)})")
    ax.grid(alpha=0.3)
    ax.legend(title="done by " + " / ".join(_date_label(d) for d in SPRING_DATES), fontsize=8, title_fontsize=8,
              loc="upper left", frameon=False)
    fig.suptitle(res.title(f"{res.experiment}: when is spring done? (share of {n_seasons} seasons)"), fontsize=12)
    note(fig, [
        "Spring done: the last spring field-task completed (first workable hour of spring + "
        f"{TSPRING}); a season whose spring work was not finished counts as not done. Dotted lines: 1, 10 and "
        "20 May; the legend gives each system's share of seasons done by them.",
    ] + common_notes(res, used_base=True))
    return fig


# --------------------------------------------------------------------------- 2. time split
def fig_time_split(res: Results) -> Figure | None:
    """Stacked bars per system: mean days per vehicle in each active state; idle days written above."""
    table = []
    for s in res.systems:
        rows = res.base_rows(s)
        if rows.empty:
            continue
        per = season_means(rows, [c for c, _ in ACTIVE_STATES] + [IDLE_STATE, "t_d_days"])
        table.append((s, per.mean(numeric_only=True)))
    if not table:
        return None
    fig = Figure(figsize=(max(6.5, 3.8 + 1.2 * len(table)), 4.8), layout="constrained")
    ax = fig.subplots()
    pos = np.arange(len(table))
    bottom = np.zeros(len(table))
    for col, label in ACTIVE_STATES:
        vals = np.array([m.get(col, np.nan) for _, m in table], dtype=float)
        vals = np.nan_to_num(vals)
        ax.bar(pos, vals, bottom=bottom, width=0.6, color=STATE_COLOURS[col], label=label, edgecolor="white",
               linewidth=0.5)
        bottom += vals
    t_d = np.array([m.get("t_d_days", np.nan) for _, m in table], dtype=float)
    ax.scatter(pos, t_d, marker="_", s=900, color="black", linewidths=2, zorder=4)
    top = np.nanmax(np.concatenate([bottom, t_d]))
    for i, (_, m) in enumerate(table):
        idle = m.get(IDLE_STATE, np.nan)
        y = max(bottom[i], t_d[i] if not np.isnan(t_d[i]) else 0.0)
        text = f"{bottom[i]:.0f} d active" + ("" if np.isnan(idle) else f"\nidle {idle:.0f} d")
        ax.text(pos[i], y + 0.02 * top, text, ha="center", va="bottom", fontsize=8)
    ax.set_xticks(pos, [s for s, _ in table])
    ax.set_ylim(0, top * 1.18)
    ax.set_ylabel("mean time per vehicle [days per season]")
    ax.grid(axis="y", alpha=0.3)
    # Legend top-down in the order of the stack, then the T_D tick.
    handles, labels = ax.get_legend_handles_labels()
    handles = [*handles[::-1], Line2D([], [], color="black", linewidth=2)]
    labels = [*labels[::-1], f"mean {TD}"]
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    n = max(int(season_means(res.base_rows(s), ["t_d_days"])["season"].nunique()) for s, _ in table)
    fig.suptitle(res.title(f"{res.experiment}: how each vehicle spends the season (mean over {n} seasons)"),
                 fontsize=12)
    note(fig, [
        "Stacked: the vehicle's active states (weather = waiting at the farm for workable soil; rest = outside the "
        f"manned schedule). Idle time (no open task, e.g. between periods) is not active and not counted in {TD}, so "
        "it is left out of the stack and written above each bar.",
        "The weather is the same for every system, but a slower system is exposed to more of it: its work stretches "
        "over more days, so it meets more wet spells and waits longer for workable soil.",
        f"Black tick: mean {TD} of the system (the last task's completion, idle gaps removed); a vehicle's active days "
        "can be shorter when it finishes before the last task.",
    ] + common_notes(res, used_base=True))
    return fig

