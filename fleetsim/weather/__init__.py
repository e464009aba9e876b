"""fleetsim.weather: the weather dataset, its readers and checks, the synthetic generator and its fit (SPEC §4).

- :mod:`~fleetsim.weather.dataset` — :class:`WeatherSeason`, :class:`WeatherDataset` (a folder of Parquet files);
- :mod:`~fleetsim.weather.checks`, :mod:`~fleetsim.weather.plausibility`, :mod:`~fleetsim.weather.files` — value
  ranges, plausibility of a record, the dataset's files;
- readers: :mod:`~fleetsim.weather.smhi` (SMHI open-data CSV), :mod:`~fleetsim.weather.tables` (wide tables);
- :mod:`~fleetsim.weather.stats` — per-season precipitation and workability statistics;
- :mod:`~fleetsim.weather.generator` — the synthetic generator; :mod:`~fleetsim.weather.fit` — its fit.

This ``__all__`` is the public surface the command line uses (``from fleetsim.weather import …``).
"""

from __future__ import annotations

from fleetsim.weather.dataset import WeatherDataset, WeatherSeason
from fleetsim.weather.generator import BUNDLED_PARAMETER_FILE, generate, load_parameters
from fleetsim.weather.plausibility import implausible_seasons, short_seasons
from fleetsim.weather.season_labels import SEASONS_HELP, SEASONS_HINT
from fleetsim.weather.smhi import import_smhi
from fleetsim.weather.stats import dataset_statistics
from fleetsim.weather.tables import import_table

__all__ = [
    "BUNDLED_PARAMETER_FILE",
    "SEASONS_HELP",
    "SEASONS_HINT",
    "WeatherDataset",
    "WeatherSeason",
    "dataset_statistics",
    "generate",
    "implausible_seasons",
    "import_smhi",
    "import_table",
    "load_parameters",
    "short_seasons",
]
