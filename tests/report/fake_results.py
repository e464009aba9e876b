"""A small fake but realistic results folder (SPEC §13.1) for the report tests and for looking at the figures.

The numbers come from a crude closed-form model of the study farm (200 ha, ≈ 1400 field hours, field power
≈ 35 kW), not from the simulator: T_D grows with the weather of the season and with the time lost to charging
and queueing, so the sweeps show the expected shapes (more chargers, batteries and vehicles help less and less).

Run ``python tests/report/fake_results.py DIR [KIND]`` to write a folder by hand.
"""

from __future__ import annotations

import json
import sys
from itertools import product
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

#: The base case of the study (uppsala_base): N_V, P_C, E_R, N_C, N_B, D_F.
BASE: dict[str, Any] = {
    "vehicles.count": 2,
    "energy_supply.charger_power_kw": 50.0,
    "vehicles.battery.rated_kwh": 50.0,
    "energy_supply.chargers": 1,
    "energy_supply.additional_batteries": 1,
    "farm.fields.distance_km": 2.0,
}
ELECTRIC_ONLY = ("energy_supply.charger_power_kw", "vehicles.battery.rated_kwh", "energy_supply.chargers")
BES_ONLY = ("energy_supply.additional_batteries",)
SYSTEMS = ("CC", "BES", "Diesel-24", "Diesel-10")

SWEEPS: dict[str, tuple[str, dict[str, list[Any]]]] = {
    "base": ("none", {}),
    "factorial": ("factorial", {"energy_supply.charger_power_kw": [10.0, 25.0, 50.0, 100.0], "vehicles.count": [1, 2, 3]}),
    "factorial3": (
        "factorial",
        {
            "energy_supply.charger_power_kw": [10.0, 25.0, 50.0, 100.0],
            "vehicles.battery.rated_kwh": [25.0, 50.0, 100.0],
            "vehicles.count": [1, 2, 3],
            "energy_supply.additional_batteries": [1, 2],
        },
    ),
    "one_at_a_time": (
        "one_at_a_time",
        {
            "energy_supply.charger_power_kw": [10.0, 25.0, 50.0, 100.0],
            "vehicles.battery.rated_kwh": [25.0, 50.0, 100.0],
            "vehicles.count": [1, 2, 3, 4],
            "farm.fields.distance_km": [0.5, 2.0, 6.0, 10.0],
        },
    ),
}


def _applies(system: str, path: str) -> bool:
    if path in ELECTRIC_ONLY:
        return system in ("CC", "BES")
    if path in BES_ONLY:
        return system == "BES"
    return True


def _points(system: str, mode: str, params: dict[str, list[Any]]) -> list[dict[str, Any]]:
    paths = [p for p in params if _applies(system, p)]
    if mode == "none" or not paths:
        return [{}]
    if mode == "factorial":
        return [dict(zip(paths, vals)) for vals in product(*(params[p] for p in paths))]
    return [{p: v} for p in paths for v in params[p]]


