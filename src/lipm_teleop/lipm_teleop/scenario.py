"""Scripted gamepad input: a scenario of timed key frames rendered into Joy arrays.

A scenario file::

    description: free text               # optional
    duration: 21.0                       # [s] optional, default: time of the last frame
    frames:                              # key frames, strictly increasing times
      - time: 0.0                        # [s] from the start of the scenario
        buttons: [enable]                # held from this frame until the next frame listing
                                         # buttons: names enable / walk / stop, or Joy indices
        sticks: {stride_x: 0.0}          # logical sticks stride_x / stride_y / turn in [-1, 1]
        axes: {4: -1.0}                  # raw Joy axes by index, values in [-1, 1]
      - time: 2.0
        sticks: {stride_x: 1.0}          # ramps linearly from the previous key of this stick

Each stick and raw axis is its own channel: neutral (0) until its first key frame, linear
between its key frames, held after its last. A logical stick value is the fraction of the
profile's scale that the teleop mapping will output (1.0 = +scale): the renderer puts it on the
profile's axis, flips it when the profile's scale is negative and undoes the profile's deadzone
rescaling, so the pad's Joy message carries what a human would have done with that pad.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import NoReturn

import yaml

from .params import TeleopParams

RATE = 50.0  # [Hz] the virtual gamepad's publication rate
STICKS = {"stride_x": "axis_stride_x", "stride_y": "axis_stride_y", "turn": "axis_turn"}
_STICK_SCALES = {"stride_x": "scale_stride_x", "stride_y": "scale_stride_y", "turn": "scale_turn"}
BUTTONS = {"enable": "enable_button", "walk": "walk_button", "stop": "stop_button"}
# (axes, buttons) of the Joy message the joy package publishes for each shipped profile's pad:
# game_controller_node: SDL_CONTROLLER_AXIS_MAX and SDL_CONTROLLER_BUTTON_MAX (SDL >= 2.0.14);
# joy_node: the kernel driver's axes plus two per hat, and its buttons (see config/*.yaml).
PAD_SIZES = {"game_controller": (6, 21), "xbox": (8, 11), "f710": (8, 11), "ps4": (8, 13)}
_TIME_EPS = 1e-9
_TOP_KEYS = {"description", "duration", "frames"}
_FRAME_KEYS = {"time", "sticks", "axes", "buttons", "note"}


class ScenarioError(ValueError):
    """A scenario that cannot be used; the message is ``file:line: reason``."""


@dataclass(frozen=True)
class Frame:
    time: float
    line: int
    sticks: Mapping[str, float]
    axes: Mapping[int, float]
    buttons: tuple[str | int, ...] | None  # None: keep the previous frame's buttons


@dataclass(frozen=True)
class Scenario:
    source: str
    description: str
    duration: float
    frames: tuple[Frame, ...]


@dataclass(frozen=True)
class JoySample:
    time: float
    axes: tuple[float, ...]
    buttons: tuple[int, ...]


def load_scenario(path: str | Path) -> Scenario:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read ({exc.strerror})") from None
    return parse_scenario(text, str(path))


def parse_scenario(text: str, source: str) -> Scenario:
    """Parse and check a scenario; any problem raises ScenarioError naming source and line."""
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else 1
        reason = getattr(exc, "problem", None) or str(exc)
        raise ScenarioError(f"{source}:{line}: not valid YAML: {reason}") from None
    if root is None:
        raise ScenarioError(f"{source}:1: empty scenario")
    parser = _Parser(source)
    top = parser.mapping(root, "the scenario", _TOP_KEYS)
    if "frames" not in top:
        parser.fail(root, "missing 'frames'")
    description = parser.string(top["description"]) if "description" in top else ""
    frames_node = top["frames"]
    if not isinstance(frames_node, yaml.SequenceNode) or not frames_node.value:
        parser.fail(frames_node, "'frames' must be a non-empty list of key frames")
    frames: list[Frame] = []
    for node in frames_node.value:
        frame = parser.frame(node)
        if frames and frame.time <= frames[-1].time:
            parser.fail(node, f"time {frame.time} is not after the previous {frames[-1].time}")
        frames.append(frame)
    duration = frames[-1].time
    if "duration" in top:
        duration = parser.number(top["duration"], "duration")
        if duration < frames[-1].time:
            parser.fail(top["duration"], f"duration {duration} ends before the last frame")
    return Scenario(source, description, duration, tuple(frames))


class _Parser:
    def __init__(self, source: str) -> None:
        self.source = source
        self._constructor = yaml.constructor.SafeConstructor()

    def fail(self, node: yaml.Node, reason: str) -> NoReturn:
        raise ScenarioError(f"{self.source}:{node.start_mark.line + 1}: {reason}")

    def mapping(self, node: yaml.Node, what: str, allowed: set[str]) -> dict[str, yaml.Node]:
        if not isinstance(node, yaml.MappingNode):
            self.fail(node, f"{what} must be a mapping")
        out: dict[str, yaml.Node] = {}
        for key, value in node.value:
            name = key.value if isinstance(key, yaml.ScalarNode) else None
            if name not in allowed:
                allowed_text = ", ".join(sorted(allowed))
                self.fail(key, f"unknown key {name!r} in {what} (allowed: {allowed_text})")
            if name in out:
                self.fail(key, f"duplicate key {name!r}")
            out[name] = value
        return out

    def scalar(self, node: yaml.Node) -> object:
        if not isinstance(node, yaml.ScalarNode):
            self.fail(node, "expected a single value")
        return self._constructor.construct_object(node)

    def number(self, node: yaml.Node, what: str, low: float = 0.0, high: float = math.inf) -> float:
        value = self.scalar(node)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(node, f"{what} must be a number (got {node.value!r})")
        value = float(value)
        if not math.isfinite(value) or not low <= value <= high:
            self.fail(node, f"{what} must be within [{low}, {high}] (got {value})")
        return value

    def string(self, node: yaml.Node) -> str:
        value = self.scalar(node)
        if not isinstance(value, str):
            self.fail(node, f"expected text (got {node.value!r})")
        return value

    def index(self, node: yaml.Node, what: str) -> int:
        value = self.scalar(node)
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            self.fail(node, f"{what} must be an index >= 0 (got {node.value!r})")
        return value

    def frame(self, node: yaml.Node) -> Frame:
        keys = self.mapping(node, "a frame", _FRAME_KEYS)
        if "time" not in keys:
            self.fail(node, "frame without 'time'")
        time = self.number(keys["time"], "time")
        sticks: dict[str, float] = {}
        if "sticks" in keys:
            for name, value in self.mapping(keys["sticks"], "sticks", set(STICKS)).items():
                sticks[name] = self.number(value, f"stick {name}", -1.0, 1.0)
        axes: dict[int, float] = {}
        if "axes" in keys:
            if not isinstance(keys["axes"], yaml.MappingNode):
                self.fail(keys["axes"], "axes must map Joy axis indices to values")
            for key, value in keys["axes"].value:
                index = self.index(key, "axis")
                if index in axes:
                    self.fail(key, f"duplicate axis {index}")
                axes[index] = self.number(value, f"axis {index}", -1.0, 1.0)
        buttons: tuple[str | int, ...] | None = None
        if "buttons" in keys:
            buttons = self.buttons(keys["buttons"])
        if "note" in keys:
            self.string(keys["note"])
        return Frame(time, node.start_mark.line + 1, sticks, axes, buttons)

    def buttons(self, node: yaml.Node) -> tuple[str | int, ...]:
        if not isinstance(node, yaml.SequenceNode):
            self.fail(node, "buttons must be a list (use [] for none held)")
        held: list[str | int] = []
        for item in node.value:
            value = self.scalar(item)
            if isinstance(value, str):
                if value not in BUTTONS:
                    self.fail(item, f"unknown button {value!r} (names: {', '.join(BUTTONS)})")
            else:
                value = self.index(item, "button")
            held.append(value)
        return tuple(held)


def render(scenario: Scenario, params: TeleopParams, rate: float = RATE) -> Iterator[JoySample]:
    """Joy arrays in ``params``' layout at ``rate`` from time 0 to the scenario's duration."""
    n_axes, n_buttons = _sizes(scenario, params)
    channels = _channels(scenario, params)
    button_frames = [(f.time, _button_indices(scenario, f, params)) for f in scenario.frames
                     if f.buttons is not None]
    for k in range(math.floor(scenario.duration * rate + _TIME_EPS) + 1):
        t = k / rate
        axes = [0.0] * n_axes
        for index, keys in channels.items():
            axes[index] = _interpolate(keys, t)
        buttons = [0] * n_buttons
        held = [b for time, b in button_frames if time <= t + _TIME_EPS]
        for index in held[-1] if held else ():
            buttons[index] = 1
        yield JoySample(t, tuple(axes), tuple(buttons))


def _sizes(scenario: Scenario, params: TeleopParams) -> tuple[int, int]:
    n_axes, n_buttons = PAD_SIZES.get(params.profile, (0, 0))
    for frame in scenario.frames:
        n_axes = max(n_axes, *(i + 1 for i in frame.axes), 0)
        n_buttons = max(n_buttons, *(i + 1 for i in frame.buttons or () if isinstance(i, int)), 0)
    return max(n_axes, params.axes_needed), max(n_buttons, params.buttons_needed)


def _channels(scenario: Scenario, params: TeleopParams) -> dict[int, list[tuple[float, float]]]:
    """Key points (time, raw axis value) per Joy axis index."""
    stick_axes = {getattr(params, attr): name for name, attr in STICKS.items()}
    channels: dict[int, list[tuple[float, float]]] = {}
    for frame in scenario.frames:
        for name, value in frame.sticks.items():
            index = getattr(params, STICKS[name])
            if index < 0:
                _fail(scenario, frame, f"profile {params.profile!r} maps no axis to {name}")
            channels.setdefault(index, []).append((frame.time, _stick_to_raw(name, value, params)))
        for index, value in frame.axes.items():
            if index in stick_axes:
                _fail(scenario, frame, f"axis {index} is stick {stick_axes[index]} in profile"
                      f" {params.profile!r}: set it under sticks")
            channels.setdefault(index, []).append((frame.time, value))
    return channels


def _stick_to_raw(name: str, value: float, params: TeleopParams) -> float:
    """The raw axis value that the teleop mapping turns into ``value * |scale|``."""
    if value == 0.0:
        return 0.0
    sign = math.copysign(1.0, value * getattr(params, _STICK_SCALES[name]))
    return sign * (params.deadzone + abs(value) * (1.0 - params.deadzone))


def _button_indices(scenario: Scenario, frame: Frame, params: TeleopParams) -> tuple[int, ...]:
    indices = []
    for button in frame.buttons or ():
        if isinstance(button, str):
            if button == "enable" and not params.require_enable_button:
                continue
            indices.append(getattr(params, BUTTONS[button]))
        else:
            indices.append(button)
    return tuple(indices)


def _interpolate(keys: list[tuple[float, float]], t: float) -> float:
    if t < keys[0][0] - _TIME_EPS:
        return 0.0
    for (t0, v0), (t1, v1) in itertools.pairwise(keys):
        if t < t1:
            return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    return keys[-1][1]


def _fail(scenario: Scenario, frame: Frame, reason: str) -> NoReturn:
    raise ScenarioError(f"{scenario.source}:{frame.line}: {reason}")
