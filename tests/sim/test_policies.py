"""The DES's extension points: every kind a spec may name has its class in a registry, the tractor asks its
policies and never tests a class, and the charging policy has one source of truth (the spec's kind, or the
model option under ``kind: profile``)."""

from __future__ import annotations

import ast
import typing
from pathlib import Path

import pytest

from fleetsim.config.load import validate
from fleetsim.config.model import PROFILES
from fleetsim.config.schema import ChargingSpec, EnergySupplySpec, SystemSpec
from fleetsim.exceptions import ConfigError
from fleetsim.sim import tractor
from fleetsim.sim.charging import CHARGING_POLICIES, ChargingPolicy, charging_kind, make_charging_policy
from fleetsim.sim.dispatch import DISPATCH_POLICIES, Dispatch, make_dispatch
from fleetsim.sim.scenario import run_scenario_year
from fleetsim.sim.supplies import SUPPLIES, SupplyContext, make_supply

from .conftest import CC, DIESEL, same_record, system, tiny_farm, with_

HYBRID = {"name": "H", "vehicles": {"count": 1, "powertrain": "series_hybrid"},
          "energy_supply": {"kind": "pump_and_charger", "chargers": 1}}


def _literal_values(annotation) -> set[str]:
    return set(typing.get_args(annotation))


def test_every_kind_the_schema_accepts_has_a_registered_class():
    supply_kinds = {_literal_values(member.model_fields["kind"].annotation).pop()
                    for member in typing.get_args(typing.get_args(EnergySupplySpec)[0])}
    assert supply_kinds == {"conductive", "battery_exchange", "pump", "pump_and_charger", "mobile_exchange"}
    assert supply_kinds <= set(SUPPLIES)
    assert _literal_values(SystemSpec.model_fields["dispatch"].annotation) <= set(DISPATCH_POLICIES)
    assert _literal_values(ChargingSpec.model_fields["kind"].annotation) - {"profile"} <= set(CHARGING_POLICIES)


@pytest.mark.parametrize(("data", "profile", "kind"), [
    (CC, "physical", "proportional"),
    (CC, "lagnelov2020", "full_window"),
    (DIESEL, "lagnelov2020", "full_window"),
    (HYBRID, "lagnelov2020", "proportional"),  # the authors' model has no hybrid: proportional under both profiles
    (with_(CC, **{"charging.kind": "full_window"}), "physical", "full_window"),
    (with_(CC, **{"charging.kind": "proportional"}), "lagnelov2020", "proportional"),
])
def test_charging_kind_profile_takes_the_model_option_and_any_other_kind_wins(data, profile, kind):
    spec = system(data)
    assert charging_kind(spec, PROFILES[profile]) == kind
    policy = make_charging_policy(spec, PROFILES[profile])
    assert isinstance(policy, ChargingPolicy) and policy.kind == kind


def test_a_charging_kind_in_the_spec_gives_the_same_run_as_the_model_option(always_workable, dry_season):
    """``charging: {kind: full_window}`` under ``physical`` is the model option ``recharge: full_window``."""
    farm = tiny_farm(fields=((1, 20.0, 1.0),))
    by_option = run_scenario_year(farm, system(CC), dry_season, soil=always_workable,
                                  model=PROFILES["physical"].model_copy(update={"recharge": "full_window"}))
    by_spec = run_scenario_year(farm, system(with_(CC, **{"charging.kind": "full_window"})), dry_season,
                                soil=always_workable)
    proportional = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
    assert same_record(by_spec.run, by_option.run) and same_record(by_spec.vehicles[0], by_option.vehicles[0])
    assert by_spec.vehicles[0].charge_h > proportional.vehicles[0].charge_h  # (the option matters here)


def test_an_unknown_charging_kind_names_the_field_and_the_allowed_kinds():
    with pytest.raises(ConfigError) as err:
        validate(SystemSpec, with_(CC, **{"charging.kind": "threshold"}), "fleet.yaml")
    message = str(err.value)
    assert "fleet.yaml" in message and "charging.kind" in message
    assert "'profile'" in message and "'proportional'" in message and "'full_window'" in message


