"""SMHI open-data CSV files (SPEC §4.1; docs/weather.md): reading one file, and importing seasons from several.

- :mod:`~fleetsim.weather.smhi.read` — one file → :class:`SmhiSeries` (layout, parameter, codes, ranges checked);
- :mod:`~fleetsim.weather.smhi.aggregate` — rows → hourly precipitation, monthly temperatures and K_l;
- :mod:`~fleetsim.weather.smhi.assemble` — :func:`import_smhi`: the seasons and their provenance.

This ``__all__`` is the package's public surface.
"""

from __future__ import annotations

from fleetsim.weather.smhi.assemble import import_smhi
from fleetsim.weather.smhi.read import (
    PARAMETERS,
    QUALITY_CODES,
    SmhiParameter,
    SmhiSeries,
    read_smhi_csv,
)

__all__ = ["PARAMETERS", "QUALITY_CODES", "SmhiParameter", "SmhiSeries", "import_smhi", "read_smhi_csv"]
