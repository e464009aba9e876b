"""Series-hybrid tractors in the fleet DES (SPEC §12.5).

The DES thinks in wheel energy (:mod:`fleetsim.powertrain.base`). A series hybrid turns it into diesel and
battery energy at rates that its DP controller (:func:`fleetsim.powertrain.series_hybrid.dp.solve_dp`) finds
on a representative load:

1. per operation (and one road-transport load), a seeded one-hour 1-s trace with the operation's mean field
   power P_field (SPEC §5) whose implement part fluctuates within the implement's ASAE draft range
   (:func:`load_trace`);
2. the DP solves that trace twice: *charge-depleting* from ``soc_max`` with a free final SoC, and
   *charge-sustaining* from ``soc_cd_limit`` back to it (:func:`operation_rates`, cached in-process per
   (operation load, configuration));
3. the fleet powertrain draws fuel and battery at the charge-depleting rates while the battery is above
   ``soc_cd_limit``, then fuel alone at the charge-sustaining rate, until the tank reaches its reserve
   (:class:`SeriesHybridFleetPowertrain`).

The store (:class:`~fleetsim.powertrain.base.Store`) of a hybrid holds the battery's chemical energy above
``soc_cd_limit`` [kWh] and the diesel above the tank reserve [L]. Choices where SPEC is silent are listed in
``docs/hybrid_fleet.md``.
"""

from __future__ import annotations

import math
import time
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray
from scipy.signal import lfilter

from fleetsim.config.schema import FarmSpec, PeriodSpec, SeriesHybridSpec, SlotSpec, VehicleSpec
from fleetsim.exceptions import ConfigError, PhysicsError
from fleetsim.inputs.fieldwork import farm_implements, field_operations
from fleetsim.physics.forces import drag_force_n, force_power_kw
from fleetsim.powertrain.base import Draw, Store
from fleetsim.powertrain.series_hybrid.dp import DPResult, solve_dp
from fleetsim.powertrain.series_hybrid.model import (
    DutyCycle,
    SeriesHybridConfig,
    SeriesHybridParameters,
    control_outcomes,
    default_parameters,
    ice_start_fuel_g,
)

#: Length of the representative load trace of one operation [s] (SPEC §12.5: one hour at 1 s).
TRACE_DURATION_S = 3600.0
#: The operation key of road transport in the rate table (the DES draws road energy with operation None).
ROAD = None
#: Below this a rate [kWh/h] counts as zero (the charge-depleting trace did not deplete).
_RATE_EPS = 1e-9
#: Relative slack on the physical tank (reserve included) before a draw is an error.
_TANK_RTOL = 1e-9


# ------------------------------------------------------------------------------------------- loads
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


