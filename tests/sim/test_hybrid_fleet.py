"""Series-hybrid fleets in the DES (SPEC §12.5): tiny farms whose event logs are worked out by hand.

The hand-checked scenarios replace the DP by fixed rates (per wheel kWh: charge-depleting 0.24 L + 0.3 kWh,
charge-sustaining 0.4 L, the same on the road, so the run limit of L2020 Eq. 14 brings the vehicle back exactly
at its tank reserve); one scenario runs the real DP rates. Trip, field power and work rate come from the physics
functions (tested in tests/physics).
"""

from __future__ import annotations

import pytest

from fleetsim.exceptions import InvariantError
from fleetsim.physics.fieldwork import field_operation
from fleetsim.physics.road import road_trip
from fleetsim.paths import DATA_DIR
from fleetsim.powertrain.series_hybrid import fleet
from fleetsim.powertrain.series_hybrid.model import default_parameters
from fleetsim.refdata.implements import load_implements
from fleetsim.sim.supplies import SUPPLIES, PumpAndCharger
from fleetsim.sim.scenario import run_scenario_year

from .conftest import DIESEL, state_log, system, tiny_farm

APPROX = dict(rel=1e-9, abs=1e-9)

HARROW = field_operation(load_implements(DATA_DIR / "implements" / "lagnelov_model.csv")["harrow"], vehicle_power_kw=50.0, mass_kg=3200.0)
TRIP = road_trip(1.0, 3200.0)
TAU = TRIP.time_h                 # 0.045238 h one way
E_ROAD = TRIP.wheel_energy_kwh    # 0.8925 kWh one way
R = HARROW.work_rate_ha_per_h     # 1.8557 ha/h
P = HARROW.field_power_kw         # 50 kW
CD_L, CD_B, CS_L = 0.24, 0.3, 0.4  # per wheel kWh: L, kWh, L
WINDOW = 15.0                     # battery chemical energy between SoC 0.5 and 1.0 of 30 kWh
FUEL = 117.0                      # 130 L tank less its 10 % reserve
CAPACITY = WINDOW / CD_B + (FUEL - WINDOW / CD_B * CD_L) / CS_L  # 50 + (117 − 12) / 0.4 = 312.5 kWh
H_PER_L = 1.0 / (50.0 * 60.0)     # 50 L/min pump
CHARGE_FULL = WINDOW / (50.0 * 0.95)  # 15 kWh at 47.5 kW: 0.31579 h

HYBRID = {"name": "H", "vehicles": {"count": 1, "powertrain": "series_hybrid"},
          "energy_supply": {"kind": "pump_and_charger", "chargers": 1, "charger_power_kw": 50}}


def rates(name: str, mean_kw: float) -> fleet.OperationRates:
    return fleet.OperationRates(
        name=name, mean_wheel_kw=mean_kw, cd_fuel_l_per_h=CD_L * mean_kw, cd_battery_kwh_per_h=CD_B * mean_kw,
        cs_fuel_l_per_h=CS_L * mean_kw, cs_residual_battery_kwh_per_h=0.0, genset_l_per_kwh=0.27,
        cd_soc_end=0.5, cs_soc_end=0.5, cd_hours=1.0, dp_seconds=0.0,
    )


class FixedRates(fleet.SeriesHybridFleetPowertrain):
    def rates(self, operation):
        return rates("road", 31.5) if operation is None else rates(operation, P)


@pytest.fixture
def fixed_rates(monkeypatch):
    """make_powertrain builds the fleet hybrid with the fixed rates instead of the DP."""
    def from_spec(cls, vehicle, farm=None, draft_factors=None):
        return FixedRates(spec=vehicle.hybrid, loads={}, params=default_parameters())

    monkeypatch.setattr(fleet.SeriesHybridFleetPowertrain, "from_spec", classmethod(from_spec))


def logs_equal(actual, expected):
    assert [s for s, _, _ in actual] == [s for s, _, _ in expected]
    for (s, a0, a1), (_, e0, e1) in zip(actual, expected):
        assert a0 == pytest.approx(e0, **APPROX), s
        assert a1 == pytest.approx(e1, **APPROX), s


