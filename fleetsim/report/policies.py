"""Policies compared on the same weather (issue 12): paired per-season differences against the study's policy.

An experiment that varies an operating policy one at a time (a ``one_at_a_time`` sweep over ``dispatch`` or
``charging.kind``; ``experiments/policies.yaml``) runs every variant on the same seasons. So each variant's run
is paired with the run under the study's policy of the same system, season and replicate. The difference
variant − study of each metric is summarised per system and variant:
- its mean and median;
- a bootstrap 95 % interval of the mean (percentile method, :data:`N_BOOTSTRAP` resamples of the seasons, a fixed
  seed so that the table is the same on every run);
- the completion rates of both.

``policies.csv`` in the results folder holds the table (:func:`write_policy_table`). Reads only stored results.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from fleetsim.report.results import Results

#: The policy paths a one-at-a-time sweep may vary, and the study's policy of each (the reference).
POLICY_PATHS: dict[str, str] = {"dispatch": "slot_then_field", "charging.kind": "profile"}

#: The metrics compared: T_D, T_spring, the grid energy, the road transport and the charge queue [d, kWh].
METRICS: tuple[str, ...] = ("t_d_days", "t_spring_days", "grid_energy_kwh", "transport_days", "charge_queue_days")

#: Bootstrap resamples of the seasons, and the seed of their generator.
N_BOOTSTRAP = 2000
BOOTSTRAP_SEED = 20240917


def policy_paths(res: Results) -> tuple[str, ...]:
    """The policy paths of a one-at-a-time sweep (empty for any other experiment)."""
    if res.mode != "one_at_a_time":
        return ()
    return tuple(p for p in res.swept if p in POLICY_PATHS)


def bootstrap_interval(d: np.ndarray, rng: np.random.Generator, n: int = N_BOOTSTRAP) -> tuple[float, float]:
    """The percentile bootstrap 95 % interval of the mean of ``d`` (NaN for fewer than two values)."""
    if d.size < 2:
        return (np.nan, np.nan)
    means = d[rng.integers(0, d.size, size=(n, d.size))].mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    return float(lo), float(hi)


def policy_table(res: Results) -> pd.DataFrame:
    """One row per system, policy path and variant value: the paired differences of :data:`METRICS` against the
    study's policy (``d_<metric>_mean``, ``_median``, ``_lo``, ``_hi``), the number of pairs, and the completion
    rates under both (``complete_reference``, ``complete_variant``). Empty when the results vary no policy."""
    rows = []
    keys = ["system", "season", "replicate"]
    ok = res.ok
    for path in policy_paths(res):
        reference = POLICY_PATHS[path]
        others = [p for p in res.swept if p != path]
        # rows of this path's sweep: the path set; the other swept paths at their base (null)
        mine = ok[ok[path].notna() & ok[others].isna().all(axis=1)] if others else ok[ok[path].notna()]
        ref = mine[mine[path] == reference].set_index(keys)
        for (system, value), variant in mine[mine[path] != reference].groupby(["system", path], sort=False):
            pairs = variant.set_index(keys).merge(ref, left_index=True, right_index=True, how="inner",
                                                  suffixes=("", "_ref"))
            row: dict[str, object] = {"system": system, "path": path, "reference": reference, "variant": value,
                                      "n_pairs": len(pairs)}
            rng = np.random.default_rng(BOOTSTRAP_SEED)
            for m in METRICS:
                d = (pairs[m] - pairs[f"{m}_ref"]).to_numpy(dtype=float)
                d = d[~np.isnan(d)]
                row[f"d_{m}_mean"] = float(d.mean()) if d.size else np.nan
                row[f"d_{m}_median"] = float(np.median(d)) if d.size else np.nan
                row[f"d_{m}_lo"], row[f"d_{m}_hi"] = bootstrap_interval(d, rng)
            row["complete_reference"] = float(pairs["complete_ref"].astype(bool).mean()) if len(pairs) else np.nan
            row["complete_variant"] = float(pairs["complete"].astype(bool).mean()) if len(pairs) else np.nan
            rows.append(row)
    return pd.DataFrame(rows)


def write_policy_table(res: Results) -> list[Path]:
    """``policies.csv`` in the results folder (none when the results vary no policy)."""
    table = policy_table(res)
    if table.empty:
        return []
    path = res.out_dir / "policies.csv"
    tmp = path.with_suffix(".csv.tmp")
    table.to_csv(tmp, index=False)
    tmp.replace(path)
    return [path]
