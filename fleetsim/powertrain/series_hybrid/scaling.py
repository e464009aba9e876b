"""Component scaling of PE2024 §3.2.2, Eq. 17–19 (after Ivanco & Filipi 2015).

x = √(P_scaled / P_base) (Eq. 17), ω_scaled = ω_base / x (Eq. 18), τ_scaled = x² τ_base (Eq. 19).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fleetsim.exceptions import PhysicsError
from fleetsim.powertrain.series_hybrid.components import RPM_TO_RAD_S


def scale_factor(scaled_power_kw: float, base_power_kw: float) -> float:
    """Scaling factor x = √(P_scaled / P_base), PE2024 Eq. 17 [-]."""
    if not (scaled_power_kw > 0.0 and base_power_kw > 0.0):
        raise PhysicsError(
            f"scale_factor: powers must be > 0 kW, got scaled {scaled_power_kw!r} and base {base_power_kw!r}"
        )
    return float(np.sqrt(scaled_power_kw / base_power_kw))


def scaled_speed(base_speed: float, x: float) -> float:
    """Nominal speed of the scaled component, ω_base / x, PE2024 Eq. 18 (same unit as base_speed)."""
    return base_speed / x


def scaled_torque_nm(base_torque_nm: float, x: float) -> float:
    """Nominal torque of the scaled component, x² τ_base, PE2024 Eq. 19 [N m]."""
    return x * x * base_torque_nm


@dataclass(frozen=True)
class ScaledEngine:
    """An ICE scaled from the reference engine (PE2024 Eq. 17–18; Eq. 7 shape kept).

    Attributes
    ----------
    rated_kw : float
        P_ICE-d [kW].
    rated_speed_rpm : float
        n_d, speed at rated power [rpm].
    """

    rated_kw: float
    rated_speed_rpm: float

    @property
    def rated_speed_rad_s(self) -> float:
        """n_d [rad/s]."""
        return self.rated_speed_rpm * RPM_TO_RAD_S


@dataclass(frozen=True)
class ScaledMachine:
    """An electric machine (EM or generator) scaled from the reference EM (PE2024 Eq. 17–19).

    Attributes
    ----------
    rated_kw : float
        Nominal power [kW].
    max_speed_rpm : float
        ω_max, the speed normaliser of Eq. 8–9 [rpm].
    max_torque_nm : float
        Rated torque, the torque normaliser of Eq. 8–9 [N m].
    """

    rated_kw: float
    max_speed_rpm: float
    max_torque_nm: float

    @property
    def max_speed_rad_s(self) -> float:
        """ω_max [rad/s]."""
        return self.max_speed_rpm * RPM_TO_RAD_S


def scale_engine(rated_kw: float, ref_rated_kw: float, ref_rated_speed_rpm: float) -> ScaledEngine:
    """Scale the reference ICE (55.4 kW at 2600 rpm) to ``rated_kw`` [kW] by Eq. 17–18."""
    x = scale_factor(rated_kw, ref_rated_kw)
    return ScaledEngine(rated_kw=rated_kw, rated_speed_rpm=scaled_speed(ref_rated_speed_rpm, x))


def scale_machine(
    rated_kw: float, ref_rated_kw: float, ref_max_speed_rpm: float, ref_max_torque_nm: float
) -> ScaledMachine:
    """Scale the reference EM (80 kW, 10 000 rpm, 280 N m) to ``rated_kw`` [kW] by Eq. 17–19."""
    x = scale_factor(rated_kw, ref_rated_kw)
    return ScaledMachine(
        rated_kw=rated_kw,
        max_speed_rpm=scaled_speed(ref_max_speed_rpm, x),
        max_torque_nm=scaled_torque_nm(ref_max_torque_nm, x),
    )
