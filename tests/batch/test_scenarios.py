"""Sweep expansion into scenario-years, seeds, and chunking (SPEC §2, §13, §14)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fleetsim.batch import plan_batch
from fleetsim.batch.scenarios import ScenarioYear, make_chunks, scenario_generator

from .batch_helpers import write_experiment


def test_factorial_expansion_counts_and_order(tmp_path: Path, tiny_weather: Path) -> None:
    # rated_kwh applies to CC and BES (they have a battery), additional_batteries to BES only, the count to all:
    # CC 2 × 2 = 4 points, BES 2 × 2 × 2 = 8, Diesel 2 → 14 points × 3 seasons × 2 replicates = 84 scenario-years.
    path = write_experiment(tmp_path, tiny_weather, """\
        replicates: 2
        sweep:
          mode: factorial
          parameters:
            vehicles.battery.rated_kwh: [25, 50]
            energy_supply.additional_batteries: [1, 2]
            vehicles.count: [1, 2]
        """)
    plan = plan_batch(path, out=tmp_path / "out")
    per_system = [sum(p.system_index == i for p in plan.points) for i in range(3)]
    assert per_system == [4, 8, 2]
    assert len(plan.scenarios) == 14 * 3 * 2
    assert [sc.order for sc in plan.scenarios] == list(range(84))
    first = plan.scenarios[:7]
    # canonical order: point, then season, then replicate
    assert [(s.point_index, s.season, s.replicate) for s in first] == [
        (0, "2001", 0), (0, "2001", 1), (0, "2002", 0), (0, "2002", 1), (0, "2003", 0), (0, "2003", 1), (1, "2001", 0)]
    bes = [p for p in plan.points if p.system_name == "BES"]
    # N_B → N_B + N_V station batteries (SPEC §8, §16): N_B = 2 with N_V = 2 gives 4 full batteries.
    p = next(p for p in bes if dict(p.values) == {"vehicles.battery.rated_kwh": 50,
                                                  "energy_supply.additional_batteries": 2, "vehicles.count": 2})
    assert p.system.energy_supply.station_batteries(p.system.vehicles.count) == 4
    assert not any("energy_supply.additional_batteries" in dict(p.values) for p in plan.points if p.system_name != "BES")
    assert not plan.out_dir.exists()  # planning writes nothing


def test_one_at_a_time_expansion(tmp_path: Path, tiny_weather: Path) -> None:
    # One-at-a-time: each parameter alone from the base case. CC: 2 (P_C) + 3 (N_V) + 2 (D_F) = 7 points;
    # Diesel has no charger: 3 + 2 = 5 points.
    systems = """\
systems:
  - name: CC
    vehicles: {count: 1, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: conductive, chargers: 1, charger_power_kw: 50}
  - name: Diesel
    vehicles: {count: 1, powertrain: diesel, power_kw: 50, diesel: {tank_l: 130}}
    energy_supply: {kind: pump, flow_l_per_min: 50}
"""
    path = write_experiment(tmp_path, tiny_weather, """\
        seasons: "2001"
        sweep:
          mode: one_at_a_time
          parameters:
            energy_supply.charger_power_kw: [25, 75]
            vehicles.count: [1, 2, 3]
            farm.fields.distance_km: [0.5, 4]
        """, systems=systems)
    plan = plan_batch(path, out=tmp_path / "out")
    cc = [p for p in plan.points if p.system_name == "CC"]
    diesel = [p for p in plan.points if p.system_name == "Diesel"]
    assert len(cc) == 7 and len(diesel) == 5
    assert all(len(p.values) == 1 for p in plan.points)
    far = next(p for p in cc if p.values == (("farm.fields.distance_km", 4),))
    assert {f.distance_km for f in far.farm.fields} == {4.0}
    assert far.system.energy_supply.charger_power_kw == 50  # the other parameters stay at the base case
    assert len(plan.scenarios) == 12


def test_seeds_are_per_scenario_year() -> None:
    a = ScenarioYear(0, 0, 1, 2, "2003", 0)
    b = ScenarioYear(5, 0, 1, 2, "2003", 1)  # another replicate
    same = ScenarioYear(9, 0, 1, 2, "2003", 0)  # same key, other order: same draws
    assert scenario_generator(7, a).random() == scenario_generator(7, same).random()
    assert scenario_generator(7, a).random() != scenario_generator(7, b).random()
    assert scenario_generator(7, a).random() != scenario_generator(8, a).random()
    expected = np.random.Generator(np.random.PCG64(np.random.SeedSequence(7, spawn_key=(0, 1, 2, 0)))).random()
    assert scenario_generator(7, a).random() == expected


def test_chunks_are_contiguous_and_within_one_system() -> None:
    scs = [ScenarioYear(i, i // 5, 0, i % 5, str(i % 5), 0) for i in range(15)]
    pending = [s for s in scs if s.order not in {3, 4}]
    chunks = make_chunks(pending, n_total=13, workers=1, max_size=4, per_worker=1)
    assert [[s.order for s in c] for c in chunks] == [[0, 1, 2], [5, 6, 7, 8], [9], [10, 11, 12, 13], [14]]
