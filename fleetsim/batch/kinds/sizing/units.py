"""The DP work units of the sizing kind: their context and the picklable task an executor runs per chunk.

A unit is one DP solve (PE2024 §3.2.2 steps 2–3) of a (parameter set, configuration) of the plan
(fleetsim.batch.kinds.sizing.planning). :func:`solve_units` is a pure function of the :class:`SizingContext`, sent
once per worker, and the unit numbers; its :class:`SizingChunk` is collected by the session
(fleetsim.batch.kinds.sizing.finish).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from fleetsim.powertrain.series_hybrid.model import (
    DutyCycle,
    SeriesHybridConfig,
    SeriesHybridParameters,
)
from fleetsim.powertrain.series_hybrid.sizing import DailyControl, solve_configuration


@dataclass(frozen=True)
class SizingContext:
    """What every DP unit needs, sent once per worker: the cycle, the parameter sets (0: the base, then one per
    sweep point), each set's SoC step [-] and the units (parameter set, configuration) in plan order."""

    cycle: DutyCycle
    variants: tuple[SeriesHybridParameters, ...]
    steps: tuple[float, ...]
    units: tuple[tuple[int, SeriesHybridConfig], ...]



@dataclass(frozen=True)
class SizingChunk:
    """The DP outcomes of a chunk of units (``orders``: their numbers in the plan)."""

    orders: tuple[int, ...]
    controls: tuple[DailyControl, ...]


def solve_units(ctx: SizingContext, orders: Sequence[int]) -> SizingChunk:
    """The DP of each unit (PE2024 §3.2.2 steps 2–3): a pure function of the context and the unit numbers."""
    controls = []
    for order in orders:
        variant, config = ctx.units[order]
        dp = solve_configuration(config, ctx.cycle, ctx.variants[variant], ctx.steps[variant])
        controls.append(DailyControl.from_dp(dp))
    return SizingChunk(tuple(orders), tuple(controls))
