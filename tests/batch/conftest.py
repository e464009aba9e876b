"""Fixtures of the batch tests: tiny weather datasets (fast: 2 fields, 2 000-hour seasons)."""

from __future__ import annotations

from pathlib import Path

import pytest
from .batch_helpers import tiny_season, write_experiment

from fleetsim.weather.dataset import WeatherDataset


@pytest.fixture(scope="session")
def tiny_weather(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three 'observed' seasons 2001…2003 of 2 000 h."""
    seasons = tuple(tiny_season(str(2001 + i), 2001 + i, seed=100 + i) for i in range(3))
    folder = tmp_path_factory.mktemp("weather") / "tiny"
    WeatherDataset("tiny", seasons, {"kind": "observed", "source": "tests/batch/conftest.py"}).save(folder)
    return folder


@pytest.fixture
def experiment(tmp_path: Path, tiny_weather: Path) -> Path:
    """Three systems × 3 seasons, with a factorial sweep of the battery size on the electric systems."""
    return write_experiment(tmp_path / "exp", tiny_weather, "sweep:\n  parameters:\n    vehicles.battery.rated_kwh: [25, 50]\n")
