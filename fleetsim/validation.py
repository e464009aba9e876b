"""Pydantic validation errors as :class:`~fleetsim.exceptions.ConfigError`: file, field path, value, what is allowed.

Outside the layers (like :mod:`fleetsim.exceptions`), so that every layer that validates a file with a pydantic
model — the configuration schema, the weather generator's parameter file — words its errors the same way.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any, TypeVar

from pydantic import BaseModel, TypeAdapter, ValidationError

from fleetsim.exceptions import ConfigError, SpecFieldError

__all__ = ["config_error_from", "field_path", "plain_message", "shown_value", "validate"]

M = TypeVar("M", bound=BaseModel)

_MISSING = object()


def field_path(loc: tuple[Any, ...], data: Any = _MISSING) -> str:
    """``('fields', 2, 'area_ha')`` → ``fields[2].area_ha`` (pydantic's union tags are dropped).

    With ``data``, a whole-number key of a mapping (a YAML key such as a month ``5``) is written ``.5``, an index of
    a list ``[5]``; without it every whole number is an index.
    """
    out = ""
    cur = data
    for part in loc:
        in_mapping = isinstance(cur, Mapping)
        if isinstance(part, int) and not in_mapping:
            out += f"[{part}]"
        elif isinstance(part, str) and ("[" in part or part.startswith("function-")):
            continue  # a union member tag such as 'ConductiveChargingSpec' is not a user-visible field
        else:
            out += f".{part}" if out else str(part)
        cur = _step(cur, part)
    return out or "(top level)"


def _step(cur: Any, part: Any) -> Any:
    try:
        return cur[part]
    except (KeyError, IndexError, TypeError):
        return _MISSING


def _value_at(data: Any, loc: tuple[Any, ...]) -> Any:
    cur = data
    for part in loc:
        cur = _step(cur, part)
        if cur is _MISSING:
            break
    return cur


def _user_loc(loc: tuple[Any, ...], data: Any, top_kind: str | None = None) -> tuple[Any, ...]:
    """Drop the tags pydantic inserts for tagged unions (``energy_supply.conductive.chargers`` → the data has no key
    'conductive', its ``kind`` is 'conductive'), so the path is the one the user wrote. At the top level a mapping
    without ``kind`` carries the tag ``top_kind`` (an experiment file: ``fleet``, the union's default)."""
    clean: list[Any] = []
    cur = data
    for i, part in enumerate(loc):
        default = top_kind if i == 0 else None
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


def _field_parts(field: str) -> tuple[str | int, ...]:
    """A :class:`SpecFieldError`'s dotted field as a location: ``variants[4].battery_from`` → ``('variants', 4,
    'battery_from')`` (an index in brackets is a list index)."""
    return tuple(int(p[1:-1]) if p.startswith("[") else p for p in re.findall(r"\[\d+\]|[^.\[\]]+", field))


def config_error_from(
    exc: ValidationError, file: Any, data: Any, prefix: str = "", *, top_kind: str | None = None
) -> ConfigError:
    """The first error of a pydantic ValidationError as a :class:`ConfigError` (``top_kind``: see :func:`validate`)."""
    err = exc.errors(include_url=False)[0]
    raw_loc = tuple(err.get("loc", ()))
    loc = _user_loc(raw_loc, data, top_kind)
    kind = err["type"]
    cause = (err.get("ctx") or {}).get("error")
    if isinstance(cause, SpecFieldError):  # a cross-field check names the field at fault
        loc = (*loc, *_field_parts(cause.field))
    if kind == "union_tag_invalid":  # the field at fault is the tag: 'charging.kind', not 'charging'
        discriminator = str((err.get("ctx") or {}).get("discriminator", ""))
        # (a callable discriminator, an experiment's kind, reads the mapping's 'kind')
        loc = (*loc, "kind" if discriminator.endswith("()") else discriminator.strip("'"))
    path = field_path(loc, data)
    if prefix:
        path = f"{prefix}.{path}" if path != "(top level)" else prefix
    if kind == "missing":
        return ConfigError(file, path, None, "a required field is missing")
    if kind == "extra_forbidden":
        return ConfigError(file, path, err.get("input"), "unknown key (not part of the schema)")
    value = _value_at(data, loc)
    if value is _MISSING and isinstance(cause, SpecFieldError):  # the cross-field check names a field not given
        value = None
    elif value is _MISSING or raw_loc[-1:] == ("[key]",):  # a bad mapping key: show the key, not its section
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


def validate(model: type[M], data: Any, file: Any, prefix: str = "", *, top_kind: str | None = None) -> M:
    """Validate ``data`` against ``model``, turning the first pydantic error into a :class:`ConfigError`.

    ``prefix`` is put before every field path; ``top_kind`` is the tag a top-level mapping without ``kind`` has
    when ``model`` is a union tagged by ``kind`` with a default.
    """
    try:
        return TypeAdapter(model).validate_python(data)
    except ValidationError as exc:
        raise config_error_from(exc, file, data, prefix, top_kind=top_kind) from None