def _row(system: str, point: dict[str, Any], weather: float, jitter: float) -> dict[str, Any]:
    cfg = {**BASE, **point}
    n_v = int(cfg["vehicles.count"])
    field_h = 1400.0 / n_v
    wheel_kwh = 1400.0 * 35.0
    if system in ("CC", "BES"):
        e_wheel = cfg["vehicles.battery.rated_kwh"] * 0.8 * 0.97 * 0.95 * 0.85
        trips = wheel_kwh / e_wheel / n_v
        battery_kwh = wheel_kwh / (0.97 * 0.95 * 0.85)
        charge_total_h = battery_kwh / (cfg["energy_supply.charger_power_kw"] * 0.95)
        chargers = int(cfg["energy_supply.chargers"])
        if system == "CC":
            charge_h = charge_total_h / n_v
            queue_h = charge_h * max(0.0, n_v / chargers - 1.0) * 0.6
        else:
            charge_h = trips * 10.0 / 60.0
            pool = n_v + int(cfg["energy_supply.additional_batteries"])
            # batteries recharge while the others work; the queue is the shortfall of the charger against use
            queue_h = max(0.0, charge_total_h / chargers - field_h * (pool - 1)) / n_v
        grid_kwh, diesel_l, charges, swaps, refuels = battery_kwh / 0.95, 0.0, trips * n_v, 0.0, 0.0
        if system == "BES":
            charges, swaps = 0.0, trips * n_v
    else:
        trips = wheel_kwh / (1315.0 * 0.3 * 0.85) / n_v
        charge_h, queue_h = trips * 2.6 / 60.0, 0.0
        grid_kwh, diesel_l, charges, swaps, refuels = 0.0, wheel_kwh / (0.3 * 0.85) / 10.0, 0.0, 0.0, trips * n_v
    transport_h = trips * 2.0 * cfg["farm.fields.distance_km"] / 22.1
    weather_h = 24.0 * 38.0 * weather
    rest_h = (field_h + transport_h + charge_h + queue_h) * 14.0 / 10.0 if system == "Diesel-10" else 0.0
    active_d = (field_h + transport_h + charge_h + queue_h + weather_h + rest_h) / 24.0
    t_d = active_d * (1.02 + 0.03 * jitter)
    complete = t_d <= 220.0
    t_d = min(t_d, 225.0)
    t_spring = t_d * (0.28 + 0.06 * jitter)
    return {
        "complete": complete,
        "t_d_days": t_d,
        "t_spring_days": t_spring,
        "t_summer_days": t_d * 0.2,
        "t_autumn_days": t_d * 0.5,
        "first_workable_h": 96.0 + 200.0 * weather,
        "grid_energy_kwh": grid_kwh * (1.0 + 0.02 * jitter),
        "diesel_l": diesel_l * (1.0 + 0.02 * jitter),
        "wheel_energy_kwh": wheel_kwh,
        "charges": round(charges),
        "swaps": round(swaps),
        "refuels": round(refuels),
        "queue_wait_h_mean": queue_h / max(trips, 1.0),
        "queue_length_max": 0 if queue_h == 0 else n_v - 1,
        "hours_per_ha": (field_h + transport_h) * n_v / 200.0,
        "unfinished_ha": 0.0 if complete else 12.5,
        "field_work_days": field_h / 24.0,
        "transport_days": transport_h / 24.0,
        "charge_days": charge_h / 24.0,
        "charge_queue_days": queue_h / 24.0,
        "weather_days": weather_h / 24.0,
        "rest_days": rest_h / 24.0,
        "idle_days": max(0.0, 230.0 - t_d),
        "workable_fraction_tillage": 0.7 / weather,
        "workable_fraction_ploughing": 0.75 / weather,
        "workable_fraction_tillage_spring": 0.5 / weather,
        "workable_fraction_ploughing_spring": 0.55 / weather,
    }


