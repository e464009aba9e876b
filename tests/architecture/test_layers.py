"""The layers of docs/architecture.md hold (issue 10, step 7).

The rules are the ``[tool.importlinter]`` contracts in pyproject.toml: the layer order, pure physics, a DES that
parses no files, reporting that never runs a simulation and no import circles. ``lint-imports`` checks them on the
package; the leak tests copy the package, plant one forbidden import and show that the contracts catch it, so a
contract that can no longer fail would fail here. The CLI rule (only public names, plain imports) is not an
import-linter contract type, so it is checked here on the syntax tree.
"""

from __future__ import annotations

import ast
import importlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import fleetsim.paths

REPO = fleetsim.paths.REPO_ROOT
PACKAGE = REPO / "fleetsim"
LINT = shutil.which("lint-imports")
needs_linter = pytest.mark.skipif(LINT is None, reason="import-linter is not installed (pip install -e '.[test]')")


def _copy_package(root: Path) -> Path:
    """A copy of the package and its contracts under ``root``; returns the copied package folder."""
    shutil.copytree(PACKAGE, root / "fleetsim", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "pyproject.toml", root / "pyproject.toml")
    return root / "fleetsim"


def _lint(root: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run([LINT, "--no-cache", "--config", str(root / "pyproject.toml")], cwd=root, env=env,
                          capture_output=True, text=True, timeout=300)


@needs_linter
def test_the_package_keeps_its_import_contracts() -> None:
    result = _lint(REPO)
    assert result.returncode == 0, result.stdout + result.stderr


#: (file to plant the import in, the import, the contract that must break and the text that must name it)
LEAKS = [
    ("physics/road.py", "from fleetsim.sim import tractor", "fleetsim.physics.road -> fleetsim.sim.tractor"),
    ("physics/battery.py", "from fleetsim.paths import DATA_DIR", "fleetsim.physics.battery -> fleetsim.paths"),
    ("report/results.py", "from fleetsim.sim import ledger", "fleetsim.report.results -> fleetsim.sim.ledger"),
    ("sim/ledger.py", "from fleetsim.config import load", "fleetsim.sim.ledger -> fleetsim.config.load"),
    ("weather/stats.py", "from fleetsim.config import schema", "fleetsim.weather.stats -> fleetsim.config.schema"),
]


@needs_linter
@pytest.mark.parametrize(("where", "statement", "named"), LEAKS, ids=[leak[0] for leak in LEAKS])
def test_a_planted_leak_breaks_the_contracts(tmp_path: Path, where: str, statement: str, named: str) -> None:
    target = _copy_package(tmp_path) / where
    target.write_text(target.read_text() + f"\n{statement}  # planted by the test\n")
    found = subprocess.run([sys.executable, "-c", "import fleetsim; print(fleetsim.__file__)"], cwd=tmp_path,
                           env={**os.environ, "PYTHONPATH": str(tmp_path)}, capture_output=True, text=True)
    assert found.stdout.strip().startswith(str(tmp_path)), "the linter would not see the copy"
    result = _lint(tmp_path)
    assert result.returncode != 0, f"lint-imports kept its contracts with `{statement}` in {where}"
    assert named in result.stdout, result.stdout


@needs_linter
def test_a_planted_cycle_breaks_the_contracts(tmp_path: Path) -> None:
    # weather.dataset is imported by the other weather modules; importing one of them back, even lazily, is a circle
    target = _copy_package(tmp_path) / "weather" / "dataset.py"
    target.write_text(target.read_text() + "\n\ndef _planted():\n    from fleetsim.weather import stats  # noqa\n")
    result = _lint(tmp_path)
    assert result.returncode != 0 and "No import circles" in result.stdout, result.stdout


#: What the CLI may import from: the public top level of these packages (names in their ``__all__``).
CLI_PUBLIC = ("fleetsim.api", "fleetsim.batch", "fleetsim.report", "fleetsim.weather", "fleetsim.bench")
CLI_FREE = ("fleetsim.exceptions", "fleetsim._version", "fleetsim.cli")


def _cli_imports() -> list[tuple[str, int, str, tuple[str, ...]]]:
    found = []
    for path in sorted((PACKAGE / "cli").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found.append((path.name, node.lineno, node.module, tuple(a.name for a in node.names)))
            elif isinstance(node, ast.Import):
                found += [(path.name, node.lineno, a.name, ()) for a in node.names]
    return found


def test_the_cli_imports_only_public_names_with_plain_imports() -> None:
    bad = []
    for file, line, module, names in _cli_imports():
        if module == "importlib" or module.startswith("importlib."):
            bad.append(f"cli/{file}:{line}: importlib hides a dependency")
        elif not module.startswith("fleetsim") or module.startswith(CLI_FREE) or module == "fleetsim":
            continue
        elif module not in CLI_PUBLIC:
            bad.append(f"cli/{file}:{line}: {module} is not a public package top level ({', '.join(CLI_PUBLIC)})")
        else:
            public = set(getattr(importlib.import_module(module), "__all__", ()))
            bad += [f"cli/{file}:{line}: {module}.{name} is not in its __all__" for name in names if name not in public]
    assert not bad, "\n".join(bad)
