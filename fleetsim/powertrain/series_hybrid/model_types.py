"""The record types of the series-hybrid model: the control set, a sizing configuration, a duty cycle and the
per-step outcomes of every control (PE2024 §3.1.2, §3.2; SPEC §12.1–12.4)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from fleetsim.exceptions import ConfigError, DataError

#: u1: 1 all-electric (genset off), 2 ICE at its maximum-efficiency point, 3 ICE at maximum power,
#: 4 ICE follows the electric load at the best-efficiency speed (idles when the load is ≤ 0).
CONTROLS_U1: tuple[int, ...] = (1, 2, 3, 4)
#: u2: gearbox gear — "road" = total ratio 72, "work" = total ratio 167 (efficiency 0.95).
CONTROLS_U2: tuple[str, ...] = ("road", "work")
#: Flattened control index k = 2 * i1 + i2 (i1 = index in CONTROLS_U1, i2 = index in CONTROLS_U2).
CONTROL_PAIRS: tuple[tuple[int, str], ...] = tuple((u1, u2) for u1 in CONTROLS_U1 for u2 in CONTROLS_U2)


# ---------------------------------------------------------------------------------- configuration
@dataclass(frozen=True)
class SeriesHybridConfig:
    """One sizing configuration of the series hybrid (PE2024 §3.2.2).

    Attributes
    ----------
    ice_kw : float
        ICE rated power P_ICE-d [kW].
    generator_kw : float
        Generator (+ rectifier) rated power P_GEN-d [kW].
    battery_kwh : float
        Battery energy capacity E_bat [kWh].
    gear_ratio : float
        G, ICE → generator single gear: generator speed = ICE speed / G [-].
    em_kw : float
        Traction EM (+ inverter) rated power [kW] (80 = the reference EM, SPEC §12.1).

    Raises
    ------
    ConfigError
        A field is not a finite number > 0 (the message names the field and the value).
    """

    ice_kw: float
    generator_kw: float
    battery_kwh: float
    gear_ratio: float
    em_kw: float = 80.0

    def __post_init__(self) -> None:
        for name in ("ice_kw", "generator_kw", "battery_kwh", "gear_ratio", "em_kw"):
            value = getattr(self, name)
            ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
            if not ok or value <= 0.0:
                raise ConfigError("SeriesHybridConfig", name, value, "must be a finite number > 0")


# ------------------------------------------------------------------------------------- duty cycle
@dataclass(frozen=True)
class DutyCycle:
    """A load cycle sampled every ``dt_s`` (PE2024 §2; SPEC §12.4). All arrays have the same length T.

    Attributes
    ----------
    time_s : numpy.ndarray
        Sample start times [s].
    speed_m_s : numpy.ndarray
        Vehicle speed [m/s] (≥ 0); sets the EM speed through the gearbox (and the PTO through the EM).
    traction_kw : numpy.ndarray
        Power at the rear wheels [kW]. Negative = braking: the wheels drive the EM back through the gearbox
        (× 0.95); the EM regenerates up to its torque limit (Eq. 9) and the friction brakes take the rest.
        Whether the regenerated power may charge the battery (SoC < 0.85) is the DP's choice between the
        ``*_no_regen`` and the regular arrays of :class:`ControlOutcomes`.
    pto_kw : numpy.ndarray
        Power at the PTO shaft [kW] (≥ 0), driven by the traction EM through the PTO gear (3.6, η 0.98).
    hydraulic_kw : numpy.ndarray
        Power into the electric hydraulic pumps [kW] (≥ 0), drawn from the bus through the DC-DC (η 0.95).
    operation : numpy.ndarray of str
        Operation label of each sample ("rest", "atomizer", …).
    dt_s : float
        Step length [s].

    Raises
    ------
    DataError
        Arrays of different lengths, non-finite values, negative speed, PTO or hydraulic power, dt ≤ 0.
    """

    time_s: NDArray[np.float64]
    speed_m_s: NDArray[np.float64]
    traction_kw: NDArray[np.float64]
    pto_kw: NDArray[np.float64]
    hydraulic_kw: NDArray[np.float64]
    operation: NDArray[np.str_]
    dt_s: float = 1.0
    source: str = field(default="<generated>", compare=False)

    def __post_init__(self) -> None:
        n = None
        for name in ("time_s", "speed_m_s", "traction_kw", "pto_kw", "hydraulic_kw"):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.ndim != 1:
                raise DataError(self.source, f"column '{name}'", arr.shape, "must be one-dimensional")
            if n is None:
                n = arr.size
            if arr.size != n:
                raise DataError(self.source, f"column '{name}'", arr.size, f"length differs from time_s ({n})")
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise DataError(self.source, f"column '{name}', row {bad[0]}", arr[bad[0]], "must be finite")
            if name in ("speed_m_s", "pto_kw", "hydraulic_kw"):
                neg = np.flatnonzero(arr < 0.0)
                if neg.size:
                    raise DataError(self.source, f"column '{name}', row {neg[0]}", arr[neg[0]], "must be >= 0")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        op = np.asarray(self.operation).astype(str)
        if op.shape != (n,):
            raise DataError(self.source, "column 'operation'", op.shape, f"length differs from time_s ({n})")
        op.setflags(write=False)
        object.__setattr__(self, "operation", op)
        if not (isinstance(self.dt_s, (int, float)) and math.isfinite(self.dt_s) and self.dt_s > 0.0):
            raise DataError(self.source, "dt_s", self.dt_s, "must be a finite number > 0")

    def __len__(self) -> int:
        return int(self.time_s.size)

    @property
    def duration_s(self) -> float:
        """Cycle length T · dt [s]."""
        return len(self) * float(self.dt_s)

    @property
    def total_kw(self) -> NDArray[np.float64]:
        """System power traction + PTO + hydraulic [kW] (Table 4's "power system")."""
        return self.traction_kw + self.pto_kw + self.hydraulic_kw


# -------------------------------------------------------------------------------------- outcomes
@dataclass(frozen=True)
class ControlOutcomes:
    """Per-step outcomes of every control pair; arrays of shape (T, 4, 2) = time × u1 × u2.

    Axis 1 follows :data:`CONTROLS_U1` (1, 2, 3, 4), axis 2 :data:`CONTROLS_U2` (road, work). Nothing depends
    on the SoC. At infeasible points the numbers are finite but meaningless: use ``feasible``.

    Two variants of the battery quantities exist because PE2024 allows regenerative charging only below
    SoC 0.85: the plain arrays let the regenerated power charge the battery; the ``*_no_regen`` arrays send it
    to the friction brakes. Fuel, ICE power and dissipation are the same in both.

    Attributes
    ----------
    fuel_g : ndarray (T, 4, 2)
        Fuel burnt in the step [g]: static Eq. 5 plus the transient Eq. 6 term computed as if the previous
        step had used the same control (0 for u1 = 2, 3, whose ICE power is constant). For the exact term
        across a control change use :meth:`transition_fuel_g`. The ICE start fuel is not included.
    fuel_static_g : ndarray (T, 4, 2)
        Static fuel (Eq. 5) of the step [g] (idle fuel included for u1 = 4 at zero load).
    battery_chem_kwh : ndarray (T, 4, 2)
        Energy leaving the battery's chemical store in the step [kWh] (> 0 discharge, < 0 charge), C-rate
        efficiency Eq. 11 included; ΔSoC = −battery_chem_kwh / E_bat (Eq. 10). Regeneration allowed.
    battery_chem_no_regen_kwh : ndarray (T, 4, 2)
        The same with the regenerated power sent to the brakes (SoC ≥ 0.85) [kWh].
    regen_kwh : ndarray (T, 4, 2)
        Part of the charge due to regenerative braking = battery_chem_no_regen_kwh − battery_chem_kwh [kWh] (≥ 0).
    feasible : ndarray (T, 4, 2) of bool
        EM speed ≤ ω_max and torque ≤ Eq. 9 limit; generator likewise at the genset's speed and torque;
        u1 = 4 only if the ICE can supply the load at 70 % speed (P_ICE ≤ P_e); battery discharge ≤ 5C at the
        terminals. False = infinite cost. Regeneration allowed.
    feasible_no_regen : ndarray (T, 4, 2) of bool
        The same with regeneration disallowed (the discharge may then exceed 5C where it did not).
    dissipated_kw : ndarray (T, 4, 2)
        Generator power that must be dissipated because the battery charge power would exceed 2C [kW]
        (> 0 only for u1 = 2, 3; the DP adds penalty 100 when > 0). Regenerated power over the limit goes to the
        brakes first and is not counted here.
    ice_on : ndarray (T, 4, 2) of bool
        ICE running (u1 = 2, 3, 4, idling included); the DP adds the start fuel on an off → on change.
    ice_kw : ndarray (T, 4, 2)
        ICE brake power [kW] (0 when off or idling).
    generator_kw : ndarray (T, 4, 2)
        Generator electric power into the bus [kW] (≥ 0).
    battery_kw : ndarray (T, 4, 2)
        Battery terminal (bus) power [kW] (> 0 discharge), regeneration allowed, after the 2C limit.
    battery_no_regen_kw : ndarray (T, 4, 2)
        The same without regeneration [kW].
    em_electric_kw : ndarray (T, 4, 2)
        Traction EM electric power [kW] (< 0 regenerating; broadcast along u1).
    hydraulic_bus_kw : ndarray (T, 4, 2)
        Bus power of the hydraulic pumps through the DC-DC [kW] (broadcast along u1 and u2).
    dt_s : float
        Step length [s].
    ice_rated_kw, battery_kwh : float
        The configuration's P_ICE-d [kW] and E_bat [kWh].
    transient_fuel_coefficient : float
        The 0.2 of Eq. 6 [-].
    diesel_density_kg_per_l : float
        ρ [kg/L], to convert grams to litres (see :attr:`fuel_l`).
    """

    fuel_g: NDArray[np.float64]
    fuel_static_g: NDArray[np.float64]
    battery_chem_kwh: NDArray[np.float64]
    battery_chem_no_regen_kwh: NDArray[np.float64]
    regen_kwh: NDArray[np.float64]
    feasible: NDArray[np.bool_]
    feasible_no_regen: NDArray[np.bool_]
    dissipated_kw: NDArray[np.float64]
    ice_on: NDArray[np.bool_]
    ice_kw: NDArray[np.float64]
    generator_kw: NDArray[np.float64]
    battery_kw: NDArray[np.float64]
    battery_no_regen_kw: NDArray[np.float64]
    em_electric_kw: NDArray[np.float64]
    hydraulic_bus_kw: NDArray[np.float64]
    dt_s: float
    ice_rated_kw: float
    battery_kwh: float
    transient_fuel_coefficient: float
    diesel_density_kg_per_l: float

    @property
    def shape(self) -> tuple[int, int, int]:
        """(T, 4, 2)."""
        return self.fuel_g.shape  # type: ignore[return-value]

    @property
    def fuel_l(self) -> NDArray[np.float64]:
        """``fuel_g`` in litres [L] (g / (1000 ρ))."""
        return self.fuel_g / (1000.0 * self.diesel_density_kg_per_l)

    def transition_fuel_g(self, start_fuel_g: float = 0.0) -> NDArray[np.float64]:
        """Exact fuel of every step for every (previous, current) flat control pair [g], shape (T, 8, 8).

        ``out[t, j, k]`` = static fuel of control k at step t × (1 + 0.2 |P_ICE[t−1, j] − P_ICE[t, k]| / P_ICE-d)
        (Eq. 6) + ``start_fuel_g`` if the ICE is off under j and on under k. Flat index k = 2 i1 + i2
        (:data:`CONTROL_PAIRS`). At t = 0 the "previous" ICE power is that of control j at step 0.

        Parameters
        ----------
        start_fuel_g : float
            Fuel of one ICE start [g] (:func:`ice_start_fuel_g`).
        """
        t_steps = self.fuel_g.shape[0]
        static = self.fuel_static_g.reshape(t_steps, 8)
        ice = self.ice_kw.reshape(t_steps, 8)
        previous = np.vstack([ice[:1], ice[:-1]])
        delta = np.abs(previous[:, :, None] - ice[:, None, :])
        out = static[:, None, :] * (1.0 + self.transient_fuel_coefficient * delta / self.ice_rated_kw)
        on = self.ice_on.reshape(t_steps, 8)
        starts = (~on[:, :, None]) & on[:, None, :]
        return out + start_fuel_g * starts