def write_fake_results(
    out_dir: Path,
    kind: str = "factorial",
    *,
    n_seasons: int = 6,
    replicates: int = 1,
    n_errors: int = 1,
    partitioned: bool = False,
    manifest: bool = True,
    fill_base: bool = False,
    deterministic: bool = True,
) -> pd.DataFrame:
    """Write ``runs.parquet``, ``summary.csv`` and ``manifest.json`` of a fake experiment into ``out_dir``.

    ``kind`` is one of :data:`SWEEPS`; ``n_errors`` rows get status ``error``; ``partitioned`` writes
    ``runs.parquet`` as a folder partitioned by system; ``fill_base`` fills the paths a one-at-a-time point does
    not vary with their base values instead of null; ``deterministic=False`` scatters every row on its own (as a
    model with random draws would), so equal configurations no longer give equal results. Returns the run table.
    """
    mode, params = SWEEPS[kind]
    rng = np.random.default_rng(np.random.SeedSequence(20200317))
    weather = rng.lognormal(0.0, 0.25, n_seasons)
    # Scatter between systems and seasons, the same at every sweep point: the simulator is deterministic, so the
    # same configuration in the same season gives the same result wherever it appears in a sweep.
    jitters = {(system, s): rng.uniform(-1.0, 1.0) for system in SYSTEMS for s in range(n_seasons)}
    records = []
    for system in SYSTEMS:
        for point in _points(system, mode, params):
            for s, rep in product(range(n_seasons), range(replicates)):
                row: dict[str, Any] = {"system": system}
                for p in params:
                    if not _applies(system, p):
                        row[p] = None
                    elif p in point:
                        row[p] = point[p]
                    else:
                        row[p] = BASE[p] if fill_base else None
                # Seasons are labels (text): 1…N for synthetic weather, the year for observed (SPEC §13).
                row |= {"season": str(s + 1), "replicate": rep, "status": "ok", "error": None}
                jitter = float(jitters[system, s]) + 0.1 * rep if deterministic else float(rng.uniform(-1.0, 1.0))
                row |= _row(system, point, float(weather[s]), jitter)
                records.append(row)
    runs = pd.DataFrame.from_records(records)
    for p in params:
        runs[p] = pd.to_numeric(runs[p])
    bad = rng.choice(len(runs), size=n_errors, replace=False) if n_errors else []
    value_cols = [c for c in runs.columns if "." not in c and c.endswith(("_days", "_kwh", "_l", "_h"))]
    for i in bad:
        runs.loc[i, "status"] = "error"
        runs.loc[i, "error"] = "InvariantError: vehicle 0: state hours sum to 5519.9 h, the span is 5520.0 h"
        runs.loc[i, value_cols] = np.nan
    out_dir.mkdir(parents=True, exist_ok=True)
    if partitioned:
        runs.to_parquet(out_dir / "runs.parquet", partition_cols=["system"], index=False)
    else:
        runs.to_parquet(out_dir / "runs.parquet", index=False)
    keys = ["system", *params]
    summary = runs[runs["status"] == "ok"].groupby(keys, dropna=False)["t_d_days"].agg(["count", "mean", "median", "std"])
    summary.to_csv(out_dir / "summary.csv")
    if manifest:
        # The keys the batch runner writes that the report reads; "base" is left out so that the report's own
        # inference is what these folders exercise (tests add it where they test it).
        data = {"experiment": {"name": f"fake_{kind}", "file": f"experiments/fake_{kind}.yaml"},
                "systems": list(SYSTEMS), "swept": list(params), "swept_paths": list(params),
                "sweep_mode": None if mode == "none" else mode}
        (out_dir / "manifest.json").write_text(json.dumps(data, indent=2))
    return runs


#: The tiny policy folder (:func:`write_policy_results`): per system its supply as the manifest's ``supplies``, and
#: per season its runs under the study's policy: T_D and the days in state charge (U = charge N_V / (N_C T_D): 0.4
#: for CC, 0.2 for CC2, NaN for BES), and whether it completed.
POLICY_SUPPLIES: dict[str, dict[str, Any]] = {
    "CC": {"kind": "conductive", "chargers": 1, "vehicles": 2},
    "CC2": {"kind": "conductive", "chargers": 2, "vehicles": 2},
    "BES": {"kind": "battery_exchange", "chargers": 1, "vehicles": 2},
}
POLICY_BASE: dict[str, dict[str, list[Any]]] = {
    "CC": {"t_d_days": [100.0, 110.0, 120.0], "charge_days": [20.0, 22.0, 24.0], "complete": [True, True, True]},
    "CC2": {"t_d_days": [90.0, 105.0, 111.0], "charge_days": [18.0, 21.0, 22.2], "complete": [True, False, True]},
    "BES": {"t_d_days": [95.0, 100.0, 118.0], "charge_days": [2.0, 2.0, 2.0], "complete": [True, True, True]},
}
#: What each policy variant adds to the study's T_D [d]; the one-at-a-time runs of charging.kind: profile (the
#: base case again) are 0.5 d longer, so that a test can tell which of the two base runs a pairing took.
POLICY_SHIFT: dict[tuple[str, str], float] = {
    ("dispatch", "slot_then_field"): 0.0, ("dispatch", "split_fields"): -3.0,
    ("charging.kind", "profile"): 0.5, ("charging.kind", "opportunistic"): -1.0,
}


