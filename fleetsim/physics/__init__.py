"""fleetsim.physics."""
