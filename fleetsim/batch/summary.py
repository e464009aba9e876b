"""summary.csv (SPEC §13.1): per system and sweep point, statistics over seasons and replicates.

Columns: the key columns (``system`` and one per swept path), ``n_seasons`` (seasons with at least one ``ok`` run),
``n_runs`` (``ok`` runs: seasons × replicates), ``n_errors``, ``first_error`` (the message of the first failed
scenario-year, empty when none failed), ``n_complete``, ``includes_incomplete`` (the
statistics count runs that left work undone, their T_D to the end of the weather record); for ``t_d_days`` and
``t_spring_days``: ``_mean``, ``_median``, ``_std`` (sample standard deviation, ddof = 1), ``_p10``, ``_p90``
(linear interpolation); then ``_mean`` of the per-vehicle state days, the energy and the unfinished area. Error rows
count only in ``n_errors``; a NaN metric (e.g. T_spring of a season whose spring never ended) is left out of its
statistics.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

#: Metrics with the full set of statistics.
DISTRIBUTED = ("t_d_days", "t_spring_days")
#: Metrics summarised by their mean.
MEANS = (
    "field_work_days", "transport_days", "charge_days", "charge_queue_days", "weather_days", "rest_days",
    "idle_days", "grid_energy_kwh", "diesel_l", "wheel_energy_kwh", "unfinished_ha", "hours_per_ha",
)

#: The cost columns (an experiment with ``prices:``, fleetsim.batch.costs): mean and spread, only when present.
COSTS = ("cost_total_eur_per_ha", "cost_total_eur", "cost_capital_eur", "cost_energy_eur", "cost_maintenance_eur",
         "cost_labour_eur", "cost_timeliness_eur", "co2_kg")


def summarise(runs: pd.DataFrame, swept: Sequence[str]) -> pd.DataFrame:
    """The summary table of ``runs`` (as read from runs.parquet), in the order systems and points appear."""
    keys = ["system", *swept]
    rows = []
    if runs.empty:
        cols = [*keys, "n_seasons", "n_runs", "n_errors", "first_error", "n_complete", "includes_incomplete"]
        cols += [f"{m}_{s}" for m in DISTRIBUTED for s in ("mean", "median", "std", "p10", "p90")]
        cols += [f"{m}_mean" for m in MEANS]
        return pd.DataFrame(columns=cols)
    # one pass over plain arrays (a group's rows in table order, as groupby gives them; the same numpy calls per
    # group as on its frame slice: a Table 3 run has ~1,900 groups)
    grouped = runs.groupby(keys, sort=False, dropna=False)
    group_of = grouped.ngroup().to_numpy()
    order = np.argsort(group_of, kind="stable")
    bounds = np.flatnonzero(np.diff(group_of[order])) + 1
    ok_all = (runs["status"] == "ok").to_numpy()
    season = runs["season"].to_numpy()
    complete = runs["complete"].to_numpy()
    error = runs["error"].to_numpy() if "error" in runs else None
    metrics = {m: runs[m].to_numpy(dtype=float) for m in (*DISTRIBUTED, *MEANS, *COSTS) if m in runs}
    key_values = [runs[k].to_numpy() for k in keys]
    for idx in np.split(order, bounds):
        ok = idx[ok_all[idx]]
        row: dict[str, object] = {k: v[idx[0]] for k, v in zip(keys, key_values)}  # the group's key
        row["n_seasons"] = len(pd.unique(season[ok]))
        row["n_runs"] = len(ok)
        failed = idx[~ok_all[idx]]
        row["n_errors"] = len(failed)
        messages = [e for e in error[failed] if not pd.isna(e)] if error is not None else []
        row["first_error"] = str(messages[0]) if messages else ""
        row["n_complete"] = int(complete[ok].astype(bool).sum())
        # the statistics below count incomplete seasons with T_D to the end of the record (the study's
        # convention), never unmarked: this flag says so
        row["includes_incomplete"] = row["n_complete"] < row["n_runs"]
        for m in DISTRIBUTED:
            x = metrics[m][ok]
            x = x[~np.isnan(x)]
            row[f"{m}_mean"] = float(x.mean()) if x.size else np.nan
            row[f"{m}_median"] = float(np.median(x)) if x.size else np.nan
            row[f"{m}_std"] = float(x.std(ddof=1)) if x.size > 1 else np.nan
            row[f"{m}_p10"] = float(np.percentile(x, 10)) if x.size else np.nan
            row[f"{m}_p90"] = float(np.percentile(x, 90)) if x.size else np.nan
        for m in MEANS:
            x = metrics[m][ok] if m in metrics else np.array([])
            x = x[~np.isnan(x)]
            row[f"{m}_mean"] = float(x.mean()) if x.size else np.nan
        for m in COSTS:
            if m not in metrics:
                continue
            x = metrics[m][ok]
            x = x[~np.isnan(x)]
            row[f"{m}_mean"] = float(x.mean()) if x.size else np.nan
            row[f"{m}_p10"] = float(np.percentile(x, 10)) if x.size else np.nan
            row[f"{m}_p90"] = float(np.percentile(x, 90)) if x.size else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def format_errors(runs: pd.DataFrame, *, most: int = 5) -> str:
    """The failed scenario-years of a run table: how many, and each distinct message with its count."""
    failed = runs[runs["status"] != "ok"]
    if failed.empty:
        return ""
    messages = failed["error"].fillna("(no message)").astype(str)
    counts = messages.value_counts()
    lines = [f"{len(failed)} of {len(runs)} scenario-years failed (left out of the statistics):"]
    for message, n in counts.head(most).items():
        systems = ", ".join(dict.fromkeys(failed.loc[messages == message, "system"].astype(str)))
        lines.append(f"  {n} × [{systems}] {message}")
    if len(counts) > most:
        lines.append(f"  … and {len(counts) - most} more kinds of error (the 'error' column of runs.parquet)")
    return "\n".join(lines)


def format_table(summary: pd.DataFrame, swept: Sequence[str], *, max_rows: int = 40) -> str:
    """The study's Table 4 style: mean, median and std of T_D and T_spring per system (and sweep point), with the
    seasons that finished all work, the mean unfinished area and the energy per season; statistics over seasons
    that left work undone are marked ``*`` and explained under the table."""
    head = ["system", *swept, "complete", "T_D mean [d]", "T_D median [d]", "T_D std [d]",
            "T_spring mean [d]", "T_spring median [d]", "T_spring std [d]", "unfinished [ha]", "grid [kWh]",
            "diesel [L]"]
    priced = "cost_total_eur_per_ha_mean" in summary.columns  # (an experiment with a price book)
    if priced:
        head += ["cost mean [EUR/ha]", "cost p10–p90 [EUR/ha]", "CO2 [t]"]
    body: list[list[str]] = []
    marked = failed = False
    for _, r in summary.head(max_rows).iterrows():
        cells = [str(r["system"])]
        for p in swept:
            v = r[p]
            cells.append("–" if v is None or (isinstance(v, float) and np.isnan(v)) else f"{v:g}" if isinstance(v, float) else str(v))
        incomplete = bool(r.get("includes_incomplete", False))
        marked |= incomplete
        complete = f"{r['n_complete']}/{r['n_runs']}"
        if r["n_errors"]:
            complete += f" ({r['n_errors']} err)"
            failed = True
        cells.append(complete)
        for m in DISTRIBUTED:
            for s in ("mean", "median", "std"):
                v = r[f"{m}_{s}"]
                cells.append("–" if np.isnan(v) else f"{v:.1f}" + ("*" if incomplete else ""))
        for m, fmt in (("unfinished_ha_mean", "{:.1f}"), ("grid_energy_kwh_mean", "{:,.0f}"), ("diesel_l_mean", "{:,.0f}")):
            v = r.get(m, np.nan)
            cells.append("–" if v is None or np.isnan(v) else fmt.format(v))
        if priced:
            mean, p10, p90 = (r[f"cost_total_eur_per_ha_{s}"] for s in ("mean", "p10", "p90"))
            cells.append("–" if np.isnan(mean) else f"{mean:,.0f}")
            cells.append("–" if np.isnan(p10) else f"{p10:,.0f}–{p90:,.0f}")
            co2 = r.get("co2_kg_mean", np.nan)
            cells.append("–" if np.isnan(co2) else f"{co2 / 1000:,.1f}")
        body.append(cells)
    widths = [max(len(h), *(len(b[i]) for b in body)) if body else len(h) for i, h in enumerate(head)]
    lines = ["  ".join(h.rjust(w) if i else h.ljust(w) for i, (h, w) in enumerate(zip(head, widths)))]
    lines.append("  ".join("-" * w for w in widths))
    for b in body:
        lines.append("  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(b, widths))))
    if len(summary) > max_rows:
        lines.append(f"… {len(summary) - max_rows} more rows in summary.csv")
    lines.append("complete: seasons that finished all field work / seasons run; grid kWh and diesel L are per season.")
    if priced:
        lines.append("cost: the season's total cost per hectare of the farm (capital annualised, energy, maintenance, "
                     "labour, timeliness; docs/economics.md), its mean and 10-90 % range over the seasons; CO2 per season.")
    if marked:
        lines.append("* over seasons that include some that did not finish all work: their T_D counts to the end of the "
                     "weather record (a lower bound) and their work left undone is in 'unfinished'.")
    if failed:
        lines.append("err: scenario-years that failed; they are left out of the statistics (see the 'error' column of "
                     "runs.parquet).")
    return "\n".join(lines)
