from __future__ import annotations

from pathlib import Path

import pytest

from fleetsim.paths import weather_raw_dir


@pytest.fixture(scope="session")
def weather_raw() -> Path:
    """The observed series in ../shared/weather-raw; the test is skipped when they are absent."""
    path = weather_raw_dir()
    if not (path / "lagnelov2020_precip_hourly_wide.csv").is_file():
        pytest.skip(f"observed weather not found at {path}")
    return path
