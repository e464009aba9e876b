"""Reading YAML into the schema, with errors that name the file, the field path, the value and what is allowed."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, TypeAdapter, ValidationError

from fleetsim.exceptions import ConfigError

M = TypeVar("M", bound=BaseModel)

_MISSING = object()


def field_path(loc: tuple[Any, ...]) -> str:
    """``('fields', 2, 'area_ha')`` → ``fields[2].area_ha`` (pydantic's union tags are dropped)."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif isinstance(part, str) and ("[" in part or part.startswith("function-")):
            continue  # a union member tag such as 'ConductiveChargingSpec' is not a user-visible field
        else:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def _value_at(data: Any, loc: tuple[Any, ...]) -> Any:
    cur = data
    for part in loc:
        try:
            cur = cur[part]
        except (KeyError, IndexError, TypeError):
            return _MISSING
    return cur


#: The tag of a top-level mapping without a ``kind`` (an experiment file: fleet unless it says otherwise).
_DEFAULT_TOP_KIND = "fleet"


def _user_loc(loc: tuple[Any, ...], data: Any) -> tuple[Any, ...]:
    """Drop the tags pydantic inserts for tagged unions (``energy_supply.conductive.chargers`` → the data has no key
    'conductive', its ``kind`` is 'conductive'), so the path is the one the user wrote. At the top level a mapping
    without ``kind`` carries the default tag (``fleet``: fleetsim.config.experiment.AnyExperimentSpec)."""
    clean: list[Any] = []
    cur = data
    for i, part in enumerate(loc):
        default = _DEFAULT_TOP_KIND if i == 0 else None
        if isinstance(cur, dict) and isinstance(part, str) and part not in cur and cur.get("kind", default) == part:
            continue
        clean.append(part)
        if isinstance(cur, dict):
            cur = cur.get(part)
        elif isinstance(cur, list) and isinstance(part, int) and 0 <= part < len(cur):
            cur = cur[part]
        else:
            cur = None
    return tuple(clean)


def config_error_from(exc: ValidationError, file: Any, data: Any, prefix: str = "") -> ConfigError:
    """The first error of a pydantic ValidationError as a :class:`ConfigError`."""
    err = exc.errors(include_url=False)[0]
    loc = _user_loc(tuple(err.get("loc", ())), data)
    kind = err["type"]
    if kind == "union_tag_invalid" and str((err.get("ctx") or {}).get("discriminator", "")).endswith("()"):
        loc = (*loc, "kind")  # a callable discriminator (an experiment's kind) reads the mapping's 'kind'
    path = field_path(loc)
    if prefix:
        path = f"{prefix}.{path}" if path != "(top level)" else prefix
    if kind == "missing":
        return ConfigError(file, path, None, "a required field is missing")
    if kind == "extra_forbidden":
        return ConfigError(file, path, err.get("input"), "unknown key (not part of the schema)")
    value = _value_at(data, loc)
    if value is _MISSING:
        value = err.get("input")
    return ConfigError(file, path, shown_value(value), plain_message(err["msg"], value))


def shown_value(value: Any) -> Any:
    """A value as the message shows it: a whole mapping or list (a section of the file) only by its keys or size."""
    if isinstance(value, dict):
        small = len(value) <= 4 and all(isinstance(v, str | int | float | bool) or v is None for v in value.values())
        items = [f"{k}: {v}" for k, v in value.items()] if small else [str(k) for k in list(value)[:6]]
        return "{" + ", ".join(items) + (", …" if len(value) > 6 and not small else "") + "}"
    if isinstance(value, list | tuple) and len(value) > 6:
        return f"[{len(value)} items]"
    return value


#: The validation library's phrases and the project's words for them.
_PLAIN = (
    ("Value error, ", ""),
    ("Input should be a valid integer, got a number with a fractional part", "must be a whole number"),
    ("Input should be a valid integer", "must be a whole number (not true/false, not text)"),
    ("Input should be a valid number", "must be a number (not true/false, not text)"),
    ("Input should be a valid boolean", "must be true or false"),
    ("Input should be a valid string", "must be a text"),
    ("Input should be a valid dictionary or instance of", "must be a section of keys like"),
    ("Input should be a valid list", "must be a list"),
    ("Input should be a valid tuple", "must be a list"),
    ("Input should be ", "must be "),
    ("Input tag ", "kind "),
    ("Unable to extract tag using discriminator 'kind'", "a 'kind' is missing"),
)


def plain_message(msg: str, value: Any = None) -> str:
    """A pydantic message in the project's words (the field and value are shown beside it)."""
    tag = re.match(r"Input tag '(.*)' found using ('\w+'|\w+\(\)) does not match any of the expected tags: (.*)$", msg)
    if tag:  # a callable discriminator (an experiment's kind) reads the field 'kind' too
        field = tag.group(2).strip("'") if tag.group(2).startswith("'") else "kind"
        return f"{field} '{tag.group(1)}' is not one of {tag.group(3)}"
    for jargon, plain in _PLAIN:
        msg = msg.replace(jargon, plain)
    if isinstance(value, bool) and ("whole number" in msg or "a number" in msg):
        msg += f" — {str(value).lower()} is a yes/no value"
    return msg


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping; a missing file or a syntax error is a ConfigError naming the file."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(path, "(file)", str(path), "is a folder, not a YAML file")
    if not path.is_file():
        raise ConfigError(path, "(file)", str(path), "file not found")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise ConfigError(path, "(file)", str(path), "not a text file (a YAML file is UTF-8 text)") from None
    except OSError as exc:
        raise ConfigError(path, "(file)", str(path), f"cannot be read: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "(file)"
        raise ConfigError(path, where, None, f"not valid YAML: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(data, dict):
        raise ConfigError(path, "(top level)", type(data).__name__, "the file must hold a mapping of keys")
    return data


def validate(model: type[M], data: Any, file: Any, prefix: str = "") -> M:
    """Validate ``data`` against ``model``, turning the first pydantic error into a :class:`ConfigError`."""
    try:
        return TypeAdapter(model).validate_python(data)
    except ValidationError as exc:
        raise config_error_from(exc, file, data, prefix) from None


def load_farm(path: str | Path):  # -> FarmSpec
    """Read and validate a farm file (``farms/*.yaml``)."""
    from fleetsim.config.schema import FarmSpec

    data = read_yaml(path)
    return validate(FarmSpec, data, path)
