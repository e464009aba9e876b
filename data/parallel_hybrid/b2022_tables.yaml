# Beligoj et al. (2022) as printed, for the --paper-table mode of the parallel-hybrid study (issue 14,
# docs/parallel_hybrid_study.md): Table 1 (Opex change per operation and variant, %), Table 3 (fraction of the
# operation's useful work from grid energy, %) and Table 4 (specs and costs of the best variant of each tractor).
# Operation names as in tractors.yaml. "~0%" is read as 0.
table1_opex_change_pct:
  orchard:
    hyb1: {weeder: -3.31, atomizer: -0.96, grape harvester: -7.72, plant lifting plow: -14.85, tying machine: -16.06}
    hyb2: {weeder: -3.31, atomizer: -2.17, grape harvester: -8.43, plant lifting plow: -17.99, tying machine: -24.09}
    mix:  {weeder: -3.31, atomizer: -2.17, grape harvester: -8.43, plant lifting plow: -14.85, tying machine: -24.09}
  row_crop_medium:
    R=0.80: {heavy plowing: -1.56, medium plowing: -5.33, rotary harrow: -4.67, field transport + idle: -1.42}
    R=0.86: {heavy plowing: -1.95, medium plowing: -4.32, rotary harrow: -3.98, field transport + idle: 0.35}
    R=0.92: {heavy plowing: -1.74, medium plowing: -3.30, rotary harrow: -3.17, field transport + idle: 2.57}
  row_crop_heavy:
    R=0.88: {subsoiler: 1.46, cultivator: -0.11, heavy plowing: -0.99, tiller: -0.68, rotary harrow: -1.83, road transport: -1.73, idle: -3.00}
    R=0.92: {subsoiler: 0.54, cultivator: -0.16, heavy plowing: -0.71, tiller: -0.48, rotary harrow: -1.25, road transport: -1.14, idle: -1.92}
table3_grid_share_pct:
  orchard:
    hyb1: {weeder: 4.09, atomizer: 0.05, grape harvester: 0.0, plant lifting plow: 0.0, tying machine: 0.0}
    hyb2: {weeder: 4.09, atomizer: 2.77, grape harvester: 6.10, plant lifting plow: 12.16, tying machine: 25.56}
    mix:  {weeder: 4.09, atomizer: 2.77, grape harvester: 6.10, plant lifting plow: 0.0, tying machine: 25.56}
  row_crop_medium:
    R=0.80: {heavy plowing: 2.03, medium plowing: 0.0, rotary harrow: 0.19, field transport + idle: 6.62}
    R=0.86: {heavy plowing: 1.35, medium plowing: 0.0, rotary harrow: 0.04, field transport + idle: 3.97}
    R=0.92: {heavy plowing: 0.71, medium plowing: 0.0, rotary harrow: 0.01, field transport + idle: 0.84}
  row_crop_heavy:
    R=0.88: {subsoiler: 1.34, cultivator: 0.0, heavy plowing: 0.2, tiller: 1.43, rotary harrow: 0.0, road transport: 1.89, idle: 0.0}
    R=0.92: {subsoiler: 0.55, cultivator: 0.0, heavy plowing: 0.06, tiller: 0.6, rotary harrow: 0.0, road transport: 1.17, idle: 0.0}
# Table 4: the best variant of each tractor; the converter is rated on the machine's peak power (§V-B).
# conventional_engine_kw is derived: Table 4's non-hybrid Capex / the standard 200 EUR/kW (the conventional Capex
# is the engine alone); a row crop hybrid's engine is R x that.
conventional_engine_kw: {orchard: 77.21, row_crop_medium: 175.09, row_crop_heavy: 210.11}
table4:
  orchard:
    mix: {battery_kwh: 21, em_peak_kw: 22, em_rated_kw: 9, capex_eur: 15233, conventional_capex_eur: 15442,
          opex_eur_per_year: 4574, conventional_opex_eur_per_year: 4980, payback_years: 0}
  row_crop_medium:
    R=0.86: {battery_kwh: 24, em_peak_kw: 66, em_rated_kw: 26, capex_eur: 36433, conventional_capex_eur: 35018,
             opex_eur_per_year: 15747, conventional_opex_eur_per_year: 16258, payback_years: 3.3}
  row_crop_heavy:
    R=0.92: {battery_kwh: 14, em_peak_kw: 51, em_rated_kw: 14, capex_eur: 42658, conventional_capex_eur: 42022,
             opex_eur_per_year: 16681, conventional_opex_eur_per_year: 16771, payback_years: 9.6}
