# Operating policies against the study's (issue 12, step 9; docs/policies.md): CC and BES at the base case of
# Lagnelöv et al. (2020) and at the queue-free optimised configurations of the sensitivity experiment (CC*: one
# charger per vehicle, 5; BES*: 5 chargers and N_B = 4), each under the study's dispatch and under each new
# policy, one at a time. Every variant runs on the same seasons, so fleetsim report writes policies.csv: the paired
# per-season differences against the study's policy (mean, median, bootstrap 95 % interval) and the completion
# rates. Policies built so far: dispatch split_fields, charging opportunistic (threshold_soc 0.5). It needs runs that end when their task is done, so the
# authors' model runs here with field_runs: until_complete (its carry-over runs hand a vehicle to the fleet's one
# next task).
name: policies
description: Operating policies (dispatch, charging) against the study's, paired per season (issue 12).
farm: farms/uppsala_200ha.yaml
weather: weather/uppsala
seasons: all
replicates: 1
seed: 20200317
model_profile: lagnelov2020
model_options: {field_runs: until_complete}

systems:
  - name: CC
    vehicles: {count: 2, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: conductive, chargers: 1, charger_power_kw: 50}
  - name: BES
    vehicles: {count: 2, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: battery_exchange, chargers: 1, charger_power_kw: 50, additional_batteries: 1, swap_time_min: 10}
  - name: CC*
    vehicles: {count: 2, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: conductive, chargers: 5, charger_power_kw: 50}
  - name: BES*
    vehicles: {count: 2, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: battery_exchange, chargers: 5, charger_power_kw: 50, additional_batteries: 4, swap_time_min: 10}

sweep:
  mode: one_at_a_time
  parameters:
    dispatch: [slot_then_field, split_fields]
    charging.kind: [profile, proportional, opportunistic]
