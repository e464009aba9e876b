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

import sys
from typing import TYPE_CHECKING, Any

from fleetsim.weather.season_labels import SEASONS_HELP, SEASONS_HINT

if TYPE_CHECKING:  # pragma: no cover
    from fleetsim.weather.dataset import WeatherDataset, WeatherSeason
    from fleetsim.weather.generator import BUNDLED_PARAMETER_FILE, generate, load_parameters
    from fleetsim.weather.plausibility import implausible_seasons, short_seasons
    from fleetsim.weather.smhi import import_smhi
    from fleetsim.weather.stats import dataset_statistics
    from fleetsim.weather.tables import import_table

#: Where each public name lives. They are imported when first used (PEP 562), not with the package: every
#: ``fleetsim.weather.*`` import runs this file, and ``fleetsim --help``, the CLI's option texts and each batch
#: worker should not pay for pandas, pyarrow and the generator's tables (0.2 s against 1.5 s to start the CLI).
_LAZY: dict[str, str] = {
    "WeatherDataset": "dataset",
    "WeatherSeason": "dataset",
    "BUNDLED_PARAMETER_FILE": "generator",
    "generate": "generator",
    "load_parameters": "generator",
    "implausible_seasons": "plausibility",
    "short_seasons": "plausibility",
    "import_smhi": "smhi",
    "dataset_statistics": "stats",
    "import_table": "tables",
}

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


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        # a plain import, so that the import linter sees what the package exposes
        from fleetsim.weather import dataset, generator, plausibility, smhi, stats, tables  # noqa: F401

        return getattr(sys.modules[f"{__name__}.{_LAZY[name]}"], name)
    raise AttributeError(f"module 'fleetsim.weather' has no attribute {name!r}")
