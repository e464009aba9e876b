"""Policies compared on the same weather (issue 12): paired per-season differences against the study's policy.

An experiment that varies an operating policy one at a time (a ``one_at_a_time`` sweep over ``dispatch`` or
``charging.kind``; ``experiments/policies.yaml``) runs every variant on the same seasons. So each variant's run
is paired with the run under the study's policy of the same system, season and replicate. The difference
variant − study of each metric is summarised per system and variant:
- its mean and median;
- a bootstrap 95 % interval of the mean (percentile method, :data:`N_BOOTSTRAP` resamples of the seasons, a fixed
  seed so that the table is the same on every run);
- the completion rates of both.

**Systems against systems.** The experiment's ``compare`` (variant system → reference system; the manifest's
``compare``, :attr:`Results.compare`) adds one row per pair with path ``system``: the variant system's runs at its
base point (:func:`base_point_rows`; the policies as the system is written, the study's unless it says otherwise)
paired with the reference system's runs of the same season and replicate.

**Charger utilisation** ``charger_utilisation`` [-], the share of the chargers' time in the active season that
they serve a vehicle, from stored columns (:func:`charger_utilisation`):

    U = (t_charge · N_V · 24) / (N_C · T_D · 24)

- t_charge [d]: ``charge_days``, the mean over the vehicles of the days in state ``charge``. With a
  ``conductive`` supply a vehicle holds a charger exactly while it is in state ``charge`` (its session is booked
  on one charger for its length), so t_charge · N_V is the chargers' busy time.
- N_V, N_C [-]: the run's ``vehicles.count`` and ``energy_supply.chargers`` where they are swept, else the system
  as written (the manifest's ``supplies``); U is NaN when neither says (an older manifest).
- T_D [d]: ``t_d_days``, the season start to the last task's completion less the idle gaps between periods. A
  session after the last task's completion (the last drive home and charge) is in t_charge but not in T_D, so U
  overstates the share by those few hours.
- Other supplies: NaN. Under ``battery_exchange`` the state ``charge`` is the swap; the chargers serve the
  depleted batteries, not the vehicles, and the records do not hold their busy hours. Under ``pump`` and
  ``pump_and_charger`` it is the refuel (a hybrid plugs into a charger only when one is free, outside the state).

``policies.csv`` in the results folder holds the table (:func:`write_policy_table`). Reads only stored results.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd

from fleetsim.report.results import Results, per_results

log = logging.getLogger(__name__)

#: The policy paths a one-at-a-time sweep may vary, and the study's policy of each (the reference).
POLICY_PATHS: dict[str, str] = {"dispatch": "slot_then_field", "charging.kind": "profile"}

#: The metrics compared: T_D, T_spring, the grid energy, the road transport and the charge queue [d, kWh], and the
#: charger utilisation [-] (:func:`charger_utilisation`).
METRICS: tuple[str, ...] = ("t_d_days", "t_spring_days", "grid_energy_kwh", "transport_days", "charge_queue_days",
                            "charger_utilisation")

#: The path of a ``compare`` row: a system against another system.
SYSTEM_PATH = "system"

#: Energy supplies whose chargers serve the vehicles themselves: a vehicle in state ``charge`` holds one charger.
VEHICLE_CHARGERS: tuple[str, ...] = ("conductive",)

#: Bootstrap resamples of the seasons, and the seed of their generator.
N_BOOTSTRAP = 2000
BOOTSTRAP_SEED = 20240917

_PAIR_KEYS = ["season", "replicate"]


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


def _per_row(rows: pd.DataFrame, path: str, fallback: pd.Series) -> pd.Series:
    """The row's swept value of ``path`` where it has one, else ``fallback`` (the system as written)."""
    if path not in rows.columns:
        return fallback
    return rows[path].astype(object).where(rows[path].notna(), fallback)


def charger_utilisation(res: Results, rows: pd.DataFrame) -> pd.Series:
    """Per run row: the chargers' utilisation U = t_charge N_V / (N_C T_D) [-] (module docstring); NaN unless the
    supply is ``conductive`` and N_V, N_C and T_D > 0 are known."""
    supply = rows["system"].map(lambda s: res.supplies.get(s, {}))
    kind = _per_row(rows, "energy_supply.kind", supply.map(lambda d: d.get("kind")))
    n_v = pd.to_numeric(_per_row(rows, "vehicles.count", supply.map(lambda d: d.get("vehicles"))), errors="coerce")
    n_c = pd.to_numeric(_per_row(rows, "energy_supply.chargers", supply.map(lambda d: d.get("chargers"))),
                        errors="coerce")
    t_d = pd.to_numeric(rows["t_d_days"], errors="coerce")
    u = rows["charge_days"].astype(float) * n_v.astype(float) / (n_c.astype(float) * t_d.astype(float))
    valid = kind.isin(VEHICLE_CHARGERS) & (n_c > 0) & (t_d > 0)
    return u.where(valid, np.nan).astype(float)


