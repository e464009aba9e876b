"""Series-hybrid tractor powertrain of Perez Estevez et al. (2024): components, costs, references, duty cycle.

The DP controller and the sizing search build on :mod:`fleetsim.powertrain.series_hybrid.model`.
"""

from __future__ import annotations

from fleetsim.powertrain.series_hybrid.model import (
    CONTROL_PAIRS,
    CONTROLS_U1,
    CONTROLS_U2,
    ControlOutcomes,
    DutyCycle,
    SeriesHybridConfig,
    SeriesHybridParameters,
    control_outcomes,
    default_parameters,
    ice_start_fuel_g,
    load_parameters,
)

__all__ = [
    "CONTROL_PAIRS",
    "CONTROLS_U1",
    "CONTROLS_U2",
    "ControlOutcomes",
    "DutyCycle",
    "SeriesHybridConfig",
    "SeriesHybridParameters",
    "control_outcomes",
    "default_parameters",
    "ice_start_fuel_g",
    "load_parameters",
]
