"""The series-hybrid powertrain as seen by the DP controller (PE2024 §3.1.2, §3.2.1; SPEC §12.1–12.2).

:func:`control_outcomes` evaluates, for every 1-s step of a duty cycle and every control pair
(u1, u2) ∈ {1, 2, 3, 4} × {road, work}, the fuel, the battery's chemical energy, the feasibility and the
quantities the DP's SoC-dependent rules need. Nothing here depends on the SoC: the DP applies the SoC window,
the regeneration rule, the low-SoC electric penalty and the dissipation penalty itself (SPEC §12.2).

DC-bus power balance (all in kW, > 0 means drawn from the battery)::

    battery = EM_electric + hydraulic / η_DCDC − generator_electric

where EM_electric is the traction EM's electric power for the wheels (gearbox R ∈ {72, 167}, η 0.95) and the
PTO (gear 3.6, η 0.98), both driven by the same EM shaft.

This module is the model's one import point; the pieces live in :mod:`fleetsim.refdata.series_hybrid` (the parameter
set and its reader), :mod:`.model_types` (control set, configuration, duty cycle, outcomes record) and :mod:`.outcomes`
(the genset and :func:`control_outcomes`).
"""

from __future__ import annotations

from fleetsim.powertrain.series_hybrid.model_types import (
    CONTROL_PAIRS,
    CONTROLS_U1,
    CONTROLS_U2,
    ControlOutcomes,
    DutyCycle,
    SeriesHybridConfig,
)
from fleetsim.powertrain.series_hybrid.outcomes import Genset, build_genset, control_outcomes, ice_start_fuel_g
from fleetsim.refdata.series_hybrid import (
    DEFAULT_PARAMETERS_PATH,
    SeriesHybridParameters,
    default_parameters,
    load_parameters,
)

__all__ = [
    "CONTROLS_U1",
    "CONTROLS_U2",
    "CONTROL_PAIRS",
    "DEFAULT_PARAMETERS_PATH",
    "ControlOutcomes",
    "DutyCycle",
    "Genset",
    "SeriesHybridConfig",
    "SeriesHybridParameters",
    "build_genset",
    "control_outcomes",
    "default_parameters",
    "ice_start_fuel_g",
    "load_parameters",
]
