"""Powertrains behind one protocol (:class:`fleetsim.powertrain.base.Powertrain`)."""

from __future__ import annotations

from fleetsim.powertrain.base import Draw, Powertrain, Store

__all__ = ["Draw", "Powertrain", "Store", "make_powertrain"]


def make_powertrain(vehicle) -> Powertrain:  # vehicle: VehicleSpec
    """The powertrain object of a vehicle spec."""
    if vehicle.powertrain == "battery_electric":
        from fleetsim.powertrain.electric import BatteryElectric

        return BatteryElectric.from_spec(vehicle)
    if vehicle.powertrain == "diesel":
        from fleetsim.powertrain.diesel import Diesel

        return Diesel.from_spec(vehicle)
    if vehicle.powertrain == "series_hybrid":
        from fleetsim.powertrain.series_hybrid.fleet import SeriesHybridFleetPowertrain  # type: ignore[import-not-found]

        return SeriesHybridFleetPowertrain.from_spec(vehicle)
    raise ValueError(f"unknown powertrain {vehicle.powertrain!r}")
