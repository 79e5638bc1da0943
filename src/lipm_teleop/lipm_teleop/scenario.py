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
      - time: 3.0                        # a frame may also carry one event, sent at its time:
        plan:                            # a footstep plan in odom, next foothold first; sides
          - {side: left, x: 0.2, y: 0.085, yaw: 0.0}    # alternate, yaw [rad] defaults to 0
          - {side: right, x: 0.2, y: -0.085, duration: 1.0}  # [s] step period, 0 = the walk's
      - time: 9.0
        goal: {x: 1.0, y: 0.0, yaw: 0.0, frame: base_link}   # a WalkTo goal (frame odom or
                                         # base_link; position_tolerance [m], yaw_tolerance
                                         # [rad] optional, 0 = the server's defaults)
      - time: 12.0
        cancel: true                     # cancel the goal in progress

Each stick and raw axis is its own channel: neutral (0) until its first key frame, linear
between its key frames, held after its last. A logical stick value is the fraction of the
profile's scale that the teleop mapping will output (1.0 = +scale): the renderer puts it on the
profile's axis, flips it when the profile's scale is negative and undoes the profile's deadzone
rescaling, so the pad's Joy message carries what a human would have done with that pad.

Events are not Joy: they go to the walk generator's ``footstep_plan`` topic and ``walk_to``
action, so that one scenario file scripts a whole demo, gamepad and planner alike. They are
checked here as far as the file alone allows (sides alternate, a cancel follows a goal); whether
a plan can be walked depends on where the robot stands when it arrives, which only the walk
generator knows.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import NoReturn

import yaml

from lipm_common.sides import Side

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
_EVENT_KEYS = ("plan", "goal", "cancel")
_FRAME_KEYS = {"time", "sticks", "axes", "buttons", "note", *_EVENT_KEYS}
_FOOTHOLD_KEYS = {"side", "x", "y", "yaw", "duration"}
_GOAL_KEYS = {"x", "y", "yaw", "frame", "position_tolerance", "yaw_tolerance"}
SIDE_NAMES = {side.label: side for side in Side}
GOAL_FRAMES = ("odom", "base_link")
"""The frames a goal may be given in: the walk's fixed frame, or the robot's walking frame (as
lipm_msgs/action/WalkTo defines them)."""
_MAX_YAW = 2.0 * math.pi  # [rad] a larger value is most likely in degrees


class ScenarioError(ValueError):
    """A scenario that cannot be used; the message is ``file:line: reason``."""


@dataclass(frozen=True)
class Foothold:
    """One foothold of a plan event, in odom: the foot that lands, ankle x, y [m], yaw [rad], the
    step period ending with its touch-down [s] (0: the walk's; the walk generator checks it)."""

    side: Side
    x: float
    y: float
    yaw: float
    duration: float = 0.0


@dataclass(frozen=True)
class Plan:
    """Publish these footholds (next first) as one lipm_msgs/FootstepPlan."""

    footholds: tuple[Foothold, ...]


@dataclass(frozen=True)
class Goal:
    """Send a lipm_msgs/action/WalkTo goal; tolerances of 0 leave the server's defaults."""

    x: float
    y: float
    yaw: float
    frame: str
    position_tolerance: float = 0.0
    yaw_tolerance: float = 0.0


@dataclass(frozen=True)
class Cancel:
    """Cancel the goal in progress."""


Event = Plan | Goal | Cancel


@dataclass(frozen=True)
class Frame:
    time: float
    line: int
    sticks: Mapping[str, float]
    axes: Mapping[int, float]
    buttons: tuple[str | int, ...] | None  # None: keep the previous frame's buttons
    event: Event | None = None


@dataclass(frozen=True)
class Scenario:
    source: str
    description: str
    duration: float
    frames: tuple[Frame, ...]

    @property
    def events(self) -> tuple[Frame, ...]:
        """The frames that carry an event, in time order."""
        return tuple(f for f in self.frames if f.event is not None)

    def has(self, kind: type[Plan] | type[Goal] | type[Cancel]) -> bool:
        """Whether some frame carries an event of this kind (what the player must connect)."""
        return any(isinstance(f.event, kind) for f in self.frames)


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
        if isinstance(frame.event, Cancel) and not any(isinstance(f.event, Goal) for f in frames):
            parser.fail(node, "cancel before any goal: there is nothing to cancel")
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
        return Frame(time, node.start_mark.line + 1, sticks, axes, buttons, self.event(keys))

    def event(self, keys: dict[str, yaml.Node]) -> Event | None:
        given = [k for k in _EVENT_KEYS if k in keys]
        if len(given) > 1:
            self.fail(keys[given[1]], f"a frame carries one event, not {' and '.join(given)}")
        if not given:
            return None
        node = keys[given[0]]
        if given[0] == "plan":
            return self.plan(node)
        if given[0] == "goal":
            return self.goal(node)
        if self.scalar(node) is not True:
            self.fail(node, f"cancel must be true (got {node.value!r}; leave it out otherwise)")
        return Cancel()

    def plan(self, node: yaml.Node) -> Plan:
        if not isinstance(node, yaml.SequenceNode) or not node.value:
            self.fail(node, "plan must be a non-empty list of footholds {side, x, y, yaw}")
        footholds: list[Foothold] = []
        for item in node.value:
            keys = self.mapping(item, "a foothold", _FOOTHOLD_KEYS)
            self.require(item, keys, ("side", "x", "y"), "foothold")
            label = self.choice(keys["side"], tuple(SIDE_NAMES), "side")
            side = SIDE_NAMES[label]
            if footholds and side is footholds[-1].side:
                self.fail(item, f"the {label} foot twice in a row: sides alternate")
            duration = (self.number(keys["duration"], "duration [s]") if "duration" in keys
                        else 0.0)
            footholds.append(Foothold(side, *self.pose(keys), duration))
        return Plan(tuple(footholds))

    def goal(self, node: yaml.Node) -> Goal:
        keys = self.mapping(node, "a goal", _GOAL_KEYS)
        self.require(node, keys, ("x", "y", "frame"), "goal")
        frame = self.choice(keys["frame"], GOAL_FRAMES, "frame")
        tolerances = {
            name: self.number(keys[name], name, 0.0, high)
            for name, high in (("position_tolerance", math.inf), ("yaw_tolerance", math.pi))
            if name in keys
        }
        return Goal(*self.pose(keys), frame, **tolerances)

    def require(
        self, node: yaml.Node, keys: dict[str, yaml.Node], names: tuple[str, ...], what: str
    ) -> None:
        for name in names:
            if name not in keys:
                self.fail(node, f"{what} without '{name}'")

    def choice(self, node: yaml.Node, choices: tuple[str, ...], what: str) -> str:
        value = self.string(node)
        if value not in choices:
            self.fail(node, f"{what} must be {' or '.join(choices)} (got {value!r})")
        return value

    def pose(self, keys: dict[str, yaml.Node]) -> tuple[float, float, float]:
        """x, y [m] and yaw [rad] (0 when left out) of a foothold or a goal."""
        x, y = (self.number(keys[name], name, -math.inf) for name in ("x", "y"))
        yaw = self.number(keys["yaw"], "yaw [rad]", -_MAX_YAW, _MAX_YAW) if "yaw" in keys else 0.0
        return x, y, yaw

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
