"""The one registry type of the extension points (fleetsim.registry): every registry refuses to replace a kind
and names the field and the known kinds when a kind is missing."""

from __future__ import annotations

import pytest

from fleetsim.exceptions import ConfigError
from fleetsim.powertrain import POWERTRAINS
from fleetsim.registry import Registry
from fleetsim.sim.charging import CHARGING_POLICIES
from fleetsim.sim.dispatch import DISPATCH_POLICIES
from fleetsim.sim.supplies import SUPPLIES


def test_a_registry_refuses_a_second_registration_and_names_the_field_of_a_missing_kind() -> None:
    reg: Registry[type] = Registry("SystemSpec", "thing.kind", reserved=("auto",))
    cls = reg.register("a")(type("A", (), {}))
    assert reg.lookup("a") is cls and dict(reg) == {"a": cls}
    with pytest.raises(ValueError, match="already registered"):
        reg.add("a", int)
    with pytest.raises(ValueError, match="already registered"):
        reg.add("auto", int)
    with pytest.raises(ConfigError) as err:
        reg.lookup("b")
    assert "thing.kind" in str(err.value) and "['a'] or 'auto'" in str(err.value)


@pytest.mark.parametrize(("registry", "kinds"), [
    (SUPPLIES, {"conductive", "battery_exchange", "pump", "pump_and_charger"}),
    (DISPATCH_POLICIES, {"slot_then_field"}),
    (CHARGING_POLICIES, {"proportional", "full_window"}),
    (POWERTRAINS, {"battery_electric", "diesel", "series_hybrid"}),
], ids=["supplies", "dispatch", "charging", "powertrains"])
def test_every_extension_point_keeps_its_builtins_in_one_registry_type(registry, kinds) -> None:
    assert isinstance(registry, Registry) and kinds <= set(registry)
