# Series-hybrid vineyard tractor of Perez Estevez et al. (2024) = PE2024 (SPEC §12). Units are in the key names.
# Read by fleetsim.powertrain.series_hybrid.model.load_parameters(); every key is required.
# The equation coefficients of PE2024 Eq. 3, 4, 7, 8, 9 and 11 are fits printed in the paper and live as named
# constants in components.py; the numbers below are the inputs a user may want to change.

# --- target tractor (PE2024 Table 3) ---
target_ice_rated_kw: 80                    # ICE nominal power of the conventional tractor
target_ice_volume_m3: 0.25
target_transmission_volume_m3: 0.1
rear_wheel_radius_m: 0.7

# --- ICE (PE2024 §3.1.2 ICE, Eq. 2-7; Table 7) ---
ice_nominal_efficiency: 0.38               # eta_o of Eq. 2
ice_ref_rated_kw: 55.4                     # DEUTZ TCD 2.9 L4 (Eq. 7 fit)
ice_ref_rated_speed_rpm: 2600              # n_d-ref
ice_best_speed_ratio: 0.70                 # n/n_d of the maximum-efficiency point and of control 4 (PE2024 "70 %")
ice_transient_fuel_coefficient: 0.2        # Eq. 6
ice_start_fuel_ml_per_kw: 0.1              # SPEC §12.2 assumption (PE2024 scales [68] linearly; value not printed)
ice_idle_fuel_l_per_h_per_kw: 0.0          # idling (control 4 with demand <= 0): Eq. 5 at zero power gives 0

# --- fuel (PE2024 Table 5) ---
diesel_density_kg_per_l: 0.85
diesel_heating_value_mj_per_kg: 44
diesel_co2_kg_per_l: 2.624                 # PE2024 §3.2.2 (emissions)

# --- electric machines (PE2024 Eq. 8-9, Table 7); the generator is the same map, scaled (Eq. 17-19) ---
em_ref_rated_kw: 80
em_ref_max_speed_rpm: 10000
em_ref_max_torque_nm: 280
em_rated_kw: 80                            # traction EM+INV (the conventional tractor's maximum power)

# --- battery (PE2024 Eq. 10-11) ---
battery_max_charge_c_rate: 2.0             # 2C
battery_max_discharge_c_rate: 5.0          # 5C
battery_energy_density_wh_per_l: 240       # Li-ion (PE2024 §3.1.1)

# --- transmissions and converters (PE2024 Eq. 12-13, Table 7, SPEC §12.1) ---
gearbox_ratio_road: 72                     # total ratio EM speed / wheel speed, gear 0 (includes the reducer)
gearbox_ratio_work: 167                    # gear 1
gearbox_efficiency: 0.95
pto_gear_ratio: 3.6                        # EM speed / PTO shaft speed
pto_gear_efficiency: 0.98
ice_generator_gear_efficiency: 0.98        # single gear ICE -> generator, generator speed = ICE speed / G
dcdc_efficiency: 0.95                      # battery bus -> electric hydraulic pumps

# --- economics and emissions (PE2024 Table 7, §3.2.2) ---
fuel_cost_eur_per_l: 0.87                  # c_fuel, Italy 2021
electricity_cost_eur_per_kwh: 0.26         # c_EE, EU first half of 2022
grid_emission_factor_g_per_kwh: 265        # alpha
white_certificate_cost_eur_per_t: 87       # WC, per tonne CO2
grid_charge_efficiency: 0.86               # eta_charge-grid
drivability_beta1_eur: 1.0e-3
drivability_beta2_eur: 1.0e-6
days_per_year: 100
years: 14
volume_allowed_m3: 0.4
soc_initial: 1.0
soc_grid_step: 0.05

# --- DP rules (PE2024 §3.1.2 Control, §3.2.1 penalties); applied by the DP, not by control_outcomes ---
soc_min: 0.15
soc_max: 1.0
soc_regen_max: 0.85                        # regenerative charging only below this SoC
soc_electric_min: 0.5                      # u1 = 1 below this SoC costs penalty_electric_low_soc_eur
penalty_dissipation_eur: 100               # ICE power dissipated at the 2C charge limit
penalty_electric_low_soc_eur: 0.01

# --- component cost and volume functions (PE2024 Table 6; powers in kW, battery in kWh) ---
ice_volume_kw_per_m3: 300                  # V_ICE = P / 300
ice_cost_eur_per_kw: 75                    # Cost_ICE = 75 P
machine_volume_kw_per_l_a: 10              # V = (P/10 + P/13.4) / 1000 for GEN+REC and EM+INV
machine_volume_kw_per_l_b: 13.4
generator_cost_eur_per_kw: 15              # Cost_GEN = 15 P + 200
generator_cost_fixed_eur: 200
em_cost_factor: 1.3                        # Cost_EM = 1.3 (15 P + 200)
battery_volume_kwh_per_m3: 240             # V_BAT = E / 240 (i.e. 240 Wh/L)
battery_cost_eur_per_kwh: 190              # Cost_BAT = 190 E
powertrain_share_hybrid: 0.30              # Eq. 20
powertrain_share_traditional: 0.17
powertrain_share_electric: 0.50

# --- references (PE2024 §3.1.1, Eq. 1, Table 5) ---
traditional_fuel_l_per_day: 58.31          # f
traditional_powertrain_efficiency: 0.25    # eta_PW-t
electric_powertrain_efficiency: 0.88       # eta_PW-e
electric_battery_margin: 0.20              # usable = (1 - margin) x capacity: 172.1 kWh / 0.8 = 215 kWh

# --- sizing domain (PE2024 §4.1, SPEC §12.3) ---
sizing_ice_kw: [30, 40, 50, 55, 60, 70]
sizing_generator_kw: [30, 40, 50, 55, 60, 70]
sizing_battery_kwh: [10, 20, 30, 40, 50, 80]
sizing_gear_ratio: [0.2, 0.25, 0.3]
sizing_max_power_mismatch: 0.20            # |P_GEN - P_ICE| <= 20 % (of P_ICE)
sizing_min_battery_c_rate_for_em: 2.0      # P_GEN + 2 E_bat >= P_EM

# --- vineyard duty-cycle generator (SPEC §12.4; see data/duty_cycles/README.md) ---
cycle_rest_start_s: 20
cycle_rest_after_operation_s: 120
cycle_heavy_atomizer_cycles: 4
cycle_heavy_weeder_cycles: 2
cycle_correlation_time_s: 15               # AR(1) correlation time of the load and speed fluctuations
cycle_peak_half_width_s: 4                 # half width of the raised-cosine peak event
cycle_peak_headroom: 0.8                   # base fluctuations reach at most this share of (peak - mean)
cycle_speed_cv: 0.2                        # coefficient of variation of the vehicle speed
cycle_min_speed_ratio: 0.5                 # speed floor as a share of the operation's mean speed
cycle_load_speed_correlation: 0.9          # correlation of the load fluctuations with the speed fluctuations
cycle_transport_accel_share: 0.2           # transport = acceleration test: share of its time accelerating,
cycle_transport_decel_share: 0.1           #   share braking at the end,
cycle_transport_brake_ratio: 0.3           #   braking power at the start of braking / peak traction power
