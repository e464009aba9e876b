# Beligoj et al. (2022), "Feasibility evaluation of hybrid electric agricultural tractors based on life cycle cost
# analysis", IEEE Access 10, 28853-28867: the "standard" price combination of §VI-A-3 with the ranges of §VI-A-1/2,
# the discount rate and service life of §VI, the emission factors of §IV-E and Table 2's diesel data.
# Consumer prices in euro of the time of writing (the electricity price is ARERA's of September 2021).
name: beligoj2022_standard
currency: EUR
price_year: 2021
description: B2022's "standard" prices (§VI-A-3), ranges (§VI-A-1, 2), discount rate, life and CO2 factors.

energy:
  diesel_per_l: {value: 0.9, unit: EUR/L, source: "B2022 §VI-A-3 (standard); Table 2"}
  electricity_per_kwh: {value: 0.16, low: 0.10, high: 0.28, unit: EUR/kWh,
                        source: "B2022 §VI-A-2 and -3: ARERA low-voltage non-household, Sept. 2021, night charging"}

components:
  # §VI-A-3 prints "ICE 200 €/kWh": a typo for €/kW
  engine_per_kw: {value: 200.0, low: 50.0, high: 300.0, unit: EUR/kW,
                  source: "B2022 §VI-A-1 (range: Renius, 19 % of a 150-kW tractor) and -3 (standard)"}
  battery_per_kwh: {value: 150.0, low: 50.0, high: 250.0, unit: EUR/kWh,
                    source: "B2022 §VI-A-1 (BNEF 2020 survey) and -3"}
  # 30 €/kW rated for the row crop tractors, 40 €/kW for the orchard tractor (§VI-A-3)
  electric_motor_per_kw: {value: 30.0, low: 15.0, high: 60.0, unit: EUR/kW (rated),
                          source: "B2022 §VI-A-1 and -3 (row crop; orchard 40 EUR/kW)"}
  power_electronics_per_kw: {value: 30.0, low: 15.0, high: 60.0, unit: EUR/kW (peak),
                             source: "B2022 §VI-A-1 (EETT Roadmap 2017; Murugesan and Manickam) and -3"}

finance:
  discount_rate: {value: 0.08, low: 0.0369, high: 0.1387, unit: 1/year,
                  source: "B2022 §VI (8 %; German agriculture 3.69-13.87 %)"}
  service_life_h: {value: 10000.0, low: 6000.0, high: 12000.0, unit: h,
                   source: "B2022 §VI (global engine life requirement, Renius)"}

emissions:
  co2_per_kg_diesel: {value: 3.92, unit: kg CO2/kg diesel, source: "B2022 §IV-E (Moretti et al. 2017, energy allocation)"}
  co2_per_kwh_grid: {value: 0.33, unit: kg CO2/kWh,
                     source: "B2022 §IV-E (European low-voltage mix, mean of 2016 and 2030)"}
  co2_per_kwh_battery: {value: 100.0, low: 61.0, high: 106.0, unit: kg CO2/kWh built,
                        source: "B2022 §IV-E (Emilsson and Dahlloef 2019: 61-106)"}
  diesel_density: {value: 0.83, unit: kg/L, source: "B2022 Table 2"}
  diesel_heating_value: {value: 43.1, unit: MJ/kg, source: "B2022 Table 2; §IV-E"}
