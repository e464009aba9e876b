"""PE2024 Table 4 (the vineyard day's operations) with the generator's shape settings, and its reader
(``data/duty_cycles/table4.csv``)."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

from fleetsim.exceptions import DataError
from fleetsim.paths import DATA_DIR

DEFAULT_TABLE4_PATH: Path = DATA_DIR / "duty_cycles" / "table4.csv"
LIGHT_MEDIUM_PART = "light_medium"
HEAVY_PART = "heavy"
_TABLE4_COLUMNS = (
    "operation", "label", "class", "time_s", "traction_kw_mean", "pto_kw_mean", "system_kw_max",
    "speed_kmh_mean", "fuel_l", "part", "speed_profile", "peak_channel", "traction_kw_sd", "pto_cv",
    "hydraulic_cv",
)
_PEAK_CHANNELS = ("traction_kw", "pto_kw", "hydraulic_kw")
_SPEED_PROFILES = ("random", "trapezoid")


@dataclass(frozen=True)
class OperationSpec:
    """One row of ``data/duty_cycles/table4.csv``: PE2024 Table 4 plus the generator's shape settings.

    Attributes
    ----------
    name, label, op_class, part : str
        Identifier, Table 4 label, Table 4 class (heavy/medium/light), day part (light_medium/heavy).
    duration_s : int
        Time [s].
    traction_kw_mean, pto_kw_mean : float
        Mean traction and PTO power [kW].
    system_kw_max : float
        Maximum system power traction + PTO + hydraulic [kW].
    speed_kmh_mean : float
        Mean vehicle speed [km/h].
    fuel_l : float
        Fuel of the conventional tractor [L].
    speed_profile : str
        "random" (AR(1) lognormal speed) or "trapezoid" (the transport acceleration test).
    peak_channel : str
        The channel that carries the peak event ("traction_kw", "pto_kw" or "hydraulic_kw").
    traction_kw_sd, pto_cv, hydraulic_cv : float
        Fluctuation sizes: traction standard deviation [kW], PTO and hydraulic coefficients of variation [-].
    """

    name: str
    label: str
    op_class: str
    part: str
    duration_s: int
    traction_kw_mean: float
    pto_kw_mean: float
    system_kw_max: float
    speed_kmh_mean: float
    fuel_l: float
    speed_profile: str
    peak_channel: str
    traction_kw_sd: float
    pto_cv: float
    hydraulic_cv: float

    def fuel_power_kw(self, density_kg_per_l: float, heating_value_mj_per_kg: float, efficiency: float) -> float:
        """Mean useful power implied by the fuel, f ρ HV η_PW-t / duration [kW] (PE2024 Eq. 1 numerator, Table 5)."""
        return self.fuel_l * density_kg_per_l * heating_value_mj_per_kg * 1000.0 * efficiency / self.duration_s

    def hydraulic_kw_mean(self, density_kg_per_l: float, heating_value_mj_per_kg: float, efficiency: float) -> float:
        """Mean hydraulic/auxiliary power: fuel power − traction − PTO, clipped at 0 [kW] (SPEC §12.4)."""
        residual = self.fuel_power_kw(density_kg_per_l, heating_value_mj_per_kg, efficiency)
        return max(residual - self.traction_kw_mean - self.pto_kw_mean, 0.0)

    def conventional_efficiency(
        self, density_kg_per_l: float, heating_value_mj_per_kg: float, efficiency: float
    ) -> float:
        """Conventional powertrain efficiency implied by the measured fuel and the generated mean power [-].

        Equals ``efficiency`` (η_PW-t = 0.25) unless the hydraulic power was clipped at 0.
        """
        mean_kw = self.traction_kw_mean + self.pto_kw_mean + self.hydraulic_kw_mean(
            density_kg_per_l, heating_value_mj_per_kg, efficiency
        )
        return mean_kw * self.duration_s / (self.fuel_l * density_kg_per_l * heating_value_mj_per_kg * 1000.0)


def load_table4(path: Path | str = DEFAULT_TABLE4_PATH) -> dict[str, OperationSpec]:
    """Read PE2024 Table 4 with the generator settings (``data/duty_cycles/table4.csv``).

    Raises
    ------
    DataError
        Missing file or column, a non-numeric value, an unknown peak channel or speed profile (names the row).
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as exc:
        raise DataError(path, "file", None, f"cannot be read: {exc}") from exc
    header = rows[0].keys() if rows else []
    for column in _TABLE4_COLUMNS:
        if column not in header:
            raise DataError(path, f"column '{column}'", None, "missing")
    specs: dict[str, OperationSpec] = {}
    for line, row in enumerate(rows, start=2):
        try:
            spec = OperationSpec(
                name=row["operation"],
                label=row["label"],
                op_class=row["class"],
                part=row["part"],
                duration_s=int(row["time_s"]),
                traction_kw_mean=float(row["traction_kw_mean"]),
                pto_kw_mean=float(row["pto_kw_mean"]),
                system_kw_max=float(row["system_kw_max"]),
                speed_kmh_mean=float(row["speed_kmh_mean"]),
                fuel_l=float(row["fuel_l"]),
                speed_profile=row["speed_profile"],
                peak_channel=row["peak_channel"],
                traction_kw_sd=float(row["traction_kw_sd"]),
                pto_cv=float(row["pto_cv"]),
                hydraulic_cv=float(row["hydraulic_cv"]),
            )
        except ValueError as exc:
            raise DataError(path, f"line {line}", row.get("operation"), f"bad number: {exc}") from exc
        if spec.peak_channel not in _PEAK_CHANNELS:
            raise DataError(path, f"line {line}, column 'peak_channel'", spec.peak_channel, f"one of {_PEAK_CHANNELS}")
        if spec.speed_profile not in _SPEED_PROFILES:
            raise DataError(
                path, f"line {line}, column 'speed_profile'", spec.speed_profile, f"one of {_SPEED_PROFILES}"
            )
        if spec.part not in (LIGHT_MEDIUM_PART, HEAVY_PART):
            raise DataError(path, f"line {line}, column 'part'", spec.part, "light_medium or heavy")
        if spec.duration_s <= 0 or spec.speed_kmh_mean <= 0.0 or spec.fuel_l <= 0.0:
            raise DataError(path, f"line {line}", spec.name, "time_s, speed_kmh_mean and fuel_l must be > 0")
        specs[spec.name] = spec
    return specs
