"""The series-hybrid sizing kind (``kind: series_hybrid_sizing``; SPEC §12.3, §13, §13.1).

PE2024's two-level optimisation: every configuration of the sizing grid is checked against the feasibility rules,
each feasible one gets its optimal control by the DP on the duty cycle, and J_global (Eq. 14) picks the optimum;
an optional one-at-a-time ``sweep:`` re-runs the sizing at every point (PE2024's sensitivity study).

Work units are DP solves, one per (parameter set, configuration): the base parameters first, then each sweep point
that needs DP results of its own (a point of a DP-independent parameter on the base's SoC grid reuses the base's,
as :func:`fleetsim.powertrain.series_hybrid.sizing.run_sweep` does). ``finish`` assembles the rows with
:func:`~fleetsim.powertrain.series_hybrid.sizing.run_sizing` from the solved units (nothing is solved twice), solves
the optimum once more for its 1-s trajectory, and writes ``configurations.parquet``, ``summary.json``,
``trajectory.parquet``, ``sweep.parquet`` (with a sweep) and ``manifest.json`` into a temporary folder that takes
the output folder's place only when everything is written: an interrupted or failed run leaves no half folder and
keeps nothing (the search is rerun whole; docs/batch.md). The figures are drawn by fleetsim.report.sizing.

The modules: ``planning`` (the checks, the inputs, the DP units: :func:`plan`), ``units`` (the units' context and
the picklable task), ``finish`` (the session: assembling the rows, writing the tables and ``manifest.json``).
"""

from __future__ import annotations

from fleetsim.batch.kinds.base import ExperimentKind
from fleetsim.batch.kinds.sizing.finish import (
    SizingOutcome,
    SizingSession,
    open_session,
)
from fleetsim.batch.kinds.sizing.planning import SizingPlan, plan

KIND = ExperimentKind("series_hybrid_sizing", plan, open_session)

__all__ = ["KIND", "SizingOutcome", "SizingPlan", "SizingSession", "open_session", "plan"]
