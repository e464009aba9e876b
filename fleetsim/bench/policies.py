"""The cost of the operating policies (issue 12): ``fleetsim bench --only policies``.

Every variant of ``experiments/policies.yaml`` — each system under the study's policy, each one-at-a-time policy
row, the mobile exchange and the best combinations — is timed per scenario-year on the first ``n_seasons`` seasons,
each scenario-year between two raw SimPy bursts (:meth:`RawRates.interleaved`), so the figures are in SimPy-timeout
equivalents (tmo) as the base case's are. ``policy_cost_ratio`` is a variant's median cost over that of its system
under the study's policy (for a ``compare`` system, over its reference system's): how much a policy's own work —
the queue-aware plan on every departure, the service vehicles' events — costs beside the study's.
"""

from __future__ import annotations

import functools
import statistics
from pathlib import Path
from typing import Any

from fleetsim.paths import EXPERIMENTS_DIR


def study_policy() -> dict[str, str]:
    """The study's value of each policy path a sweep may vary (the schema's defaults)."""
    from fleetsim.config.schema import ChargingSpec, SystemSpec

    return {"dispatch": SystemSpec.model_fields["dispatch"].default,
            "charging.kind": ChargingSpec.model_fields["kind"].default}


def point_label(name: str, values: tuple[tuple[str, Any], ...]) -> str:
    """``CC`` for a system under the study's policy, ``CC charging.kind=queue_aware`` for a policy sweep point."""
    study = study_policy()
    return " ".join([name, *(f"{k}={v}" for k, v in values if study.get(k) != v)])


def bench_policies(raw: Any, n_seasons: int = 5, experiment: Path | None = None,
                   weather: Path | None = None) -> dict[str, Any]:
    """Median cost per scenario-year of every policy variant [ms and tmo], its events and its ratio to the study's
    policy of the same system (see the module docstring); ``raw``: the bench's
    :class:`~fleetsim.bench.core.RawRates` (the raw SimPy rate measured beside each scenario-year)."""
    from fleetsim.config.experiment import expand_points, load_experiment
    from fleetsim.inputs.soil import season_soil
    from fleetsim.sim.scenario import run_scenario_year
    from fleetsim.weather.dataset import WeatherDataset

    exp = load_experiment(experiment or EXPERIMENTS_DIR / "policies.yaml", weather_override=weather)
    seasons = WeatherDataset.load(exp.weather_path).select(exp.spec.seasons)[:n_seasons]
    points = expand_points(exp)
    soils = {i: season_soil(points[0].farm, s) for i, s in enumerate(seasons)}  # (one farm, one soil model)
    ms: dict[str, float] = {}
    norm: dict[str, float] = {}
    events: dict[str, float] = {}
    reference: dict[str, str] = {}
    for p in points:
        label = point_label(p.system.name, p.values)
        if label in ms:  # (a one-at-a-time sweep repeats the base point once per path)
            continue
        run_scenario_year(p.farm, p.system, seasons[0], soil=soils[0], model=p.model)  # warm the caches
        runs = raw.interleaved([functools.partial(run_scenario_year, p.farm, p.system, s, soil=soils[i],
                                                  model=p.model) for i, s in enumerate(seasons)])
        ms[label] = statistics.median(dt for _, dt, _ in runs) * 1e3
        norm[label] = statistics.median(cost for _, _, cost in runs)
        events[label] = statistics.median(res.events for res, _, _ in runs)
        reference[label] = exp.spec.compare.get(p.system.name, p.system.name)
    # the study's policy of a system is the point labelled by its name alone
    ratio = {label: norm[label] / norm[ref] for label, ref in reference.items() if ref in norm}
    return {"policy_seasons": len(seasons), "policy_scenario_year_ms_median": ms, "policy_scenario_year_norm": norm,
            "policy_scenario_year_events": events, "policy_cost_ratio": ratio}