def write_policy_results(out_dir: Path, compare: dict[str, str] | None = None, *,
                         service_vehicle: bool = True) -> None:
    """A tiny, hand-computable results folder of a one-at-a-time policy sweep (``dispatch``, ``charging.kind``)
    over CC, CC2 and BES on three seasons: ``runs.parquet``, ``vehicles.parquet`` and ``manifest.json``.

    T_D, the charge days and the completion of the study's policy are :data:`POLICY_BASE`, shifted per variant by
    :data:`POLICY_SHIFT`; T_spring is T_D / 4, transport 5 d, the charge queue 1 d, the grid energy 10 × T_D kWh.
    Two tractors per run spend (field work, transport, charge, charge queue, weather, rest, idle) = (30, 5, charge,
    1, 10, 0, 50) d; with ``service_vehicle`` each BES run has a service vehicle (vehicle −1) of (0, 40, 0, 0, 0,
    0, 10) d.
    """
    swept = ["dispatch", "charging.kind"]
    runs, vehicles = [], []
    for system, base in POLICY_BASE.items():
        for (path, value), shift in POLICY_SHIFT.items():
            for i in range(3):
                keys = {"system": system, "dispatch": None, "charging.kind": None, "season": str(i + 1),
                        "replicate": 0}
                keys[path] = value
                t_d = base["t_d_days"][i] + shift
                charge = base["charge_days"][i]
                runs.append({**keys, "status": "ok", "error": None, "complete": base["complete"][i],
                             "t_d_days": t_d, "t_spring_days": t_d / 4.0, "first_workable_h": 300.0,
                             "grid_energy_kwh": 10.0 * t_d, "diesel_l": 0.0, "wheel_energy_kwh": 5.0 * t_d,
                             "field_work_days": 30.0, "transport_days": 5.0, "charge_days": charge,
                             "charge_queue_days": 1.0, "weather_days": 10.0, "rest_days": 0.0, "idle_days": 50.0})
                days = {"field_work": 30.0, "transport": 5.0, "charge": charge, "charge_queue": 1.0, "weather": 10.0,
                        "rest": 0.0, "idle": 50.0}
                for v in range(2):
                    vehicles.append({**keys, "vehicle": v, **{f"{s}_h": 24.0 * d for s, d in days.items()}})
                if service_vehicle and system == "BES":
                    service = {"field_work": 0.0, "transport": 40.0, "charge": 0.0, "charge_queue": 0.0,
                               "weather": 0.0, "rest": 0.0, "idle": 10.0}
                    vehicles.append({**keys, "vehicle": -1, **{f"{s}_h": 24.0 * d for s, d in service.items()}})
    out_dir.mkdir(parents=True, exist_ok=True)
    pd.DataFrame.from_records(runs).to_parquet(out_dir / "runs.parquet", index=False)
    pd.DataFrame.from_records(vehicles).to_parquet(out_dir / "vehicles.parquet", index=False)
    manifest: dict[str, Any] = {
        "experiment": {"name": "fake_policies"}, "systems": list(POLICY_BASE), "swept": swept, "swept_paths": swept,
        "sweep_mode": "one_at_a_time", "supplies": POLICY_SUPPLIES,
        "base": {s: {"dispatch": "slot_then_field", "charging.kind": "profile"} for s in POLICY_BASE},
    }
    if compare:
        manifest["compare"] = compare
    (out_dir / "manifest.json").write_text(json.dumps(manifest, indent=2))


if __name__ == "__main__":  # pragma: no cover
    write_fake_results(Path(sys.argv[1]), sys.argv[2] if len(sys.argv) > 2 else "factorial")
