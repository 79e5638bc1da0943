"""Declare a core's ``ParamSpec`` rows on an rclpy node and keep the values valid.

The specs stay the single source of truth: the descriptor a user sees (``ros2 param describe``)
carries each spec's description and range, and every value, at start-up or at run time, goes
through ``ParamSpec.check`` and the core's own cross-checks (``build``). Numbers are declared
with dynamic typing so that ``-p single_support_time:=1`` (an integer on the command line) is
accepted for a float parameter, as users expect, and then converted by the spec.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from lipm_common.param_spec import ParamSpec, Value


class ParameterError(Exception):
    """An invalid parameter at start-up: the node reports it and exits non-zero."""


def _constraints(spec: ParamSpec) -> str:
    parts = []
    if spec.low is not None:
        parts.append(f"{'>' if spec.low_open else '>='} {spec.low:g}")
    if spec.high is not None:
        parts.append(f"{'<' if spec.high_open else '<='} {spec.high:g}")
    if spec.choices is not None:
        parts.append("one of " + ", ".join(spec.choices))
    return " and ".join(parts)


class ParameterBinding[T]:
    """The node's parameters as one validated core object ``params`` of type ``T``.

    ``build`` turns the full name->value mapping into the core's parameter object and raises
    ``ValueError`` for a bad combination. ``defaults``, given the read-only values, returns
    defaults for the other parameters (for example those of a gamepad profile).
    ``on_change(new, changed_names)`` may veto a run-time change by returning a reason (for
    example "timing cannot change while walking"); when it accepts, ``params`` is replaced and
    the callback may apply the change.
    """

    def __init__(
        self,
        node: Node,
        specs: Iterable[ParamSpec],
        build: Callable[[dict[str, Value]], T],
        on_change: Callable[[T, set[str]], str | None] | None = None,
        defaults: Callable[[dict[str, Value]], Mapping[str, Value]] | None = None,
    ) -> None:
        self._node = node
        self._specs = {s.name: s for s in specs}
        self._build = build
        self._on_change = on_change
        values: dict[str, Value] = {}
        # Read-only parameters first: ``defaults`` may derive the others' defaults from them
        # (a gamepad profile); a value the user sets still overrides what it derives.
        ordered = sorted(self._specs.values(), key=lambda s: not s.read_only)
        derived: Mapping[str, Value] | None = None
        for spec in ordered:
            if derived is None and not spec.read_only:
                derived = self._derive(defaults, values) if defaults else {}
            default = spec.default if derived is None else derived.get(spec.name, spec.default)
            values[spec.name] = self._declare(spec, default)
        try:
            self.params: T = build(values)
        except ValueError as err:
            raise ParameterError(f"invalid parameters: {err}") from None
        self._values = values
        node.add_on_set_parameters_callback(self._on_set)

    def _declare(self, spec: ParamSpec, default: Value) -> Value:
        descriptor = ParameterDescriptor(
            description=spec.description,
            additional_constraints=_constraints(spec),
            read_only=spec.read_only,
            dynamic_typing=True,
        )
        raw = self._node.declare_parameter(spec.name, default, descriptor).value
        try:
            return spec.check(raw)
        except ValueError as err:
            raise ParameterError(f"invalid parameter {err}") from None

    @staticmethod
    def _derive(
        defaults: Callable[[dict[str, Value]], Mapping[str, Value]], values: dict[str, Value]
    ) -> Mapping[str, Value]:
        try:
            return defaults(values) or {}
        except ValueError as err:
            raise ParameterError(str(err)) from None

    @property
    def values(self) -> dict[str, Value]:
        """The current value of every parameter, by name (a copy)."""
        return dict(self._values)

    def _on_set(self, parameters: list[Parameter]) -> SetParametersResult:
        values = dict(self._values)
        changed: set[str] = set()
        try:
            for p in parameters:
                spec = self._specs.get(p.name)
                if spec is None:
                    continue  # not ours (e.g. use_sim_time): rclpy handles it
                values[p.name] = spec.check(p.value)
                changed.add(p.name)
            new = self._build(values)
        except ValueError as err:
            return SetParametersResult(successful=False, reason=str(err))
        if changed and self._on_change is not None:
            reason = self._on_change(new, changed)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
        self._values, self.params = values, new
        return SetParametersResult(successful=True)
