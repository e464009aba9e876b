"""The fleet cost of a scenario-year (issue 13, part 2): every column by hand on a tiny run, and an experiment with
``prices:`` gets the columns (round-number test book: tests/economics/data/round_numbers.yaml, not prices)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from fleetsim.batch.costs import scenario_cost
from fleetsim.cli import main
from fleetsim.config.prices import load_price_book
from fleetsim.paths import FARMS_DIR, WEATHER_DIR
from fleetsim.sim.scenario import run_scenario_year

from .conftest import CC, N_HOURS, soil_from_mask, system, tiny_farm

BOOK = Path(__file__).parents[1] / "economics" / "data" / "round_numbers.yaml"


def test_every_cost_column_by_hand(dry_season):
    # one CC tractor sows 10 ha of oats; the soil is workable from day 35 only, 5 days after the book's 15 April
    mask = np.zeros(N_HOURS, dtype=bool)
    mask[35 * 24:] = True
    farm = tiny_farm(slots=(("spring", "sow"),))
    spec = system(CC)
    res = run_scenario_year(farm, spec, dry_season, soil=soil_from_mask(mask))
    assert res.run["complete"]
    book = load_price_book(BOOK)
    cost = scenario_cost(farm, spec, book, res.run, res.vehicles, res.tasks, stop_h=res.simulated_h)
    v = res.vehicles[0]
    h = v.field_work_h + v.transport_h
    rated_kw = 50 / 0.85
    c0 = 50 * rated_kw + 200 * 50 + 500 * rated_kw  # motor, battery and glider; no tax
    # d = 0: annuity 1/10; resale (0.5)^2 C_0 at the end; housing and insurance 1 % each; one 50-kW charger at
    # 100 EUR/kW and its 50-kW grid connection at 50 EUR/kW, over 10 years; no battery replacement in one season
    assert cost.cost_capital_eur == pytest.approx((c0 - 0.25 * c0) / 10 + 0.02 * c0 + (5000 + 2500) / 10)
    assert cost.cost_energy_eur == pytest.approx(0.1 * res.run["grid_energy_kwh"])
    # Eq. 35 with k1 0.01, k2 1 over the life (10 × h hours), per year, × the electric factor 0.5
    assert cost.cost_maintenance_eur == pytest.approx(0.5 * c0 * 0.01 * (10 * h / 1000) / 10)
    assert cost.cost_labour_eur == pytest.approx(20 * 0.1 * h)  # autonomous: supervision 0.1 h per working hour
    sow = res.tasks[0]
    late_d = sow.completed_h / 24 - 30  # 16 March + 30 days = 15 April
    assert late_d > 5
    assert cost.cost_timeliness_eur == pytest.approx(10 * 1000 * 0.01 * late_d)
    parts = (cost.cost_capital_eur, cost.cost_energy_eur, cost.cost_maintenance_eur, cost.cost_labour_eur,
             cost.cost_timeliness_eur)
    assert cost.cost_total_eur == pytest.approx(sum(parts))
    assert cost.cost_total_eur_per_ha == pytest.approx(cost.cost_total_eur / 10)
    # CO2: grid kWh × 0.5 + the 50-kWh battery built over 10 years × 100 kg/kWh
    assert cost.co2_kg == pytest.approx(0.5 * res.run["grid_energy_kwh"] + 50 / 10 * 100)


def test_a_manned_diesel_pays_its_drivers_and_burns_diesel(always_workable, dry_season):
    farm = tiny_farm()
    spec = system({"name": "D", "vehicles": {"count": 2, "powertrain": "diesel"}, "energy_supply": {"kind": "pump"},
                   "schedule": {"kind": "manned", "hours_per_day": 10}})
    res = run_scenario_year(farm, spec, dry_season, soil=always_workable)
    cost = scenario_cost(farm, spec, load_price_book(BOOK), res.run, res.vehicles, res.tasks, stop_h=res.simulated_h)
    duty = sum(v.field_work_h + v.transport_h + v.charge_h + v.charge_queue_h for v in res.vehicles)
    assert cost.cost_labour_eur == pytest.approx(20 * duty)
    assert cost.cost_energy_eur == pytest.approx(res.run["diesel_l"] * 1.0 * 1.1)  # with 10 % lubricant
    assert cost.co2_kg == pytest.approx(3.0 * res.run["diesel_l"])  # no grid, no battery
    rated_kw = 50 / 0.85
    c0 = (100 + 500) * rated_kw
    assert cost.cost_capital_eur == pytest.approx(2 * 0.075 * c0 + 2 * 0.02 * c0)  # two tractors, no charger


def _experiment(tmp_path, **changes) -> Path:
    exp = {"name": "priced", "farm": str(FARMS_DIR / "uppsala_200ha.yaml"), "weather": str(WEATHER_DIR / "uppsala"),
           "seasons": 2, "prices": str(BOOK),
           "systems": [{"name": "CC", "vehicles": {"count": 2, "battery": {"rated_kwh": 50}},
                        "energy_supply": {"kind": "conductive", "chargers": 1, "charger_power_kw": 50}}], **changes}
    path = tmp_path / "priced.yaml"
    path.write_text(yaml.safe_dump(exp, sort_keys=False))
    return path


def test_an_experiment_with_prices_gets_the_cost_columns(tmp_path):
    out = tmp_path / "out"
    assert main(["run", str(_experiment(tmp_path)), "--out", str(out), "--quiet", "--no-figures", "--workers", "1"]) == 0
    runs = pd.read_parquet(out / "runs.parquet")
    for col in ("cost_capital_eur", "cost_energy_eur", "cost_maintenance_eur", "cost_labour_eur",
                "cost_timeliness_eur", "cost_total_eur", "cost_total_eur_per_ha", "co2_kg"):
        assert runs[col].notna().all() and (runs[col] >= 0).all(), col
    assert np.allclose(runs["cost_total_eur_per_ha"] * 200, runs["cost_total_eur"])
    summary = pd.read_csv(out / "summary.csv")
    assert "cost_total_eur_per_ha_mean" in summary.columns


@pytest.mark.parametrize(("prices", "needle"), [
    ("no_such_book", "no such price book"),
    ("ali2024_california", "currency"),  # USD: the columns are in euro
    ("beligoj2022_standard", "components.glider_per_kw"),  # B2022 prices the compared elements only
])
def test_a_price_book_that_cannot_price_the_fleet_is_refused_before_it_runs(tmp_path, capsys, prices, needle):
    out = tmp_path / "out"
    assert main(["run", str(_experiment(tmp_path, prices=prices)), "--out", str(out), "--quiet"]) == 2
    assert needle in capsys.readouterr().err
    assert not out.exists()


def test_the_printed_table_shows_the_cost_per_hectare(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(_experiment(tmp_path)), "--out", str(out), "--no-figures", "--workers", "1"]) == 0
    printed = capsys.readouterr().out
    assert "cost mean [EUR/ha]" in printed and "CO2 [t]" in printed
    summary = pd.read_csv(out / "summary.csv")
    mean = summary["cost_total_eur_per_ha_mean"].iloc[0]
    assert f"{mean:,.0f}" in printed
