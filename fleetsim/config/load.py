"""Reading YAML into the schema, with errors that name the file, the field path, the value and what is allowed."""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel

from fleetsim.exceptions import ConfigError
from fleetsim.validation import validate as validate_model

M = TypeVar("M", bound=BaseModel)

#: The tag of a top-level mapping without a ``kind`` (an experiment file: fleet unless it says otherwise;
#: fleetsim.config.experiment.AnyExperimentSpec).
_DEFAULT_TOP_KIND = "fleet"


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
    """Validate ``data`` against ``model``, turning the first pydantic error into a :class:`ConfigError`.

    The wording of the errors is :mod:`fleetsim.validation`'s (shared with the weather generator's file).
    """
    return validate_model(model, data, file, prefix, top_kind=_DEFAULT_TOP_KIND)


def load_farm(path: str | Path):  # -> FarmSpec
    """Read and validate a farm file (``farms/*.yaml``)."""
    from fleetsim.config.schema import FarmSpec

    data = read_yaml(path)
    return validate(FarmSpec, data, path)
