"""fleetsim.batch."""