def test_two_runs_with_a_charger(fixed_rates, always_workable, dry_season) -> None:
    farm = tiny_farm(fields=((1, 20.0, 1.0),))
    res = run_scenario_year(farm, system(HYBRID), dry_season, soil=always_workable)
    # run 1: the full store gives 312.5 kWh at the wheels; the run limit is (312.5 − 2 E_road) / 50 = 6.2143 h
    run1 = (CAPACITY - 2 * E_ROAD) / P
    t = [0.0, TAU, TAU + run1, 2 * TAU + run1]
    # back exactly at the reserve: refuel 117 L at 50 L/min (0.039 h), then the free charger puts back 15 kWh
    t.append(t[-1] + FUEL * H_PER_L + CHARGE_FULL)
    rest_h = 20.0 / R - run1  # 4.564 h of work left for run 2
    t += [t[-1] + TAU, t[-1] + TAU + rest_h, t[-1] + 2 * TAU + rest_h]
    wheel2 = 2 * E_ROAD + P * rest_h  # 229.9 kWh: the 15 kWh are spent in the first 50 kWh, then CS
    litres2 = WINDOW / CD_B * CD_L + (wheel2 - WINDOW / CD_B) * CS_L
    t.append(t[-1] + litres2 * H_PER_L + CHARGE_FULL)
    logs_equal(state_log(res), [
        ("transport", t[0], t[1]), ("field_work", t[1], t[2]), ("transport", t[2], t[3]), ("charge", t[3], t[4]),
        ("transport", t[4], t[5]), ("field_work", t[5], t[6]), ("transport", t[6], t[7]), ("charge", t[7], t[8]),
    ])
    run = res.run
    assert run["t_d_days"] == pytest.approx(t[6] / 24.0, **APPROX)
    assert run["diesel_l"] == pytest.approx(FUEL + litres2, **APPROX)  # all refuelled: back to full at the end
    assert run["grid_energy_kwh"] == pytest.approx(2 * WINDOW / 0.95, **APPROX)
    assert (run["refuels"], run["charges"], run["queue_length_max"]) == (2, 2, 0)
    assert res.vehicles[0]["battery_drawn_kwh"] == pytest.approx(2 * WINDOW, **APPROX)


def test_without_chargers_the_second_run_is_charge_sustaining(fixed_rates, always_workable, dry_season) -> None:
    farm = tiny_farm(fields=((1, 20.0, 1.0),))
    data = {**HYBRID, "energy_supply": {"kind": "pump_and_charger"}}  # chargers: 0 by default
    res = run_scenario_year(farm, system(data), dry_season, soil=always_workable)
    run1 = (CAPACITY - 2 * E_ROAD) / P
    t3 = 2 * TAU + run1
    t4 = t3 + FUEL * H_PER_L  # refuel only
    rest_h = 20.0 / R - run1
    # run 2 on an empty battery window: CS only, 117 / 0.4 = 292.5 kWh available, 229.9 needed
    litres2 = (2 * E_ROAD + P * rest_h) * CS_L
    t8 = t4 + 2 * TAU + rest_h
    log = state_log(res)
    assert [s for s, _, _ in log] == ["transport", "field_work", "transport", "charge"] * 2
    assert (log[3][1], log[3][2]) == pytest.approx((t3, t4), **APPROX)
    assert log[-1][2] == pytest.approx(t8 + litres2 * H_PER_L, **APPROX)
    assert res.run["t_d_days"] == pytest.approx((t4 + TAU + rest_h) / 24.0, **APPROX)
    assert res.run["grid_energy_kwh"] == 0.0 and res.run["charges"] == 0
    assert res.vehicles[0]["battery_drawn_kwh"] == pytest.approx(WINDOW, **APPROX)
    assert res.run["diesel_l"] == pytest.approx(FUEL + litres2, **APPROX)


def test_hybrids_queue_for_the_pump_never_for_the_charger(fixed_rates, always_workable, dry_season) -> None:
    farm = tiny_farm(fields=((1, 5.0, 1.0),))
    data = {**HYBRID, "vehicles": {"count": 2, "powertrain": "series_hybrid"}}
    res = run_scenario_year(farm, system(data), dry_season, soil=always_workable)
    done = TAU + 5.0 / (2 * R)  # both on the field-task: rates add, 1.347 h
    back = done + TAU
    wheel = 2 * E_ROAD + P * (done - TAU)  # 69.1 kWh each: 50 kWh CD, the rest CS
    h = (WINDOW / CD_B * CD_L + (wheel - WINDOW / CD_B) * CS_L) * H_PER_L  # refuel time, 0.0066 h
    # vehicle 0 refuels, then takes the free charger; vehicle 1 waits for the pump, refuels, finds the
    # charger busy (0.316 h > 0.0066 h) and leaves without queueing for it
    logs_equal(state_log(res, 0), [("transport", 0.0, TAU), ("field_work", TAU, done), ("transport", done, back),
                                   ("charge", back, back + h + CHARGE_FULL)])
    logs_equal(state_log(res, 1), [("transport", 0.0, TAU), ("field_work", TAU, done), ("transport", done, back),
                                   ("charge_queue", back, back + h), ("charge", back + h, back + 2 * h),
                                   ("idle", back + 2 * h, back + h + CHARGE_FULL)])
    assert (res.run["charges"], res.run["refuels"], res.run["queue_length_max"]) == (1, 2, 1)
    assert res.run["queue_wait_h_mean"] == pytest.approx((0.0 + h) / 2, **APPROX)  # two refuels, one waited


