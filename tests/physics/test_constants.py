"""One source of the study's constants: fleetsim.physics.constants, never a literal copy in a physics default.

Replaces the old tests that checked the keyword defaults against data/physics_defaults.yaml: the defaults now
name the constants, and these tests make sure no function or record of fleetsim.physics (and no keyword default
of the powertrains that repeats one) writes the number again.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import math
import pkgutil
import re
from pathlib import Path

import pytest

import fleetsim.physics
import fleetsim.powertrain
from fleetsim.physics import constants

#: every numeric constant of the module, name → value
NUMBERS: dict[str, int | float] = {
    name: value for name, value in vars(constants).items()
    if name.isupper() and isinstance(value, (int, float)) and not isinstance(value, bool)
}

#: (module, function or Class.field, parameter) whose literal default equals a constant by coincidence, and why
COINCIDENCES: dict[tuple[str, str, str], str] = {
    ("fieldwork", "asae_draft_n", "depth_cm"): "T = 1 for non-tillage implements: the neutral factor of Eq. 11",
    ("workability", "workable_fraction", "start_h"): "an hour index, not a physical constant",
}

PHYSICS_DIR = Path(fleetsim.physics.__file__).parent
POWERTRAIN_DIR = Path(fleetsim.powertrain.__file__).parent


def _literal_number(node: ast.expr) -> float | None:
    """The value of a numeric literal default (``0.1``, ``-2``, ``1.0 / 60.0``), None for anything else."""
    if isinstance(node, ast.Constant):
        value = node.value
        return value if isinstance(value, (int, float)) and not isinstance(value, bool) else None
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        inner = _literal_number(node.operand)
        return None if inner is None else (-inner if isinstance(node.op, ast.USub) else inner)
    if isinstance(node, ast.BinOp):
        left, right = _literal_number(node.left), _literal_number(node.right)
        if left is not None and right is not None:
            return eval(compile(ast.Expression(node), "<default>", "eval"))  # only numbers: checked above
    return None


def _literal_defaults(path: Path) -> list[tuple[str, str, float]]:
    """(function or Class, parameter, value) of every numeric literal default of a module: function keywords and
    class-level field defaults (dataclasses)."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            args = node.args
            positional = args.posonlyargs + args.args
            pairs = list(zip(positional[len(positional) - len(args.defaults):], args.defaults, strict=True))
            pairs += [(a, d) for a, d in zip(args.kwonlyargs, args.kw_defaults, strict=True) if d is not None]
            found += [(node.name, a.arg, v) for a, d in pairs if (v := _literal_number(d)) is not None]
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if (isinstance(item, ast.AnnAssign) and item.value is not None and isinstance(item.target, ast.Name)
                        and (v := _literal_number(item.value)) is not None):
                    found.append((node.name, item.target.id, v))
    return found


def _repeats(value: float) -> list[str]:
    return [name for name, constant in NUMBERS.items() if float(constant) == float(value)]


def test_no_physics_default_repeats_a_constant_as_a_literal() -> None:
    offenders = []
    modules = sorted(p for p in PHYSICS_DIR.glob("*.py") if p.name not in ("constants.py", "__init__.py"))
    assert len(modules) >= 9
    for path in modules:
        for owner, parameter, value in _literal_defaults(path):
            if (path.stem, owner, parameter) in COINCIDENCES:
                continue
            if names := _repeats(value):
                offenders.append(f"{path.stem}.{owner}({parameter}={value!r}) repeats {', '.join(names)}")
    assert not offenders, "name the constant of fleetsim.physics.constants instead:\n" + "\n".join(offenders)


def test_the_coincidences_still_exist() -> None:
    # an entry of COINCIDENCES that no longer matches a literal default is stale
    present = {(p.stem, owner, parameter) for p in PHYSICS_DIR.glob("*.py") for owner, parameter, _ in
               _literal_defaults(p)}
    assert set(COINCIDENCES) <= present


