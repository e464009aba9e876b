# PE2024's sizing of a series-hybrid vineyard tractor (SPEC §12.3, §13): exhaustive search over
# P_ICE × P_GEN × E_bat × G (648 configurations), the DP controller on the generated 8-h vineyard day, the
# traditional and all-electric references, and the optimum's control trajectory.
# Run: fleetsim run experiments/series_hybrid_vineyard.yaml   (about 25 s on 2 cores at soc_step 0.01)
kind: series_hybrid_sizing
name: golden_sizing
description: PE2024 sizing on the generated vineyard day (Table 4), reference prices of Table 7
seed: 2024                 # duty-cycle generator seed (or give duty_cycle_csv: path/to/cycle.csv)
soc_step: 0.05             # the paper's grid (byte-identity reference, issue 10)
grid:                      # PE2024 §4.1 (the same lists as data/series_hybrid/parameters.yaml)
  ice_kw: [30, 40, 50, 55, 60, 70]
  generator_kw: [30, 40, 50, 55, 60, 70]
  battery_kwh: [10, 20, 30, 40, 50, 80]
  gear_ratio: [0.2, 0.25, 0.3]
params: {}                 # overrides of data/series_hybrid/parameters.yaml, e.g. fuel_cost_eur_per_l: 1.35
# PE2024's sensitivity study, one input at a time, is experiments/series_hybrid_sensitivity.yaml (the same
# file with this section enabled).
# sweep:
#   soc_step: 0.05
#   parameters:
#     fuel_cost_eur_per_l: [0.2, 0.6, 1.0, 1.4, 1.8, 2.2]
#     electricity_cost_eur_per_kwh: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
#     grid_emission_factor_g_per_kwh: [0, 100, 200, 300, 400, 500]
#     white_certificate_cost_eur_per_t: [0, 50, 100, 150]
#     battery_cost_eur_per_kwh: [50, 100, 150, 200, 250]

