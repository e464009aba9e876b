"""fleetsim.powertrain."""
