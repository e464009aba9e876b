"""The standardised AR(1) series of the representative load traces (SPEC §12.5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetsim.physics.noise import ar1_standardised


def test_sample_mean_zero_and_standard_deviation_one() -> None:
    z = ar1_standardised(np.random.default_rng(1), 3600, 15.0, 1.0)
    assert z.shape == (3600,)
    assert abs(z.mean()) < 1e-12 and z.std() == pytest.approx(1.0, rel=1e-12)


def test_lag_one_correlation_is_phi() -> None:
    # φ = exp(−Δt/τ) = exp(−1/15) = 0.9355; the sample lag-1 correlation of 200 000 steps is within ±0.005.
    z = ar1_standardised(np.random.default_rng(2), 200_000, 15.0, 1.0)
    assert np.corrcoef(z[:-1], z[1:])[0, 1] == pytest.approx(math.exp(-1.0 / 15.0), abs=0.005)


def test_seeded_and_degenerate() -> None:
    a = ar1_standardised(np.random.default_rng(3), 100, 15.0, 1.0)
    b = ar1_standardised(np.random.default_rng(3), 100, 15.0, 1.0)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ar1_standardised(np.random.default_rng(3), 1, 15.0, 1.0), [0.0])  # sd 0
