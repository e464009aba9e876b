"""fleetsim.weather."""
