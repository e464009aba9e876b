"""CO₂-equivalent emissions of fuel, grid electricity and battery manufacture (B2022 §IV-E).

B2022 counts emissions proportional to the diesel burnt (3.92 kg CO₂ per kg of diesel, well to wheel), the grid
energy used (0.33 kg CO₂ per kWh, the mean of the European low-voltage mixes of 2016 and 2030) and the battery
capacity built (100 kg CO₂ per kWh); the factors live in the price book (``emissions``), these functions take them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def co2_kg(diesel_l: ArrayLike, grid_kwh: ArrayLike, battery_kwh_built: ArrayLike, *, kg_per_kg_diesel: float,
           diesel_density_kg_per_l: float, kg_per_kwh_grid: float, kg_per_kwh_battery: float) -> np.ndarray:
    """CO₂ [kg] = k_d ρ L + k_grid E_grid + k_bat E_bat,built (B2022 §IV-E)."""
    return (kg_per_kg_diesel * diesel_density_kg_per_l * np.asarray(diesel_l, dtype=float)
            + kg_per_kwh_grid * np.asarray(grid_kwh, dtype=float)
            + kg_per_kwh_battery * np.asarray(battery_kwh_built, dtype=float))