def test_make_functions_refuse_a_kind_without_a_class():
    import simpy

    from fleetsim.powertrain import make_powertrain
    from fleetsim.sim.ledger import Ledger

    env = simpy.Environment()
    with pytest.raises(ConfigError, match="dispatch"):
        make_dispatch("queue_aware", env, [])
    spec = system(CC)
    unknown = spec.energy_supply.model_copy(update={"kind": "wireless"})
    ctx = SupplyContext(env, Ledger(1), make_powertrain(spec.vehicles), 1)
    with pytest.raises(ConfigError, match="energy_supply.kind.*conductive"):
        make_supply(unknown, ctx)
    with pytest.raises(ConfigError, match="charging.kind"):
        make_charging_policy(spec.model_copy(update={"charging": ChargingSpec.model_construct(kind="eco")}),
                             PROFILES["physical"])


def test_registering_a_kind_twice_is_refused():
    from fleetsim.sim.charging import register_charging_policy
    from fleetsim.sim.dispatch import register_dispatch
    from fleetsim.sim.supplies import register_supply

    for register, kind in ((register_charging_policy, "proportional"), (register_charging_policy, "profile"),
                           (register_dispatch, "slot_then_field"), (register_supply, "conductive")):
        with pytest.raises(ValueError, match="already registered"):
            register(kind)(type("Twice", (), {}))


def test_the_dispatcher_satisfies_its_protocol():
    import simpy

    assert isinstance(make_dispatch("slot_then_field", simpy.Environment(), []), Dispatch)


def test_the_tractor_never_tests_a_class():
    """No isinstance, issubclass, type(...) or __class__ in the tractor process: it asks its policies."""
    tree = ast.parse(Path(tractor.__file__).read_text(encoding="utf-8"))
    tests = [node for node in ast.walk(tree)
             if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                 and node.func.id in {"isinstance", "issubclass", "type"})
             or (isinstance(node, ast.Attribute) and node.attr == "__class__")]
    assert tests == []


def test_the_run_limit_of_the_des_is_the_physics_eq14_bit_for_bit():
    """The DES calls physics.energy.field_run_time_h with floats (its scalar path); it is the array path's number."""
    import numpy as np

    from fleetsim.physics.energy import field_run_time_h

    rng = np.random.default_rng(14)
    capacity, road, power = rng.uniform(0, 60, 500), rng.uniform(0, 20, 500), rng.uniform(1, 80, 500)
    by_array = field_run_time_h(capacity, road, power)
    by_scalar = np.array([field_run_time_h(float(c), float(r), float(p)) for c, r, p in zip(capacity, road, power)])
    assert (by_scalar == by_array).all() and (by_array == 0).any() and (by_array > 0).any()
    assert field_run_time_h(31.33, 0.5, 40.0) == (31.33 - 2.0 * 0.5) / 40.0


def test_a_store_kept_by_the_policy_is_replenished_when_it_cannot_do_the_next_run(always_workable, dry_season):
    """A policy that never sends the vehicle to charge: after a run to its Eq. 14 limit the battery holds no run, so
    the tractor replenishes before each later run — one charge fewer than runs — and every balance closes."""
    from typing import Literal

    from fleetsim.sim.charging import ProportionalCharging, register_charging_policy

    class NeverSpec(ChargingSpec):
        kind: Literal["never"] = "never"  # type: ignore[assignment]

    @register_charging_policy("never")
    class Never(ProportionalCharging):
        def when_to_leave(self, vehicle, now_h: float) -> bool:
            return False

    try:
        farm = tiny_farm(fields=((1, 20.0, 1.0),))
        every_run = run_scenario_year(farm, system(CC), dry_season, soil=always_workable)
        never = run_scenario_year(farm, system(CC).model_copy(update={"charging": NeverSpec()}), dry_season,
                                  soil=always_workable)
    finally:
        CHARGING_POLICIES.pop("never", None)
    assert never.run.complete and never.vehicles[0].runs == every_run.vehicles[0].runs >= 3
    assert never.run.charges == never.vehicles[0].runs - 1 == every_run.run.charges - 1
    assert never.vehicles[0].field_area_ha == pytest.approx(20.0)


def test_every_registered_supply_satisfies_the_protocol():
    import simpy

    from fleetsim.powertrain import make_powertrain
    from fleetsim.sim.ledger import Ledger
    from fleetsim.sim.supplies import Supply

    specs = {"conductive": CC, "battery_exchange": with_(CC, energy_supply={"kind": "battery_exchange",
                                                                            "spare_batteries": 1}),
             "pump": DIESEL, "pump_and_charger": HYBRID}
    for kind, data in specs.items():
        spec = system(data)
        ctx = SupplyContext(simpy.Environment(), Ledger(1), make_powertrain(spec.vehicles), 1)
        supply = make_supply(spec.energy_supply, ctx)
        assert isinstance(supply, Supply) and isinstance(supply, SUPPLIES[kind])