def road_load_kw(farm: FarmSpec, vehicle: VehicleSpec, g_m_s2: float = 9.81) -> float:
    """Wheel power of road transport at the cruise speed, (C_rr m g + ½ ρ v² C_D A) v [kW] (L2020 Eq. 4–8).

    31.5 kW for 3200 kg at 35 km/h with the SPEC §6 constants (3139 N rolling + 104 N drag).
    """
    r = farm.road
    force = r.rolling_resistance * vehicle.mass_kg * g_m_s2 + drag_force_n(
        r.cruise_speed_kmh,
        drag_coefficient=r.drag_coefficient,
        frontal_area_m2=r.frontal_area_m2,
        air_density_kg_m3=r.air_density_kg_m3,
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


def _ar1_standard(rng: np.random.Generator, n: int, correlation_time_s: float, dt_s: float) -> NDArray[np.float64]:
    """AR(1) series with zero sample mean and unit sample standard deviation [-]."""
    phi = math.exp(-dt_s / correlation_time_s)
    noise = rng.standard_normal(n)
    noise[0] /= math.sqrt(1.0 - phi * phi)  # stationary start
    z = lfilter([math.sqrt(1.0 - phi * phi)], [1.0, -phi], noise)
    z -= z.mean()
    sd = z.std()
    return z / sd if sd > 0.0 else z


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
        d = np.clip(0.5 * r * _ar1_standard(rng, n, tau, dt_s), -r, r)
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


# ------------------------------------------------------------------------------------------- rates
@dataclass(frozen=True)
class OperationRates:
    """Fuel and battery rates of one operation for one configuration, from the two DP solutions.

    Attributes
    ----------
    name : str
        Operation ("road" for transport).
    mean_wheel_kw : float
        Mean wheel power of the trace [kW]; converts the rates per hour into rates per wheel kWh.
    cd_fuel_l_per_h, cd_battery_kwh_per_h : float
        Charge-depleting: diesel [L/h] and battery chemical energy [kWh/h] (≥ 0), the means over the part of
        the DP trajectory with SoC above ``soc_cd_limit``.
    cs_fuel_l_per_h : float
        Charge-sustaining diesel [L/h], corrected to an exactly zero battery balance (see ``cs_residual``).
    cs_residual_battery_kwh_per_h : float
        The battery energy the charge-sustaining DP still used [kWh/h] (within one SoC grid step over the
        hour); charged to the fuel at the genset's best specific fuel use ``genset_l_per_kwh``.
    genset_l_per_kwh : float
        Diesel per kWh of generator output at the ICE's maximum-efficiency point (u1 = 2) [L/kWh].
    cd_soc_end, cs_soc_end : float
        SoC at the end of the two DP trajectories [-].
    cd_hours : float
        Length of the charge-depleting part used for the rates [h].
    dp_seconds : float
        Wall time of the two DP solutions (outcomes included) [s]; measured, not part of the results.
    """

    name: str
    mean_wheel_kw: float
    cd_fuel_l_per_h: float
    cd_battery_kwh_per_h: float
    cs_fuel_l_per_h: float
    cs_residual_battery_kwh_per_h: float
    genset_l_per_kwh: float
    cd_soc_end: float
    cs_soc_end: float
    cd_hours: float
    dp_seconds: float

    @property
    def cd_fuel_l_per_wheel_kwh(self) -> float:
        """Charge-depleting diesel per wheel kWh [L/kWh]."""
        return self.cd_fuel_l_per_h / self.mean_wheel_kw

    @property
    def cd_battery_kwh_per_wheel_kwh(self) -> float:
        """Charge-depleting battery energy per wheel kWh [kWh/kWh]."""
        return self.cd_battery_kwh_per_h / self.mean_wheel_kw

    @property
    def cs_fuel_l_per_wheel_kwh(self) -> float:
        """Charge-sustaining diesel per wheel kWh [L/kWh]."""
        return self.cs_fuel_l_per_h / self.mean_wheel_kw


@dataclass(frozen=True)
class _RateKey:
    """Everything the rates of one operation depend on (hashable: the cache key)."""

    config: SeriesHybridConfig
    load: OperationLoad
    seed: int
    soc_step: float
    soc_max: float
    soc_cd_limit: float
    params: SeriesHybridParameters


def hybrid_config(spec: SeriesHybridSpec) -> SeriesHybridConfig:
    """The DP configuration of a fleet hybrid spec."""
    return SeriesHybridConfig(spec.ice_kw, spec.generator_kw, spec.battery_kwh, spec.gear_ratio, spec.em_kw)


def operation_rates(
    spec: SeriesHybridSpec, load: OperationLoad, params: SeriesHybridParameters | None = None
) -> OperationRates:
    """Charge-depleting and charge-sustaining rates of one operation (SPEC §12.5), cached in-process.

    Raises
    ------
    PhysicsError
        If the DP finds no charge-sustaining control of the trace (the genset cannot carry the mean load) or
        no control at all from a full battery; the message names the configuration and the operation.
    """
    p = params or default_parameters()
    key = _RateKey(hybrid_config(spec), load, spec.seed, spec.soc_step, spec.soc_max, spec.soc_cd_limit, p)
    return _operation_rates(key)


@lru_cache(maxsize=512)
def _operation_rates(key: _RateKey) -> OperationRates:
    t0 = time.perf_counter()
    cfg, p, load = key.config, key.params, key.load
    cycle = load_trace(load, seed=key.seed)
    outcomes = control_outcomes(cfg, cycle, p)
    start_g = ice_start_fuel_g(cfg, p)
    what = (f"series hybrid (ICE {cfg.ice_kw:g} kW, generator {cfg.generator_kw:g} kW, battery "
            f"{cfg.battery_kwh:g} kWh, G {cfg.gear_ratio:g}, EM {cfg.em_kw:g} kW) at '{load.name}' "
            f"(mean {load.mean_wheel_kw:.1f} kW at the wheels)")
    cs = solve_dp(outcomes, cfg.battery_kwh, p, soc_step=key.soc_step, soc_initial=key.soc_cd_limit,
                  start_fuel_g=start_g, charge_sustaining=True)
    if not cs.feasible:
        raise PhysicsError(f"{what}: the DP finds no charge-sustaining control at SoC {key.soc_cd_limit:g} — the "
                           f"genset cannot carry the load; choose a larger ICE/generator")
    cd = solve_dp(outcomes, cfg.battery_kwh, p, soc_step=key.soc_step, soc_initial=key.soc_max,
                  start_fuel_g=start_g, charge_sustaining=False)
    if not cd.feasible:
        raise PhysicsError(f"{what}: the DP finds no feasible control from SoC {key.soc_max:g}")
    hours = cycle.dt_s * len(cycle) / 3600.0
    litres_per_g = 1.0 / (1000.0 * p.diesel_density_kg_per_l)
    cd_fuel, cd_battery, cd_hours = _charge_depleting_part(cd, key.soc_cd_limit, cycle.dt_s, litres_per_g)
    # u1 = 2 is a fixed operating point: the same fuel and generator output at every step and gear
    gen_kwh = float(outcomes.generator_kw[0, 1, 1]) * cycle.dt_s / 3600.0
    genset_l_per_kwh = float(outcomes.fuel_static_g[0, 1, 1]) * litres_per_g / gen_kwh
    cs_residual = float(cs.battery_kwh.sum()) / hours
    return OperationRates(
        name=load.name,
        mean_wheel_kw=load.mean_wheel_kw,
        cd_fuel_l_per_h=cd_fuel,
        cd_battery_kwh_per_h=cd_battery,
        cs_fuel_l_per_h=cs.fuel_l / hours + cs_residual * genset_l_per_kwh,
        cs_residual_battery_kwh_per_h=cs_residual,
        genset_l_per_kwh=genset_l_per_kwh,
        cd_soc_end=float(cd.soc[-1]),
        cs_soc_end=float(cs.soc[-1]),
        cd_hours=cd_hours,
        dp_seconds=time.perf_counter() - t0,
    )


def _charge_depleting_part(cd: DPResult, soc_cd_limit: float, dt_s: float, litres_per_g: float) -> tuple[float, float, float]:
    """Mean fuel [L/h] and battery [kWh/h] of the CD trajectory while its SoC is above the CD limit, and the
    length of that part [h]."""
    below = np.flatnonzero(cd.soc[1:] <= soc_cd_limit)
    n = int(below[0]) + 1 if below.size else cd.fuel_g.size
    h = n * dt_s / 3600.0
    battery = max(float(cd.battery_kwh[:n].sum()), 0.0) / h
    return float(cd.fuel_g[:n].sum()) * litres_per_g / h, battery, h


# ------------------------------------------------------------------------------------------- powertrain
@dataclass(frozen=True)
class SeriesHybridFleetPowertrain:
    """A series-hybrid fleet tractor behind the :class:`~fleetsim.powertrain.base.Powertrain` protocol.

    Attributes
    ----------
    spec : SeriesHybridSpec
    loads : mapping of operation name (None = road) to :class:`OperationLoad`
    params : SeriesHybridParameters
    """

    spec: SeriesHybridSpec
    loads: Mapping[str | None, OperationLoad]
    params: SeriesHybridParameters
    kind: str = "series_hybrid"

    @classmethod
    def from_spec(cls, vehicle: VehicleSpec, farm: FarmSpec | None = None,
                  draft_factors: Mapping[str, float] | None = None) -> SeriesHybridFleetPowertrain:
        """The powertrain of a vehicle spec, with the operation loads of ``farm`` (default
        :func:`reference_farm`, whose operations equal those of every farm that keeps FarmSpec's defaults).

        Raises
        ------
        ConfigError
            The vehicle has no ``hybrid`` section (not a series hybrid).
        """
        spec = vehicle.hybrid
        if spec is None:
            raise ConfigError("VehicleSpec", "hybrid", None, "a series_hybrid vehicle needs a 'hybrid' section")
        params = default_parameters()
        loads = operation_loads(farm if farm is not None else _reference_farm(), vehicle, draft_factors)
        return cls(spec=spec, loads=loads, params=params)

    def bind(self, farm: FarmSpec, vehicle: VehicleSpec,
             draft_factors: Mapping[str, float] | None = None) -> SeriesHybridFleetPowertrain:
        """The same powertrain with the operation loads of another farm (and a replicate's draft factors)."""
        return SeriesHybridFleetPowertrain(self.spec, operation_loads(farm, vehicle, draft_factors), self.params)

    # -------------------------------------------------------------- rates
    def rates(self, operation: str | None) -> OperationRates:
        """The cached rates of an operation (None: road transport)."""
        load = self.loads.get(operation)
        if load is None:
            known = sorted(k for k in self.loads if k is not None)
            raise PhysicsError(f"operation {operation!r} has no load for the series hybrid (known: {known})")
        return operation_rates(self.spec, load, self.params)

    def rate_table(self) -> list[OperationRates]:
        """The rates of every operation and of road transport (solves what is not cached yet)."""
        return [self.rates(op) for op in sorted(self.loads, key=lambda k: "" if k is None else k)]

    # -------------------------------------------------------------- the protocol
    @property
    def battery_window_kwh(self) -> float:
        """Battery chemical energy between ``soc_cd_limit`` and ``soc_max`` [kWh] (30 × 0.5 = 15 kWh)."""
        return self.spec.battery_kwh * (self.spec.soc_max - self.spec.soc_cd_limit)

    @property
    def usable_fuel_l(self) -> float:
        """Diesel above the reserve in a full tank [L] (130 × 0.9 = 117 L)."""
        return self.spec.tank_l - self.spec.reserve_l

    def full_store(self) -> Store:
        return Store(battery_kwh=self.battery_window_kwh, fuel_l=self.usable_fuel_l)

    def wheel_capacity_kwh(self, store: Store, operation: str | None) -> float:
        """Wheel energy [kWh] before the tank reserve: charge-depleting while the battery is above
        ``soc_cd_limit``, then charge-sustaining on fuel alone, all at ``operation``'s rates.

        E_cd = min(B / b_cd, F / f_cd); E = E_cd + (F − E_cd f_cd) / f_cs, with B, F the store, b and f the
        battery and fuel per wheel kWh.
        """
        r = self.rates(operation)
        e_cd, fuel_cd, _ = self._depleting(store, math.inf, r)
        fuel_left = max(store.fuel_l - fuel_cd, 0.0)
        return e_cd + fuel_left / r.cs_fuel_l_per_wheel_kwh

    def draw(self, store: Store, wheel_kwh: float, operation: str | None) -> tuple[Store, Draw]:
        """Deliver ``wheel_kwh``: the charge-depleting part first, the rest charge-sustaining.

        Raises
        ------
        PhysicsError
            If the draw would empty the physical tank (reserve included).
        """
        if wheel_kwh <= 0.0:
            return store, Draw()
        r = self.rates(operation)
        e_cd, fuel_cd, battery = self._depleting(store, wheel_kwh, r)
        fuel = fuel_cd + (wheel_kwh - e_cd) * r.cs_fuel_l_per_wheel_kwh
        new = Store(battery_kwh=store.battery_kwh - battery, fuel_l=store.fuel_l - fuel)
        if new.fuel_l < -self.spec.reserve_l - _TANK_RTOL * self.spec.tank_l:
            raise PhysicsError(f"series hybrid ran its tank dry at '{r.name}': {store.fuel_l + self.spec.reserve_l:.3f} L "
                               f"in the tank, {fuel:.3f} L needed for {wheel_kwh:.3f} kWh at the wheels")
        return new, Draw(battery_kwh=battery, fuel_l=fuel)

    def linear_draw(self) -> None:
        """None: a hybrid's draw depends on the operation and on the store (charge-depleting, then -sustaining)."""
        return None

    @staticmethod
    def _depleting(store: Store, wheel_kwh: float, r: OperationRates) -> tuple[float, float, float]:
        """(wheel energy [kWh], fuel [L], battery [kWh]) of the charge-depleting part of a draw of ``wheel_kwh``."""
        b, f = r.cd_battery_kwh_per_wheel_kwh, r.cd_fuel_l_per_wheel_kwh
        if store.battery_kwh <= 0.0:
            return 0.0, 0.0, 0.0
        if r.cd_battery_kwh_per_h <= _RATE_EPS:
            # the depleting solution does not deplete: it is how the hybrid runs while its battery is charged
            e = min(wheel_kwh, max(store.fuel_l, 0.0) / f) if f > 0.0 else wheel_kwh
            return e, e * f, 0.0
        e_battery = store.battery_kwh / b
        e_fuel = max(store.fuel_l, 0.0) / f if f > 0.0 else math.inf
        e = min(wheel_kwh, e_battery, e_fuel)
        battery = store.battery_kwh if e == e_battery else e * b  # exact emptying keeps the balance exact
        return e, e * f, battery


@lru_cache(maxsize=1)
def _reference_farm() -> FarmSpec:
    return reference_farm()
