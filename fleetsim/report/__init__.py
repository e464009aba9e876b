"""fleetsim.report."""