@pytest.mark.parametrize("module", ["series_hybrid/loads.py"])
def test_powertrain_physics_keywords_name_the_constants(module: str) -> None:
    # the powertrain functions that take a physics keyword (g, C_rr, ρ, …) take the constant as their default
    keywords = {"g_m_s2", "rolling_resistance", "drag_coefficient", "frontal_area_m2", "air_density_kg_m3",
                "mass_kg", "transmission_efficiency"}
    offenders = [f"{owner}({parameter}={value!r})" for owner, parameter, value in
                 _literal_defaults(POWERTRAIN_DIR / module) if parameter in keywords]
    assert not offenders


def _physics_callables() -> list[tuple[str, object]]:
    """Every public function and class of fleetsim.physics (classes for their generated ``__init__``)."""
    out = []
    for info in pkgutil.iter_modules(fleetsim.physics.__path__):
        module = importlib.import_module(f"fleetsim.physics.{info.name}")
        for name, obj in vars(module).items():
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == module.__name__:
                out.append((f"{info.name}.{name}", obj))
                if inspect.isclass(obj):
                    out += [(f"{info.name}.{name}.{m}", f) for m, f in vars(obj).items() if inspect.isfunction(f)]
    return out


def test_float_defaults_are_the_constant_objects() -> None:
    # inspect's view of the same rule: a float default equal to a constant is that constant's object (a literal
    # in another module is a different float object), unless it is a listed coincidence
    coincidences = {(m, p) for m, _, p in COINCIDENCES}
    checked = 0
    for qualified, obj in _physics_callables():
        try:
            parameters = inspect.signature(obj).parameters
        except (TypeError, ValueError):
            continue
        for name, parameter in parameters.items():
            default = parameter.default
            if not isinstance(default, float) or not _repeats(default):
                continue
            if (qualified.split(".")[0], name) in coincidences:
                continue
            assert any(default is constant for constant in NUMBERS.values()), f"{qualified}({name}={default!r})"
            checked += 1
    assert checked >= 60


def test_constants_are_finite_non_negative_numbers() -> None:
    assert len(NUMBERS) >= 35
    for name, value in NUMBERS.items():
        assert math.isfinite(value) and value >= 0, name
    assert dict(constants.SOIL_TEXTURE_FACTOR) == {
        "clay_loam": constants.SOIL_TEXTURE_FACTOR_CLAY_LOAM,
        "loam": constants.SOIL_TEXTURE_FACTOR_LOAM,
        "sandy_loam": constants.SOIL_TEXTURE_FACTOR_SANDY_LOAM,
    }
    with pytest.raises(TypeError):
        constants.SOIL_TEXTURE_FACTOR["clay_loam"] = 2.0  # type: ignore[index]  # shared: read-only
    assert constants.ACCEL_TIME_H == constants.ACCEL_TIME_MIN / 60.0


def test_every_constant_names_its_unit_and_source() -> None:
    # each assignment is preceded by a "#:" comment with a unit in brackets and a source (SPEC §n or L2020)
    lines = Path(constants.__file__).read_text(encoding="utf-8").splitlines()
    seen = 0
    for i, line in enumerate(lines):
        match = re.match(r"^([A-Z][A-Z0-9_]*)\b.*=", line)
        if not match:
            continue
        comment = []
        j = i - 1
        while j >= 0 and lines[j].startswith("#:"):
            comment.insert(0, lines[j])
            j -= 1
        text = " ".join(comment)
        assert "[" in text and "]" in text, f"{match.group(1)}: no unit"
        assert "SPEC §" in text or "L2020" in text, f"{match.group(1)}: no source"
        seen += 1
    assert seen == len(NUMBERS) + 1  # and the soil-factor table


def test_physics_constants_import_nothing_of_fleetsim() -> None:
    tree = ast.parse(Path(constants.__file__).read_text(encoding="utf-8"))
    imported = [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    imported += [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    assert not [m for m in imported if m.startswith("fleetsim")]
