"""Parameter specifications shared by a core and its ROS node.

A core module lists its parameters once as ``ParamSpec`` rows; the node declares them with
descriptors from those rows (``lipm_common.ros_params``) and the core validates the values
(``validate``), so the ranges a user sees in ``ros2 param describe`` are the ones enforced.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

Value = bool | int | float | str | list[float] | list[int] | list[str]


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: name, default, description and the range it must lie in.

    ``low``/``high`` bound numbers (inclusive unless ``low_open``/``high_open``); ``choices``
    restricts strings. The type of ``default`` is the parameter's type.
    """

    name: str
    default: Value
    description: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] | None = None
    read_only: bool = False

    def check(self, value: Any) -> Value:
        """Return ``value`` converted to this parameter's type, or raise ``ValueError``."""
        value = _coerce(self, value)
        if isinstance(value, (bool, list)):
            return value
        if isinstance(value, (int, float)):
            if not math.isfinite(value):
                raise ValueError(f"{self.name} must be finite (got {value})")
            if self.low is not None and (value < self.low or (self.low_open and value == self.low)):
                rel = ">" if self.low_open else ">="
                raise ValueError(f"{self.name} must be {rel} {self.low} (got {value})")
            if self.high is not None and (
                value > self.high or (self.high_open and value == self.high)
            ):
                rel = "<" if self.high_open else "<="
                raise ValueError(f"{self.name} must be {rel} {self.high} (got {value})")
        if self.choices is not None and value not in self.choices:
            raise ValueError(
                f"{self.name} must be one of {', '.join(self.choices)} (got {value!r})"
            )
        return value


def _coerce(spec: ParamSpec, value: Any) -> Value:
    default = spec.default
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ValueError(f"{spec.name} must be a bool (got {value!r})")
        return value
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{spec.name} must be an integer (got {value!r})")
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{spec.name} must be a number (got {value!r})")
        return float(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ValueError(f"{spec.name} must be a string (got {value!r})")
        return value
    if value is None:  # a YAML [] reaches rclpy as a parameter of no type: the empty list
        return []
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"{spec.name} must be a list (got {value!r})")
    return list(value)


def defaults(specs: Iterable[ParamSpec]) -> dict[str, Value]:
    """The default value of every parameter, by name."""
    return {s.name: s.default for s in specs}


def validate(specs: Iterable[ParamSpec], values: Mapping[str, Any]) -> dict[str, Value]:
    """Check every value against its spec; unknown names are an error, missing ones default."""
    table = {s.name: s for s in specs}
    unknown = sorted(set(values) - set(table))
    if unknown:
        raise ValueError(f"unknown parameter(s): {', '.join(unknown)}")
    return {name: spec.check(values.get(name, spec.default)) for name, spec in table.items()}
