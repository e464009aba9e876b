"""Helpers of the batch tests: a tiny farm, tiny seasons and experiment files (2 fields, 2 000-hour seasons)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from fleetsim.weather.dataset import WeatherSeason, thornthwaite_heat_index

#: Monthly means of a cool temperate climate, January…December [°C] and K_l [-] (plausible, not fitted).
TEMPERATURE_C = [-4.0, -4.0, -1.0, 4.0, 10.0, 15.0, 17.0, 16.0, 11.0, 6.0, 1.0, -2.0]
SUNSHINE_FACTOR = [0.1, 0.2, 0.35, 0.5, 0.7, 0.75, 0.7, 0.6, 0.45, 0.3, 0.15, 0.1]

TINY_FARM = """\
name: tiny
soil: clay loam
season_start: "03-16"
implements: lagnelov_model.csv
fields:
  - {n: 1, crop: oats, area_ha: 4, distance_km: 1}
  - {n: 2, crop: barley, area_ha: 3, distance_km: 2}
periods:
  - {name: spring, opens: first_workable}
  - {name: autumn, opens: "05-01"}
slots:
  - {period: spring, operations: {oats: harrow, barley: harrow}}
  - {period: spring, operations: {oats: sow, barley: sow}}
  - {period: autumn, operations: {oats: plough, barley: plough}}
"""

SYSTEMS = """\
systems:
  - name: CC
    vehicles: {count: 1, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: conductive, chargers: 1, charger_power_kw: 50}
  - name: BES
    vehicles: {count: 1, powertrain: battery_electric, power_kw: 50, battery: {rated_kwh: 50}}
    energy_supply: {kind: battery_exchange, chargers: 1, charger_power_kw: 50, additional_batteries: 1}
  - name: Diesel
    vehicles: {count: 1, powertrain: diesel, power_kw: 50, diesel: {tank_l: 130}}
    energy_supply: {kind: pump, flow_l_per_min: 50}
"""


def tiny_season(label: str, year: int | None, seed: int, n_hours: int = 2000) -> WeatherSeason:
    """A season of rain in 6-h showers on about 4 % of the hours (a fixed seed: the same data every run)."""
    rng = np.random.default_rng(seed)
    precip = np.zeros(n_hours)
    for start in rng.choice(n_hours - 6, size=n_hours // 150, replace=False):
        precip[start:start + 6] = rng.uniform(0.2, 2.0)
    return WeatherSeason(label, year, "03-16", precip, np.array(TEMPERATURE_C), np.array(SUNSHINE_FACTOR),
                         thornthwaite_heat_index(TEMPERATURE_C))


def write_experiment(folder: Path, weather: Path, body: str = "", *, systems: str = SYSTEMS, name: str = "tiny_exp") -> Path:
    """An experiment file (and its farm file) in ``folder``; ``body`` adds top-level keys (sweep, seasons …)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "tiny_farm.yaml").write_text(TINY_FARM, encoding="utf-8")
    text = f"name: {name}\nfarm: tiny_farm.yaml\nweather: {weather}\nseed: 7\n" + textwrap.dedent(body) + systems
    path = folder / "experiment.yaml"
    path.write_text(text, encoding="utf-8")
    return path
