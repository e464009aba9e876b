"""Representative load traces of a fleet's operations for the series-hybrid DP (SPEC §12.5, step 1).

Per field operation (and one road-transport load), a seeded one-hour 1-s trace with the operation's mean field
power P_field (SPEC §5) whose implement part fluctuates within the implement's ASAE draft range.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from fleetsim.config.schema import FarmSpec, PeriodSpec, SlotSpec, VehicleSpec
from fleetsim.inputs.fieldwork import farm_implements, field_operations
from fleetsim.physics.constants import G_M_S2
from fleetsim.physics.forces import force_power_kw, road_resistance_force_n
from fleetsim.physics.noise import ar1_standardised
from fleetsim.powertrain.series_hybrid.model import DutyCycle, default_parameters

#: Length of the representative load trace of one operation [s] (SPEC §12.5: one hour at 1 s).
TRACE_DURATION_S = 3600.0
#: The operation key of road transport in the rate table (the DES draws road energy with operation None).
ROAD = None


@dataclass(frozen=True)
class OperationLoad:
    """The wheel load of one operation, from which its representative trace is built.

    Attributes
    ----------
    name : str
        Operation name ("harrow", …; "road" for transport).
    mean_wheel_kw : float
        Mean power at the wheels, P_field of SPEC §5 (or the road cruise power) [kW].
    spread_kw : float
        The part of the power that carries the draft spread: the implement power [kW] (0 on the road).
    spread_pct : float
        ASAE ± range of the implement draft [%] (0 when none is published).
    speed_kmh : float
        Constant vehicle speed of the trace [km/h].
    """

    name: str
    mean_wheel_kw: float
    spread_kw: float
    spread_pct: float
    speed_kmh: float


def reference_farm() -> FarmSpec:
    """A one-field farm with every :class:`FarmSpec` default and one slot per operation of the default
    implement set: its field operations are those of any farm that keeps the defaults (the study farm does)."""
    probe = FarmSpec(
        name="series-hybrid reference",
        fields=({"n": 1, "crop": "crop", "area_ha": 1.0, "distance_km": 1.0},),
        periods=(PeriodSpec(name="season", opens="first_workable"),),
        slots=(SlotSpec(period="season", operations={"crop": "harrow"}),),
    )
    ops = sorted(farm_implements(probe))
    return probe.model_copy(
        update={"slots": tuple(SlotSpec(period="season", operations={"crop": op}) for op in ops)}
    )


def road_load_kw(farm: FarmSpec, vehicle: VehicleSpec, g_m_s2: float = G_M_S2) -> float:
    """Wheel power of road transport at the cruise speed, (C_rr m g + ½ ρ v² C_D A) v [kW] (L2020 Eq. 4–8).

    31.5 kW for 3200 kg at 35 km/h with the SPEC §6 constants (3139 N rolling + 104 N drag).
    """
    r = farm.road
    force = road_resistance_force_n(
        vehicle.mass_kg,
        r.cruise_speed_kmh,
        rolling_resistance=r.rolling_resistance,
        drag_coefficient=r.drag_coefficient,
        frontal_area_m2=r.frontal_area_m2,
        air_density_kg_m3=r.air_density_kg_m3,
        g_m_s2=g_m_s2,
    )
    return float(force_power_kw(force, r.cruise_speed_kmh))


def operation_loads(
    farm: FarmSpec, vehicle: VehicleSpec, draft_factors: Mapping[str, float] | None = None
) -> dict[str | None, OperationLoad]:
    """The load of every field operation of ``farm`` for ``vehicle`` (SPEC §5), and of road transport (key None).

    P_field and the implement power come from :func:`fleetsim.inputs.fieldwork.field_operations`; the spread is the
    implement's ``draft_range_pct``.
    """
    implements = farm_implements(farm)
    speed = farm.field_constants.field_speed_kmh
    loads: dict[str | None, OperationLoad] = {}
    for name, op in field_operations(farm, vehicle, draft_factors).items():
        spread = implements[name].draft_range_pct or 0.0
        loads[name] = OperationLoad(name, op.field_power_kw, op.implement_power_kw, float(spread), speed)
    loads[ROAD] = OperationLoad("road", road_load_kw(farm, vehicle), 0.0, 0.0, farm.road.cruise_speed_kmh)
    return loads


def trace_seed(seed: int, name: str) -> np.random.SeedSequence:
    """The seed sequence of one operation's trace: (seed, CRC-32 of the name) — stable across processes."""
    return np.random.SeedSequence([seed, zlib.crc32(name.encode("utf-8"))])


def load_trace(
    load: OperationLoad,
    *,
    seed: int,
    duration_s: float = TRACE_DURATION_S,
    dt_s: float = 1.0,
    correlation_time_s: float | None = None,
) -> DutyCycle:
    """The representative 1-s load trace of one operation (SPEC §12.5).

    Traction power at the wheels P(t) = (P_mean − P_spread) + P_spread (1 + d(t)) at constant speed, no PTO and
    no hydraulics (P_field of SPEC §5 is a wheel power). The relative draft deviation d(t) is a seeded AR(1)
    series with standard deviation r/2 clipped to ±r, r = the ASAE range (so ±r is its ≈ 95 % band), then
    shifted to zero mean: the trace's mean is P_mean exactly.

    Parameters
    ----------
    load : OperationLoad
    seed : int
        Seed of the traces (with the operation's name, :func:`trace_seed`).
    duration_s : float
        Trace length [s] (one hour).
    dt_s : float
        Step [s].
    correlation_time_s : float, optional
        AR(1) correlation time [s]; default the vineyard generator's ``cycle_correlation_time_s`` (15 s).

    Returns
    -------
    DutyCycle
        Labelled with the operation's name.
    """
    n = int(round(duration_s / dt_s))
    tau = default_parameters().cycle_correlation_time_s if correlation_time_s is None else correlation_time_s
    r = load.spread_pct / 100.0
    if r > 0.0 and load.spread_kw > 0.0:
        rng = np.random.default_rng(trace_seed(seed, load.name))
        d = np.clip(0.5 * r * ar1_standardised(rng, n, tau, dt_s), -r, r)
        d -= d.mean()
    else:
        d = np.zeros(n)
    traction = (load.mean_wheel_kw - load.spread_kw) + load.spread_kw * (1.0 + d)
    zeros = np.zeros(n)
    return DutyCycle(
        time_s=np.arange(n) * dt_s,
        speed_m_s=np.full(n, load.speed_kmh / 3.6),
        traction_kw=traction,
        pto_kw=zeros,
        hydraulic_kw=zeros,
        operation=np.full(n, load.name),
        dt_s=dt_s,
        source=f"<{load.name} load trace>",
    )
