"""Readers of the reference tables in ``data/``: soils, implement sets, physics defaults (SPEC §4.3, §5–§8).

The one place that reads these files. It sits just above :mod:`fleetsim.physics` (whose parameter types it
returns) and below every layer that needs a table: :mod:`fleetsim.weather` (soil workability statistics),
:mod:`fleetsim.config` (the schema's defaults) and :mod:`fleetsim.inputs` (the model floor).
"""
