"""Errors a user can act on: what was wrong, where (file, field/row, value) and what is allowed."""

from __future__ import annotations

from typing import Any


class FleetsimError(Exception):
    """Base class of every error fleetsim raises on purpose."""


class ConfigError(FleetsimError):
    """A configuration file (farm, fleet, experiment) is invalid.

    The message names the file, the field path, the bad value and what is allowed.
    """

    def __init__(self, file: Any, field: str, value: Any, allowed: str) -> None:
        self.file = str(file)
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{self.file}: field '{field}' = {value!r}: {allowed}")


class DataError(FleetsimError):
    """An input data file (weather, implements, duty cycle) is malformed or out of range.

    The message names the file, the location (season, line/row, column) and the value.
    """

    def __init__(self, file: Any, location: str, value: Any, problem: str) -> None:
        self.file = str(file)
        self.location = location
        self.value = value
        self.problem = problem
        super().__init__(f"{self.file}: {location}: value {value!r}: {problem}")


class WeatherDataError(DataError):
    """A weather file or dataset is malformed, has gaps, or holds values out of range."""


class WaterBalanceError(FleetsimError):
    """The soil water balance does not close (inputs − outputs ≠ Δ storage)."""


class InvariantError(FleetsimError):
    """A simulation broke one of its own invariants (time, energy, area or battery balance)."""


class PhysicsError(FleetsimError):
    """A physically impossible request, e.g. implement power above the vehicle power with fixed widths."""


class SpecFieldError(ValueError):
    """A spec's cross-field check failed at ``field`` (a dotted path inside the spec that raises it, e.g.
    ``charging.reserve_soc``): the config error then names that field and its value, not the whole section."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field
