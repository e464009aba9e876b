"""Scenario expansion (SPEC §14): systems × sweep points × seasons × replicates, in one canonical order.

A *scenario-year* is one system at one sweep point through one weather season for one Monte Carlo replicate. The
canonical order — system (as listed), sweep point (as expanded), season (dataset order), replicate — numbers every
scenario-year with its ``order``; stored parts and the final tables follow it, so every executor writes the same
files. Each scenario-year draws its random numbers from its own generator (SPEC §2):
``SeedSequence(seed, spawn_key=(system_index, point_index, season_index, replicate))``, where ``season_index`` is
the season's position in the weather dataset (not in the selection), so a season gives the same draws whichever
seasons are selected with it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fleetsim.config.experiment import SweepPoint


@dataclass(frozen=True)
class ScenarioYear:
    """One task of the batch.

    Attributes
    ----------
    order : position in the canonical order (0…n−1).
    system_index, point_index : the sweep point (:class:`~fleetsim.config.experiment.SweepPoint`).
    season_index : position of the season in the weather dataset.
    season : the season's label.
    replicate : Monte Carlo replicate 0…replicates−1.
    """

    order: int
    system_index: int
    point_index: int
    season_index: int
    season: str
    replicate: int

    @property
    def key(self) -> str:
        """A stable name of the scenario-year, e.g. ``"0-3-1989-0"``."""
        return f"{self.system_index}-{self.point_index}-{self.season}-{self.replicate}"


def expand_scenarios(
    points: Sequence[SweepPoint], seasons: Sequence[tuple[int, str]], replicates: int
) -> list[ScenarioYear]:
    """Every (point, season, replicate) in canonical order.

    Parameters
    ----------
    points : the sweep points of every system, in :func:`~fleetsim.config.experiment.expand_points` order.
    seasons : (dataset index, label) of each selected season, in dataset order.
    replicates : Monte Carlo replicates per scenario-year (≥ 1).
    """
    out: list[ScenarioYear] = []
    for p in points:
        for si, label in seasons:
            for r in range(replicates):
                out.append(ScenarioYear(len(out), p.system_index, p.point_index, si, label, r))
    return out


def scenario_generator(seed: int, sc: ScenarioYear) -> np.random.Generator:
    """The scenario-year's own random generator (SPEC §2)."""
    ss = np.random.SeedSequence(seed, spawn_key=(sc.system_index, sc.point_index, sc.season_index, sc.replicate))
    return np.random.Generator(np.random.PCG64(ss))


def make_chunks(
    pending: Iterable[ScenarioYear], *, n_total: int, workers: int, max_size: int = 64, per_worker: int = 4
) -> list[tuple[ScenarioYear, ...]]:
    """Group pending scenario-years into tasks: runs of consecutive ``order`` within one system.

    A chunk is contiguous in the canonical order (so a stored part covers one range ``first…last``) and never
    spans two systems (parts are partitioned by system). Its size aims at ``per_worker`` chunks per worker over
    the whole batch, capped at ``max_size`` so results stream to the store as they finish (64 scenario-years: a few
    seconds of work, so the driver — which shares the cores with the workers — stores few parts; 16 gave Table 3's
    driver 50 % more CPU time).
    """
    size = max(1, min(max_size, -(-n_total // max(1, workers * per_worker))))
    chunks: list[tuple[ScenarioYear, ...]] = []
    cur: list[ScenarioYear] = []
    for sc in pending:
        if cur and (len(cur) >= size or sc.order != cur[-1].order + 1 or sc.system_index != cur[-1].system_index):
            chunks.append(tuple(cur))
            cur = []
        cur.append(sc)
    if cur:
        chunks.append(tuple(cur))
    return chunks


def sweep_values(point: SweepPoint, paths: Sequence[str]) -> list[Any]:
    """The point's value of every swept path; None where the path is not varied at this point.

    None means: the system's own (base) value — in a factorial, a parameter that does not apply to this system
    (e.g. N_B on CC); in a one-at-a-time sweep, a parameter held at the base case while another one varies.
    """
    values = dict(point.values)
    return [values.get(p) for p in paths]
