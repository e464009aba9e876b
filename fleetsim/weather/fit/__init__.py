"""Fitting the synthetic weather generator to observed seasons, and judging it against them (SPEC §4.2).

- :mod:`~fleetsim.weather.fit.statistics` — the statistics of hourly precipitation the fit uses;
- :mod:`~fleetsim.weather.fit.estimate` — the fit: quantile tables, monthly climate, heat index;
- :mod:`~fleetsim.weather.fit.calibration` — the calibration of scales and spreads by simulation;
- :mod:`~fleetsim.weather.fit.comparison` — the validation criteria of a synthetic sample against the record.

This package imports :mod:`fleetsim.weather.generator`; the generator never imports it. This ``__all__`` is the
package's public surface.
"""

from __future__ import annotations

from fleetsim.weather.fit.comparison import (
    compare_with_observed,
    format_report,
    long_dry_spells,
    mean_interval,
    workable_fractions,
)
from fleetsim.weather.fit.estimate import DEFAULT_PROBABILITIES, fit, fit_dataset
from fleetsim.weather.fit.statistics import (
    amount_lag_correlation,
    length_intensity_correlation,
    quantile_table,
    season_precipitation_statistics,
    shrunk_correlation,
    spells,
)

__all__ = [
    "DEFAULT_PROBABILITIES",
    "amount_lag_correlation",
    "compare_with_observed",
    "fit",
    "fit_dataset",
    "format_report",
    "length_intensity_correlation",
    "long_dry_spells",
    "mean_interval",
    "quantile_table",
    "season_precipitation_statistics",
    "shrunk_correlation",
    "spells",
    "workable_fractions",
]
