"""Where the repository's bundled folders are (data/, weather/, farms/, experiments/)."""

from __future__ import annotations

import os
from pathlib import Path

#: The repository root (the package is installed in editable mode from a checkout).
REPO_ROOT: Path = Path(__file__).resolve().parents[1]
DATA_DIR: Path = REPO_ROOT / "data"
WEATHER_DIR: Path = REPO_ROOT / "weather"
FARMS_DIR: Path = REPO_ROOT / "farms"
EXPERIMENTS_DIR: Path = REPO_ROOT / "experiments"


def shared_dir() -> Path:
    """The ``shared/`` folder beside the checkout (observed data for validation), or ``$FLEETSIM_SHARED``."""
    env = os.environ.get("FLEETSIM_SHARED")
    return Path(env) if env else REPO_ROOT.parent / "shared"


def weather_raw_dir() -> Path:
    """``shared/weather-raw``: the observed SMHI series. Never copied into the repository."""
    return shared_dir() / "weather-raw"
