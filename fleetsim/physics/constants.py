"""The study's parameter set: every vehicle, field, road, energy-store and soil-model constant, once.

The one source of these values. The keyword defaults of :mod:`fleetsim.physics` name them (never a literal), the
schema's defaults (:mod:`fleetsim.config.schema`) come from them through
:func:`fleetsim.refdata.physics_defaults.load_physics_defaults`, and ``tests/physics/test_constants.py`` checks
that no physics function repeats one as a literal. Each name carries its unit; each comment its source:
"L2020" is Lagnelöv et al. (2020) (§n its sections, Eq. n its equations, Table A.n its appendix tables),
"SPEC §n" the fleetsim specification, and "SPEC §16" a choice where the paper is garbled or silent.

Integers stay integers where the paper gives a whole number (3200 kg, 35 km/h): the schema's defaults and the
dict of :func:`~fleetsim.refdata.physics_defaults.load_physics_defaults` keep the types the parameter set has
always had. To change the study's values for a run, set them in the farm or experiment file (docs/config.md);
editing this module changes the study itself.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

# ---------------------------------------------------------------------------------------- vehicle (SPEC §5, §7)
#: vehicle mass m [kg] (L2020 Table A.1; SPEC §5)
MASS_KG = 3200
#: gravitational acceleration g [m/s^2] (SPEC §5)
G_M_S2 = 9.81
#: vehicle power P_V at the wheels [kW]; rated P_R = P_V / η_transmission (L2020 §2.3, Eq. 1; SPEC §7)
VEHICLE_POWER_KW = 50
#: transmission efficiency η_transmission [decimal] (L2020 Eq. 1; SPEC §7)
TRANSMISSION_EFFICIENCY = 0.85
#: aerodynamic drag coefficient C_D [-] (L2020 Eq. 7; SPEC §6)
DRAG_COEFFICIENT = 0.9
#: frontal area A [m^2] (L2020 text; the authors' model uses 4: SPEC §16 choice)
FRONTAL_AREA_M2 = 2
#: air density ρ_air [kg/m^3] (L2020 Eq. 7; SPEC §6)
AIR_DENSITY_KG_M3 = 1.225

# ----------------------------------------------------------------------------- field work (SPEC §5, L2020 Eq. 9–13)
#: field speed S [km/h] (L2020 §2.6, Eq. 13; SPEC §5)
FIELD_SPEED_KMH = 5
#: field efficiency η_field [decimal] (L2020 Eq. 13; SPEC §5)
FIELD_EFFICIENCY = 0.8
#: rolling resistance coefficient C_rr in the field [-] (L2020 Eq. 8; SPEC §5)
ROLLING_RESISTANCE_FIELD = 0.1
#: ASAE D497 mobility number B_n [-] (L2020 Eq. 12; SPEC §5)
MOTION_RESISTANCE_BN = 55
#: wheel slip s [decimal] (L2020 Eq. 12; SPEC §5)
SLIP = 0.2
#: field gradient α [°]: 1° constant in the field as the authors' model (SPEC §16 choice; L2020 Table A.1 has 10 %
#: for the driveline design)
FIELD_GRADIENT_DEG = 1
#: width per tool or row of the per-tool and per-row ASAE implements [m] (the authors' model; SPEC §5, §16)
TOOL_SPACING_M = 0.2
#: multiplier on implement draft [-] (1: the implements as listed; SPEC §5)
DRAFT_CORRECTION = 1.0

#: ASAE D497 soil texture factor f_i [-], fine texture (clay loam, the Uppsala soil of the study; SPEC §5)
SOIL_TEXTURE_FACTOR_CLAY_LOAM = 1.0
#: ASAE D497 soil texture factor f_i [-], medium texture (loam; SPEC §5)
SOIL_TEXTURE_FACTOR_LOAM = 0.85
#: ASAE D497 soil texture factor f_i [-], coarse texture (sandy loam; SPEC §5)
SOIL_TEXTURE_FACTOR_SANDY_LOAM = 0.65
#: soil name (as in data/soils.csv) → f_i [-] (SPEC §5; one table for every soil-dependent implement, SPEC §16)
SOIL_TEXTURE_FACTOR: Mapping[str, float] = MappingProxyType({
    "clay_loam": SOIL_TEXTURE_FACTOR_CLAY_LOAM,
    "loam": SOIL_TEXTURE_FACTOR_LOAM,
    "sandy_loam": SOIL_TEXTURE_FACTOR_SANDY_LOAM,
})

# ------------------------------------------------------------------------- road transport (SPEC §6, L2020 Eq. 4–8)
#: road cruise speed [km/h] (L2020 §2.5; SPEC §6)
ROAD_CRUISE_SPEED_KMH = 35
#: time from 0 to cruise speed [min], the same time to stop (L2020 §2.5; SPEC §6)
ACCEL_TIME_MIN = 1
#: :data:`ACCEL_TIME_MIN` in hours [h], the unit of :mod:`fleetsim.physics.road` (SPEC §6)
ACCEL_TIME_H = ACCEL_TIME_MIN / 60.0
#: rolling resistance coefficient C_rr on the road [-] (L2020 Eq. 8; SPEC §6)
ROLLING_RESISTANCE_ROAD = 0.1
#: road gradient [°]: none on the road (SPEC §16 choice)
ROAD_GRADIENT_DEG = 0

# ------------------------------------------------------------------ battery-electric store (SPEC §7, L2020 Eq. 2)
#: lowest state of charge θ_min [decimal] (L2020 Eq. 2; SPEC §7)
SOC_MIN = 0.2
#: highest state of charge θ_max [decimal] (L2020 Eq. 2; SPEC §7)
SOC_MAX = 1.0
#: battery efficiency η_battery [decimal] (L2020 Eq. 2; SPEC §7)
BATTERY_EFFICIENCY = 0.97
#: electric motor efficiency η_motor [decimal] (L2020 §2.7.2; SPEC §7)
MOTOR_EFFICIENCY = 0.95

# ------------------------------------------------------------------- conductive charging (SPEC §8, L2020 Eq. 15)
#: charger efficiency η_charger [decimal] (L2020 Eq. 15; SPEC §8)
CHARGER_EFFICIENCY = 0.95

# ------------------------------------------------------------------ diesel store and pump (SPEC §7–§8, L2020 §2.8)
#: diesel tank volume [L] (L2020 §2.8; SPEC §7)
DIESEL_TANK_L = 130
#: diesel density ρ [kg/L] (L2020 §2.8; SPEC §7)
DIESEL_DENSITY_KG_PER_L = 0.845
#: diesel net calorific value H [MJ/kg] (L2020 §2.8; SPEC §7)
DIESEL_NET_CALORIFIC_VALUE_MJ_PER_KG = 43.1
#: diesel engine efficiency η_engine [decimal] (L2020 §2.8; SPEC §7)
DIESEL_ENGINE_EFFICIENCY = 0.30
#: diesel pump flow [L/min] (L2020 §2.8; SPEC §8)
PUMP_FLOW_L_PER_MIN = 50

# ---------------------------------------------------- soil water balance (SPEC §4.3, L2020 Eq. 3, the authors' model)
#: depth of the uniform top soil layer [mm] (SPEC §4.3)
SOIL_DEPTH_MM = 300.0
#: substeps of the hourly balance k [-]: the published model's 0.05-h solver step (SPEC §4.3, §16 choice)
SOIL_SUBSTEPS_PER_HOUR = 20
#: ET crop coefficient K_g [-] (SPEC §4.3; Nilsson & Bernesson 2009)
ET_K_G = 0.5
#: crop stage of K_s = 1 − 0.005 × stage [-] (SPEC §4.3: stage 15, K_s = 0.925)
ET_CROP_STAGE = 15.0
#: ET weather factor K_w in an hour with precipitation [-] (SPEC §4.3)
ET_K_W_WET = 0.5
#: ET weather factor K_w in a dry hour [-] (SPEC §4.3)
ET_K_W_DRY = 1.6
