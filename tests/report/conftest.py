"""Fake results folders (see fake_results.py), each written once per test session; two of them reported on."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from fake_results import write_fake_results  # noqa: E402

from fleetsim.report import Results, load_results  # noqa: E402


@pytest.fixture(scope="session")
def results_dirs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """One folder per kind of experiment: no sweep, 2-parameter factorial, 4-parameter factorial, one-at-a-time."""
    root = tmp_path_factory.mktemp("results")
    dirs = {}
    for kind in ("base", "factorial", "factorial3", "one_at_a_time"):
        dirs[kind] = root / kind
        write_fake_results(dirs[kind], kind, n_seasons=5)
    return dirs


@pytest.fixture(scope="session")
def loaded(results_dirs: dict[str, Path]) -> dict[str, Results]:
    return {kind: load_results(path) for kind, path in results_dirs.items()}


@pytest.fixture(scope="session")
def reports(results_dirs: dict[str, Path]) -> dict[str, list[Path]]:
    """The files make_report wrote for the 2-parameter factorial (rendering is the slow part, so the other kinds
    are checked through draw_figures without writing, and the base case through the command line)."""
    from fleetsim.report import make_report

    return {"factorial": make_report(results_dirs["factorial"])}