def with_utilisation(res: Results, rows: pd.DataFrame) -> pd.DataFrame:
    """``rows`` with the column ``charger_utilisation`` [-] (:func:`charger_utilisation`)."""
    if rows.empty or "charge_days" not in rows.columns:
        return rows.assign(charger_utilisation=np.nan)
    return rows.assign(charger_utilisation=charger_utilisation(res, rows))


def base_point_rows(res: Results, system: str) -> pd.DataFrame:
    """The ok runs of ``system`` at its base point (:meth:`Results.base_rows`), one per season and replicate.

    A one-at-a-time sweep runs the base case once per path it varies (``dispatch: slot_then_field`` with
    ``charging.kind`` null, ``charging.kind: profile`` with ``dispatch`` null): the run of a row with every swept
    path null comes first, then the one of the earliest swept path (the deterministic model gives the same
    results in each). A system no swept path applies to has one run per season and replicate, its policies as
    written.
    """
    rows = res.base_rows(system)
    if rows.empty or not res.swept:
        return rows.drop_duplicates(_PAIR_KEYS)
    filled = rows[list(res.swept)].notna().to_numpy()
    rank = np.where(filled.any(axis=1), filled.argmax(axis=1), -1)
    return rows.iloc[np.argsort(rank, kind="stable")].drop_duplicates(_PAIR_KEYS).sort_index()


def _paired_row(head: dict[str, object], pairs: pd.DataFrame) -> dict[str, object]:
    """``head`` with the number of pairs, the statistics of the differences and both completion rates; ``pairs``
    holds the variant's columns and the reference's with the suffix ``_ref``."""
    row: dict[str, object] = {**head, "n_pairs": len(pairs)}
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    for m in METRICS:
        d = (pairs[m] - pairs[f"{m}_ref"]).to_numpy(dtype=float)
        d = d[~np.isnan(d)]
        row[f"d_{m}_mean"] = float(d.mean()) if d.size else np.nan
        row[f"d_{m}_median"] = float(np.median(d)) if d.size else np.nan
        row[f"d_{m}_lo"], row[f"d_{m}_hi"] = bootstrap_interval(d, rng)
    row["complete_reference"] = float(pairs["complete_ref"].astype(bool).mean()) if len(pairs) else np.nan
    row["complete_variant"] = float(pairs["complete"].astype(bool).mean()) if len(pairs) else np.nan
    return row


def _pair(variant: pd.DataFrame, reference: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    return variant.set_index(keys).merge(reference.set_index(keys), left_index=True, right_index=True, how="inner",
                                         suffixes=("", "_ref"))


@per_results
def policy_table(res: Results) -> pd.DataFrame:
    """One row per system, policy path and variant value: the paired differences of :data:`METRICS` against the
    study's policy (``d_<metric>_mean``, ``_median``, ``_lo``, ``_hi``), the number of pairs, and the completion
    rates under both (``complete_reference``, ``complete_variant``); then one row per ``compare`` pair (path
    ``system``, ``system`` and ``variant`` the variant system, ``reference`` the reference system; both at their
    base point, :func:`base_point_rows`; a pair naming a system without runs is left out). Empty when the results
    vary no policy and compare no systems."""
    rows = []
    keys = ["system", *_PAIR_KEYS]
    ok = with_utilisation(res, res.ok)
    for path in policy_paths(res):
        reference = POLICY_PATHS[path]
        others = [p for p in res.swept if p != path]
        # rows of this path's sweep: the path set; the other swept paths at their base (null)
        mine = ok[ok[path].notna() & ok[others].isna().all(axis=1)] if others else ok[ok[path].notna()]
        ref = mine[mine[path] == reference]
        for (system, value), variant in mine[mine[path] != reference].groupby(["system", path], sort=False):
            head = {"system": system, "path": path, "reference": reference, "variant": value}
            rows.append(_paired_row(head, _pair(variant, ref, keys)))
    for variant_system, reference_system in res.compare.items():
        if variant_system not in res.systems or reference_system not in res.systems:
            log.info("%s: compare %s → %s: a system without runs here", res.out_dir, variant_system,
                     reference_system)
            continue
        head = {"system": variant_system, "path": SYSTEM_PATH, "reference": reference_system,
                "variant": variant_system}
        variant, ref = (with_utilisation(res, base_point_rows(res, s)) for s in (variant_system, reference_system))
        rows.append(_paired_row(head, _pair(variant, ref, _PAIR_KEYS)))
    return pd.DataFrame(rows)


def write_policy_table(res: Results) -> list[Path]:
    """``policies.csv`` in the results folder (none when the results vary no policy and compare no systems)."""
    table = policy_table(res)
    if table.empty:
        return []
    path = res.out_dir / "policies.csv"
    tmp = path.with_suffix(".csv.tmp")
    table.to_csv(tmp, index=False)
    tmp.replace(path)
    return [path]
