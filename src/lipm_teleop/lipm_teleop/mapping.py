"""Gamepad state (sensor_msgs/Joy arrays) to step commands, as a small state machine.

Axes map like teleop_twist_joy: ``stride_x = scale_stride_x * shaped(axes[axis_stride_x])``
and likewise for stride_y and turn, where ``shaped`` turns NaN/inf into 0, clamps to [-1, 1]
and applies a deadzone rescaled so the output is continuous at its edge.

Walking state: with ``require_enable_button`` the robot walks only while the enable button is
held. A press of the walk button (a 0 -> 1 change between consecutive Joy messages, enable
held) starts walking; the stop button, releasing enable, or losing Joy input (no message for
``joy_timeout``) stops it, and walking then needs a new press of the walk button. While not
walking the command is ``walk=false`` with zero strides.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from lipm_common.step_command import STOP, StepCommand

from .params import TeleopParams


@dataclass
class Counters:
    """Input statistics for /diagnostics."""

    messages: int = 0
    short_messages: int = 0
    non_finite_values: int = 0
    clamped_values: int = 0
    timeouts: int = 0


@dataclass(frozen=True)
class Notice:
    """Something the node should log; ``kind`` keys throttling (one of the KIND_* names)."""

    kind: str
    text: str
    warning: bool = True


KIND_SHORT = "short_message"
KIND_NON_FINITE = "non_finite"
KIND_CLAMPED = "clamped"
KIND_TIMEOUT = "timeout"
KIND_RESUMED = "resumed"


def shape_axis(value: float, deadzone: float) -> float:
    """An axis reading made safe: non-finite -> 0, clamped to [-1, 1], deadzone rescaled.

    ``out = sign(v) * (|v| - dz) / (1 - dz)`` for ``|v| > dz``, else 0.
    """
    if not math.isfinite(value):
        return 0.0
    magnitude = min(abs(value), 1.0)
    if magnitude <= deadzone:
        return 0.0
    return math.copysign(min((magnitude - deadzone) / (1.0 - deadzone), 1.0), value)


@dataclass
class Teleop:
    """Joy -> StepCommand. Times are seconds on any monotonic clock shared by both calls."""

    params: TeleopParams
    counters: Counters = field(default_factory=Counters)
    _command: StepCommand = STOP
    _walking: bool = False
    _walk_was_pressed: bool = True  # a walk button held when input (re)appears is no press
    _last_joy: float | None = None
    _timer_start: float | None = None
    _timed_out: bool = False
    _notices: dict[str, Notice] = field(default_factory=dict)

    @property
    def walking(self) -> bool:
        return self._walking

    @property
    def input_alive(self) -> bool:
        """True between a Joy message and its timeout."""
        return self._last_joy is not None and not self._timed_out

    def on_joy(self, now: float, axes: Sequence[float], buttons: Sequence[int]) -> StepCommand:
        """Take one Joy message (received at ``now``) and return the command it gives."""
        self.counters.messages += 1
        self._last_joy = now
        if self._timed_out:
            self._timed_out = False
            self._notify(KIND_RESUMED, "Joy input resumed; press walk to walk again", False)
        self._check_sizes(len(axes), len(buttons))
        self._check_values(axes)

        p = self.params

        def pressed(index: int) -> bool:
            return index < len(buttons) and buttons[index] != 0

        enabled = pressed(p.enable_button) or not p.require_enable_button
        walk_pressed = pressed(p.walk_button)
        if not enabled or pressed(p.stop_button):
            self._walking = False
        elif walk_pressed and not self._walk_was_pressed:
            self._walking = True
        self._walk_was_pressed = walk_pressed

        if not self._walking:
            self._command = STOP
        else:
            def axis(index: int, scale: float) -> float:
                raw = axes[index] if 0 <= index < len(axes) else 0.0
                return scale * shape_axis(raw, p.deadzone)

            self._command = StepCommand(
                walk=True,
                stride_x=axis(p.axis_stride_x, p.scale_stride_x),
                stride_y=axis(p.axis_stride_y, p.scale_stride_y),
                turn=axis(p.axis_turn, p.scale_turn),
            )
        return self._command

    def on_timer(self, now: float) -> StepCommand | None:
        """The command to publish at ``rate``, or None while there is no live Joy input.

        The first tick after the input went silent for ``joy_timeout`` (or, with no Joy at
        all, ``joy_timeout`` after the first tick) returns the stop command once.
        """
        if self._timer_start is None:
            self._timer_start = now
        if self._timed_out:
            return None
        since = self._last_joy if self._last_joy is not None else self._timer_start
        if now - since <= self.params.joy_timeout:
            return self._command if self._last_joy is not None else None
        self._timed_out = True
        self.counters.timeouts += 1
        self._walking = False
        self._walk_was_pressed = True
        self._command = STOP
        if self._last_joy is None:
            text = f"no Joy received within joy_timeout ({self.params.joy_timeout} s): walk=false"
        else:
            text = f"Joy silent for {now - since:.2f} s (joy_timeout {self.params.joy_timeout} s)"
            text += ": walk=false"
        self._notify(KIND_TIMEOUT, text)
        return STOP

    def take_notices(self) -> list[Notice]:
        """Notices since the last call, the latest of each kind (throttle by ``kind``)."""
        notices = list(self._notices.values())
        self._notices.clear()
        return notices

    def _notify(self, kind: str, text: str, warning: bool = True) -> None:
        self._notices.pop(kind, None)
        self._notices[kind] = Notice(kind, text, warning)

    def _check_sizes(self, n_axes: int, n_buttons: int) -> None:
        p = self.params
        if n_axes >= p.axes_needed and n_buttons >= p.buttons_needed:
            return
        self.counters.short_messages += 1
        self._notify(
            KIND_SHORT,
            f"Joy has {n_axes} axes and {n_buttons} buttons; profile {p.profile!r} expects at"
            f" least {p.axes_needed} axes and {p.buttons_needed} buttons (missing ones read"
            " as neutral / released)",
        )

    def _check_values(self, axes: Sequence[float]) -> None:
        non_finite = sum(1 for v in axes if not math.isfinite(v))
        clamped = sum(1 for v in axes if math.isfinite(v) and abs(v) > 1.0)
        if non_finite:
            self.counters.non_finite_values += non_finite
            text = f"Joy has {non_finite} non-finite axis value(s): read as 0"
            self._notify(KIND_NON_FINITE, text)
        if clamped:
            self.counters.clamped_values += clamped
            text = f"Joy has {clamped} axis value(s) outside [-1, 1]: clamped"
            self._notify(KIND_CLAMPED, text)