class ForgetsFuel(PumpAndCharger):
    """Refuels without booking the litres."""

    def replenish(self, vehicle):
        before = self.ledger.fuel_refuelled_l
        yield from super().replenish(vehicle)
        self.ledger.fuel_refuelled_l = before


class ForgetsCharge(PumpAndCharger):
    """Charges without booking the energy."""

    def replenish(self, vehicle):
        before = self.ledger.battery_charged_kwh
        yield from super().replenish(vehicle)
        self.ledger.battery_charged_kwh = before


@pytest.mark.parametrize(("cls", "what"), [(ForgetsFuel, "diesel"), (ForgetsCharge, "battery energy")])
def test_balance_check_covers_both_stores(monkeypatch, fixed_rates, always_workable, dry_season, cls, what) -> None:
    monkeypatch.setitem(SUPPLIES, "pump_and_charger", cls)
    with pytest.raises(InvariantError, match=f"{what}.*balance broken"):
        run_scenario_year(tiny_farm(fields=((1, 20.0, 1.0),)), system(HYBRID), dry_season, soil=always_workable)


def test_dp_rates_on_a_tiny_farm(always_workable, dry_season) -> None:
    # the real DP rates (default hybrid, harrow at 50 kW); the run checks its balances itself
    farm = tiny_farm(fields=((1, 40.0, 2.0),))
    res = run_scenario_year(farm, system(HYBRID), dry_season, soil=always_workable)
    diesel = run_scenario_year(farm, system(DIESEL), dry_season, soil=always_workable)
    run, veh = res.run, res.vehicles[0]
    assert run["complete"]
    assert veh["field_work_h"] == pytest.approx(40.0 / R, **APPROX)  # the work itself does not depend on the powertrain
    assert run["wheel_energy_kwh"] == pytest.approx(diesel.run["wheel_energy_kwh"], **APPROX)
    # every run spends the whole 15 kWh window (CD ≈ 13.4 kWh/h) and the free charger refills it on return
    assert run["charges"] == run["refuels"] >= 2
    assert run["grid_energy_kwh"] == pytest.approx(run["charges"] * WINDOW / 0.95, **APPROX)
    assert veh["battery_drawn_kwh"] == pytest.approx(run["charges"] * WINDOW, **APPROX)
    # fuel: between all of it at the CD rate and all of it at the CS rate of the rate table, and below the diesel's
    pt = fleet.SeriesHybridFleetPowertrain.from_spec(system(HYBRID).vehicles)
    work, road = pt.rates("harrow"), pt.rates(None)
    lo = veh["wheel_field_kwh"] * work.cd_fuel_l_per_wheel_kwh + veh["wheel_road_kwh"] * road.cd_fuel_l_per_wheel_kwh
    hi = veh["wheel_field_kwh"] * work.cs_fuel_l_per_wheel_kwh + veh["wheel_road_kwh"] * road.cs_fuel_l_per_wheel_kwh
    assert lo < run["diesel_l"] < hi < diesel.run["diesel_l"]


@pytest.mark.parametrize("distance_km", [1.0, 10.0])
def test_a_full_run_ends_above_the_tank_reserve(distance_km) -> None:
    # the run limit prices the round trip at the field rates; the DES draws the field work, then the round trip
    # at the road rates (as tractor.py does). With the default hybrid a full harrow run still ends above the
    # reserve: the battery window is spent in the field and the road costs less per wheel kWh charge-sustaining
    pt = fleet.SeriesHybridFleetPowertrain.from_spec(system(HYBRID).vehicles)
    e_round = 2 * road_trip(distance_km, 3200.0).wheel_energy_kwh
    store = pt.full_store()
    store, _ = pt.draw(store, pt.wheel_capacity_kwh(store, "harrow") - e_round, "harrow")
    store, _ = pt.draw(store, e_round, None)
    assert 0.0 <= store.fuel_l < 0.01 * FUEL  # measured: 0.08 L at 1 km, 0.81 L at 10 km above the reserve
    assert store.battery_kwh == 0.0
    assert pt.rates(None).cs_fuel_l_per_wheel_kwh < pt.rates("harrow").cs_fuel_l_per_wheel_kwh
