"""Readers of the reference tables in ``data/`` (the study's parameter sets), each checked on reading.

- :mod:`~fleetsim.refdata.soils` — ``data/soils.csv`` (SPEC §4.3);
- :mod:`~fleetsim.refdata.implements` — ``data/implements/*.csv`` (SPEC §5);
- :mod:`~fleetsim.refdata.physics_defaults` — the constants of :mod:`fleetsim.physics.constants` by key (SPEC §5–§8;
  no file);
- :mod:`~fleetsim.refdata.series_hybrid` and :mod:`~fleetsim.refdata.table4` — the series hybrid's parameters and
  duty cycles (SPEC §12).

The one place that reads these files. It sits just above :mod:`fleetsim.physics` (whose parameter types it
returns) and below every layer that needs a table: :mod:`fleetsim.weather` (soil workability statistics),
:mod:`fleetsim.config` (the schema's defaults) and :mod:`fleetsim.inputs` (the model floor).
"""
