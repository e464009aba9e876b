# A sample of experiments/table3_sweep.yaml (the corners of each factor, seasons 1-3) for the
# byte-identity test of issue 10 (tests/golden/test_byte_identity.py).
name: golden_table3_sample
description: Table 3 of Lagnelöv et al. (2020) — the full factorial of charger power, battery size, fleet size, spare batteries (BES) and chargers.
farm: ../../farms/uppsala_200ha.yaml
weather: ../../weather/uppsala
seasons: 1-3
replicates: 1
seed: 20200317
model_profile: lagnelov2020    # the study authors' model (SPEC §16)
# Every state change of 56 550 scenario-years would be ~4.5 GB: this sweep keeps runs, vehicles and tasks only.
states: false

systems:
  - name: CC
    vehicles: {count: 2, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: conductive, chargers: 1, charger_power_kw: 50}
    schedule: {kind: autonomous}
  - name: BES
    vehicles: {count: 2, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: battery_exchange, chargers: 1, charger_power_kw: 50, additional_batteries: 1, swap_time_min: 10}
    schedule: {kind: autonomous}
  - name: Diesel-24
    vehicles: {count: 2, powertrain: diesel, power_kw: 50, diesel: {tank_l: 130}}
    energy_supply: {kind: pump, flow_l_per_min: 50}
    schedule: {kind: autonomous}
  - name: Diesel-10
    vehicles: {count: 2, powertrain: diesel, power_kw: 50, diesel: {tank_l: 130}}
    energy_supply: {kind: pump, flow_l_per_min: 50}
    schedule: {kind: manned, hours_per_day: 10}

sweep:
  mode: factorial
  parameters:
    energy_supply.charger_power_kw: [10, 100]
    vehicles.battery.rated_kwh: [25, 150]
    vehicles.count: [1, 3]
    energy_supply.additional_batteries: {values: [1, 4], systems: [BES]}
    energy_supply.chargers: [1, 3]
