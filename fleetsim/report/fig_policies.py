"""Figures of policies compared on the same weather (issue 12; the table: :mod:`fleetsim.report.policies`): the
T_spring distribution and the time split per system and policy variant, the study's policy first.

Both are drawn when the results have rows in ``policies.csv``: a one-at-a-time sweep over a policy path, or the
experiment's ``compare`` pairs of systems. A variant is what :func:`~fleetsim.report.policies.policy_table` pairs:
a system under one value of one policy path (the other swept paths at their base), or a system of a ``compare``
pair at its base point (its policies as written).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from fleetsim.report.policies import (
    POLICY_PATHS,
    base_point_rows,
    policy_paths,
    policy_table,
)
from fleetsim.report.results import Results
from fleetsim.report.style import (
    GOLDEN,
    STATE_COLOURS,
    TD,
    TSPRING,
    note,
    system_colour,
)
from fleetsim.report.tables import ACTIVE_STATES, SPRING_TARGET_DAYS, season_means

#: The label of a system's runs under the study's policy (the reference of its policy variants).
STUDY_LABEL = "study's policy"
#: The same, for a system whose own policy (as written, its base point) is not the study's.
BASE_LABEL = "base (as written)"
#: The per-vehicle states of ``vehicles.parquet`` (columns ``<state>_h``), in stacking order, with their labels.
TIME_STATES: tuple[tuple[str, str], ...] = (
    *((col.removesuffix("_days"), label) for col, label in ACTIVE_STATES),
    ("idle", "idle (no open task)"),
)
STATE_BAR_COLOURS: dict[str, str] = {
    **{col.removesuffix("_days"): colour for col, colour in STATE_COLOURS.items()},
    "idle": "#e4e4e4",
}
#: The bar label of a mobile battery-exchange supply's service vehicles (``vehicle`` < 0 in vehicles.parquet).
SERVICE_LABEL = "service vehicle"


@dataclass(frozen=True)
class PolicyVariant:
    """One box or bar of the policy figures: the ok runs of one system under one policy (or at its base)."""

    #: the figure's group: the system, or "<variant> vs <reference>" for a ``compare`` pair
    group: str
    #: the tick label: :data:`STUDY_LABEL`, "<path>: <value>", or the system of a ``compare`` pair
    label: str
    system: str
    rows: pd.DataFrame
    #: the group's reference (drawn first)
    reference: bool


def policy_variants(res: Results) -> list[PolicyVariant]:
    """Per system that has policy variants: its runs at its base point (the study's policy, unless the system is
    written with another: :data:`BASE_LABEL`), then each variant in the order of ``policy_table``; then per
    ``compare`` pair the reference system and the variant system at their base point."""
    out: list[PolicyVariant] = []
    ok = res.ok
    for system in res.systems:
        variants = []
        for path in policy_paths(res):
            if not res.applies(system, path):
                continue
            others = [p for p in res.swept if p != path]
            mine = ok[(ok["system"] == system) & ok[path].notna()]
            if others:
                mine = mine[mine[others].isna().all(axis=1)]
            for value in dict.fromkeys(mine[path]):
                if value != POLICY_PATHS[path]:
                    variants.append(PolicyVariant(system, f"{path}: {value}", system, mine[mine[path] == value], False))
        if variants:
            point = res.base.get(system, {})
            study = all(point.get(p, POLICY_PATHS[p]) == POLICY_PATHS[p] for p in policy_paths(res))
            label = STUDY_LABEL if study else BASE_LABEL
            out += [PolicyVariant(system, label, system, base_point_rows(res, system), True), *variants]
    for variant, reference in res.compare.items():
        group = f"{variant} vs {reference}"
        out += [PolicyVariant(group, reference, reference, base_point_rows(res, reference), True),
                PolicyVariant(group, variant, variant, base_point_rows(res, variant), False)]
    return out


def _drawn(res: Results) -> list[PolicyVariant]:
    """The variants to draw: none unless the results have policy rows (the condition of ``policies.csv``)."""
    if policy_table(res).empty:
        return []
    return [v for v in policy_variants(res) if not v.rows.empty]


def _notes(res: Results) -> list[str]:
    notes = []
    if res.compare:
        notes.append("A group 'A vs B' is a compare pair of the experiment: both systems at their base point, their "
                     "policies as written (the same runs as the first box or bar of their own group, if any).")
    if res.n_error:
        notes.append(f"{res.n_error} of {len(res.runs)} scenario-years with status 'error' are excluded.")
    if res.runs["replicate"].nunique() > 1:
        notes.append(f"{res.runs['replicate'].nunique()} replicates per season are averaged first.")
    return notes


# --------------------------------------------------------------------------- T_spring
def fig_policy_t_spring(res: Results) -> Figure | None:
    """Box plots of T_spring [days] over the seasons per system and policy variant (the study's policy first),
    every season as a point; None when the results have no policy rows."""
    variants = _drawn(res)
    if not variants:
        return None
    groups = list(dict.fromkeys(v.group for v in variants))
    pos, x, last = [], 0.0, None
    for v in variants:
        x += 1.0 if v.group == last or last is None else 1.8  # a gap between the groups
        pos.append(x)
        last = v.group
    data, n_unfinished, n_seasons = [], 0, 0
    for v in variants:
        per = season_means(v.rows, ["t_spring_days"])
        d = per["t_spring_days"].to_numpy(dtype=float) if "t_spring_days" in per else np.array([])
        n_unfinished += int(np.isnan(d).sum())
        n_seasons = max(n_seasons, len(per))
        data.append(d[~np.isnan(d)])
    fig = Figure(figsize=(max(7.5, 2.5 + 0.62 * len(variants)), 5.0), layout="constrained")
    ax = fig.subplots()
    boxes = ax.boxplot([d if d.size else np.array([np.nan]) for d in data], positions=pos, widths=0.6,
                       showfliers=False, patch_artist=True, medianprops={"color": "black", "linewidth": 1.5},
                       whiskerprops={"color": "#444444"}, capprops={"color": "#444444"})
    for box, v in zip(boxes["boxes"], variants):
        box.set_facecolor("#d9d9d9" if v.reference else "#f7f7f7")
        box.set_edgecolor("#444444")
    for i, (v, d) in enumerate(zip(variants, data)):
        jitter = ((np.arange(d.size) * GOLDEN) % 1.0 - 0.5) * 0.34
        ax.scatter(pos[i] + jitter, d, s=13, color=system_colour(res, v.system), alpha=0.8, zorder=3, linewidths=0)
        if d.size:
            ax.scatter([pos[i]], [d.mean()], marker="D", s=26, color="white", edgecolors="black", zorder=5,
                       label="mean" if i == 0 else None)
    for g in groups:
        xs = [p for p, v in zip(pos, variants) if v.group == g]
        # a compare pair's name on two lines: its group is two boxes wide
        ax.text(float(np.mean(xs)), 1.01, g.replace(" vs ", "\nvs "), transform=ax.get_xaxis_transform(),
                ha="center", va="bottom", fontsize=9, fontweight="bold")
        if xs[0] > pos[0]:
            ax.axvline(xs[0] - 0.9, color="#bbbbbb", linewidth=0.8)
    ax.axhline(SPRING_TARGET_DAYS, color="#d62728", linestyle="--", linewidth=1, zorder=2,
               label=f"study's target: mean {TSPRING} ≤ {SPRING_TARGET_DAYS:.0f} d")
    ax.set_xticks(pos, [v.label for v in variants], rotation=30, ha="right", fontsize=8)
    ax.set_xlim(pos[0] - 0.8, pos[-1] + 0.8)
    ax.set_ylim(bottom=0)
    ax.set_ylabel(f"{TSPRING} [days]")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fig.suptitle(res.title(f"{res.experiment}: {TSPRING} per system and policy over {n_seasons} seasons"),
                 fontsize=12)
    notes = ["Boxes: quartiles and median over seasons, whiskers 1.5 IQR, points one per season. The grey box of "
             "each group is its reference: in a system's group the study's policy ("
             + ", ".join(f"{path} {value}" for path, value in POLICY_PATHS.items())
             + "), in a compare pair the reference system; the others are the variants of policies.csv, paired "
             "with it season by season there."]
    if n_unfinished:
        notes.append(f"{n_unfinished} box-seasons whose spring work was not finished (no {TSPRING}) are left out.")
    note(fig, notes + _notes(res))
    return fig


# --------------------------------------------------------------------------- time split
def _run_keys(rows: pd.DataFrame, keys: list[str]) -> pd.Series:
    """One text key per row from ``keys`` (nulls as their own value), to match vehicles to their runs."""
    parts = [rows[k].astype(object).where(rows[k].notna(), "\0").astype(str) for k in keys]
    key = parts[0]
    for p in parts[1:]:
        key = key + "\x1f" + p
    return key


def vehicle_rows(res: Results, runs: pd.DataFrame) -> pd.DataFrame:
    """The rows of ``vehicles.parquet`` of the runs ``runs`` (matched on system, swept paths, season, replicate)."""
    vehicles = res.vehicles
    if vehicles.empty or runs.empty:
        return vehicles.iloc[0:0]
    keys = [k for k in ("system", *res.swept, "season", "replicate") if k in vehicles.columns and k in runs.columns]
    return vehicles[_run_keys(vehicles, keys).isin(set(_run_keys(runs, keys)))]


def mean_split_days(vehicles: pd.DataFrame) -> pd.Series:
    """The mean days per vehicle and season in each state of :data:`TIME_STATES` [d]: the vehicles (and
    replicates) of a season averaged first, then the seasons."""
    cols = [f"{state}_h" for state, _ in TIME_STATES if f"{state}_h" in vehicles.columns]
    per = vehicles.groupby("season")[cols].mean().mean() / 24.0
    return per.rename(lambda c: c.removesuffix("_h"))


def fig_policy_time_split(res: Results) -> Figure | None:
    """Horizontal stacked bars per system and policy variant: the mean days per vehicle in each state (field work,
    transport, charge, charge queue, weather, rest, idle; ``vehicles.parquet``), the study's policy first; a mobile
    battery-exchange supply's service vehicles as a bar of their own. None without policy rows or vehicle rows."""
    variants = _drawn(res)
    # (label, bold heading?, split or None)
    bars: list[tuple[str, bool, pd.Series | None]] = []
    last = None
    for v in variants:
        vehicles = vehicle_rows(res, v.rows)
        if vehicles.empty:
            continue
        if v.group != last:
            bars.append((v.group, True, None))
            last = v.group
        tractors, service = vehicles[vehicles["vehicle"] >= 0], vehicles[vehicles["vehicle"] < 0]
        if not tractors.empty:
            bars.append((v.label, False, mean_split_days(tractors)))
        if not service.empty:
            bars.append((f"{v.label}: {SERVICE_LABEL}", False, mean_split_days(service)))
    if not any(split is not None for _, _, split in bars):
        return None
    # days per bar (rows) and state (columns, in stacking order); a heading row stays empty
    days = np.array([[float(np.nan_to_num(split.get(state, 0.0))) for state, _ in TIME_STATES] if split is not None
                     else [0.0] * len(TIME_STATES) for _, _, split in bars])
    drawn = np.array([split is not None for _, _, split in bars])
    fig = Figure(figsize=(10.0, 1.9 + 0.3 * len(bars)), layout="constrained")
    ax = fig.subplots()
    y = np.arange(len(bars))
    left = np.zeros(len(bars))
    for j, (state, label) in enumerate(TIME_STATES):
        ax.barh(y[drawn], days[drawn, j], left=left[drawn], height=0.7, color=STATE_BAR_COLOURS[state], label=label,
                edgecolor="white", linewidth=0.5)
        left += days[:, j]
    active = days[:, [j for j, (state, _) in enumerate(TIME_STATES) if state != "idle"]].sum(axis=1)
    for i in np.flatnonzero(drawn):
        ax.text(left[i] + 0.01 * left.max(), y[i], f"{active[i]:.0f} d active", va="center", fontsize=7)
    ax.set_yticks(y, [label for label, _, _ in bars])
    for tick, (_, heading, _) in zip(ax.get_yticklabels(), bars):
        if heading:
            tick.set_fontweight("bold")
    ax.invert_yaxis()
    ax.set_xlim(0, left.max() * 1.12)
    ax.set_xlabel("mean time per vehicle [days per season]")
    ax.grid(axis="x", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fig.suptitle(res.title(f"{res.experiment}: how each vehicle spends the season, per system and policy"),
                 fontsize=12)
    notes = [
        ("Bars: per system (bold) and policy variant, the days a vehicle spends in each state (vehicles.parquet), "
         "the vehicles of a season averaged, then the seasons; the first bar of a group is its reference (the "
         f"study's policy). Idle: no open task (between periods, after the last), not counted in {TD}; the text "
         "gives the active days (every state but idle)."),
    ]
    if any(SERVICE_LABEL in label for label, _, _ in bars):
        notes.append(f"'{SERVICE_LABEL}': the service vehicles of a mobile battery-exchange supply (negative "
                     "vehicle numbers), averaged on their own, not into the tractors.")
    note(fig, notes + _notes(res))
    return fig
