# Ali et al. (2024), the cost-of-ownership model of electric, hybrid and diesel tractors (§III, Table IV), for
# California. US dollars of the paper's "today's dollars" (price_year 2023: its references were accessed in
# 2022-2023; the paper names no year). What the paper gives only in figures is not here yet: the
# charger's cost curve (Fig. 10) and the fuel and electricity price forecasts (Fig. 11) — the A2024 experiment
# (issue 13, part 3) adds them with their sources; a computation that needs them is refused naming the field.
name: ali2024_california
currency: USD
price_year: 2023
description: A2024 Table IV and §III (California).

components:
  engine_per_kw: {value: 128.0, unit: USD/kW, source: "A2024 Table IV, c_dmotor [54]"}
  electric_motor_per_kw: {value: 40.0, unit: USD/kW, source: "A2024 Table IV, c_emotor (motor and inverter) [11]"}
  battery_per_kwh: {value: 200.0, unit: USD/kWh, source: "A2024 Table IV, c_bat [53] (automotive prices, 5-year delay)"}
  glider_per_kw: {value: 640.0, unit: USD/kW, source: "A2024 Table IV: c_glider = 5 c_dmotor = 5 x 128 [11], [33]"}

infrastructure:
  # §III-B: no extra cost for Level 1 (about 1.4 kW); 1315 $/kW for Level 2, falling to 586 $/kW towards DC fast
  # charging (≥ 50 kW). The break points are fleetsim's reading (Level 2 from 7.2 kW; fleetsim's choice: piecewise-linear
  # through those points), docs/economics.md
  grid_upgrade: {points_kw: [1.4, 7.2, 50.0], per_kw: [0.0, 1315.0, 586.0], unit: USD/kW,
                 source: "A2024 §III-B and Fig. 10 (CARB [52]); break points: fleetsim"}

finance:
  sales_tax: {value: 0.085, unit: "1", source: "A2024 Table IV, c_tax (California) [55]"}
  loan_rate: {value: 0.03, unit: 1/year, source: "A2024 §III-A (5-year loan at 3 %)"}
  loan_years: {value: 5.0, unit: year, source: "A2024 §III-A"}
  life_years: {value: 15.0, unit: year, source: "A2024 base case (15 years)"}

ownership:
  housing_per_year: {value: 0.002, unit: 1/year of C_0, source: "A2024 Table IV [20]"}
  insurance_per_year: {value: 0.0025, unit: 1/year of C_0, source: "A2024 Table IV [20]"}
  lubricant_fraction: {value: 0.1, unit: "1 of the fuel cost", source: "A2024 Table IV, k_lub [20]"}
  repair_k1: {value: 0.0069, unit: "1", source: "A2024 Table IV, k_1 (ASAE D496) [44]"}
  repair_k2: {value: 2.0, unit: "1", source: "A2024 Table IV, k_2 [44]"}
  repair_electric_factor: {value: 0.625, low: 0.5, high: 0.75, unit: "1",
                           source: "A2024 Table IV, k_e: mean of [52] (0.5) and [56] (0.75)"}
  battery_cycles: {value: 1500.0, low: 1000.0, high: 3000.0, unit: cycles, source: "A2024 Table IV, n*_cycles [57]"}
  battery_midlife_factor: {value: 0.5, unit: "1", source: "A2024 Table IV, k_midlife [57]"}
  resale_c1: {value: 0.981, unit: "1", source: "A2024 Table IV [20]"}
  resale_c2: {value: 0.093, unit: 1/sqrt(year), source: "A2024 Table IV [20]"}
  resale_c3: {value: 0.0058, unit: 1/sqrt(h), source: "A2024 Table IV [20]"}
