# Vehicle, field, road and energy-store constants of fleetsim (SPEC §5–§8; L2020 Table A.1 with the SPEC §16
# choices). Units are in the key names. The keyword defaults of fleetsim.physics.{fieldwork,road,energy} mirror
# these values; tests/physics check that they agree.

# --- vehicle (SPEC §5, §7) ---
mass_kg: 3200
g_m_s2: 9.81
vehicle_power_kw: 50            # P_V at the wheels; rated P_R = P_V / transmission_efficiency (Eq. 1)
transmission_efficiency: 0.85
drag_coefficient: 0.9
frontal_area_m2: 2              # L2020 text; the authors' model uses 4 (SPEC §16)
air_density_kg_m3: 1.225

# --- field work (SPEC §5, L2020 Eq. 9–13) ---
field_speed_kmh: 5
field_efficiency: 0.8
rolling_resistance_field: 0.1
motion_resistance_bn: 55        # ASAE D497 mobility number B_n
slip: 0.2
field_gradient_deg: 1           # constant 1° in the field (SPEC §16)
tool_spacing_m: 0.2             # width per tool/row of per-tool and per-row ASAE implements
draft_correction: 1.0           # multiplier on implement draft

# ASAE D497 soil texture factor f_i (SPEC §5); keys as the names in data/soils.csv
soil_texture_factor:
  clay_loam: 1.0                # fine
  loam: 0.85                    # medium
  sandy_loam: 0.65              # coarse

# --- road transport (SPEC §6, L2020 Eq. 4–8) ---
road_cruise_speed_kmh: 35
accel_time_min: 1               # 0 → cruise in 1 min; the same time to stop
rolling_resistance_road: 0.1
road_gradient_deg: 0            # no gradient on the road (SPEC §16)

# --- battery-electric store (SPEC §7, L2020 Eq. 2) ---
soc_min: 0.2
soc_max: 1.0
battery_efficiency: 0.97
motor_efficiency: 0.95

# --- conductive charging (SPEC §8, L2020 Eq. 15) ---
charger_efficiency: 0.95

# --- diesel store and pump (SPEC §7–§8, L2020 §2.8) ---
diesel_tank_l: 130
diesel_density_kg_per_l: 0.845
diesel_net_calorific_value_mj_per_kg: 43.1
diesel_engine_efficiency: 0.30
pump_flow_l_per_min: 50
