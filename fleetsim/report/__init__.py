"""fleetsim.report: figures and tables of a results folder, reading only stored results (SPEC §13, §13.1)."""

from __future__ import annotations

from fleetsim.report.figures import make_report
from fleetsim.report.results import NotFleetResults, ReportError, Results, load_results
from fleetsim.report.tables import base_summary

__all__ = ["NotFleetResults", "ReportError", "Results", "base_summary", "load_results", "make_report"]
