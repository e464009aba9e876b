"""fleetsim.report: figures and tables of a results folder, reading only stored results (SPEC §13, §13.1).

Every ``fig_*`` function takes a :class:`Results` (``Results.open(folder)``, or what :func:`fleetsim.run` returns)
and returns a matplotlib figure, or None when the results have nothing to show for it; :func:`make_report` draws
them all into ``<folder>/figures/``.
"""

from __future__ import annotations

from fleetsim.report.figures import (
    draw_figures,
    energy_table,
    fig_ablation,
    fig_distribution,
    fig_energy,
    fig_factorial_gains,
    fig_factorial_panels,
    fig_spring_by_date,
    fig_sweep,
    fig_time_split,
    make_report,
    save_figure,
)
from fleetsim.report.results import NotFleetResults, ReportError, Results, load_results
from fleetsim.report.tables import base_summary

__all__ = [
    "NotFleetResults",
    "ReportError",
    "Results",
    "base_summary",
    "draw_figures",
    "energy_table",
    "fig_ablation",
    "fig_distribution",
    "fig_energy",
    "fig_factorial_gains",
    "fig_factorial_panels",
    "fig_spring_by_date",
    "fig_sweep",
    "fig_time_split",
    "load_results",
    "make_report",
    "save_figure",
]
