"""lipm_teleop through ROS: the real `teleop`, `virtual_gamepad` and `gamepad_bridge`
executables, driven by the test's own Joy publisher or by a scenario, recorded on
`step_command`. Joy messages are in the default game_controller profile's layout."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from pathlib import Path

import pytest
from lipm_msgs.msg import StepCommand
from sensor_msgs.msg import Joy

from lipm_teleop.sdl_joy import AXIS_MAX, BUTTON_MAX
from ros_harness import NodeProcess, NodeProcesses

pytestmark = pytest.mark.ros

LEFTX, LEFTY, RIGHTX = 0, 1, 2  # left stick left = +1, left stick up = +1, right stick left = +1
A, B, LEFTSHOULDER = 0, 1, 9  # walk, stop, enable
ENABLE = (LEFTSHOULDER,)
WALK = (LEFTSHOULDER, A)
SCALE_X, SCALE_Y, SCALE_TURN, DEADZONE = 0.25, 0.1, 0.34, 0.05  # the profile's values
JOY_HZ = 20.0
EPS = 1e-6


def joy(axes: dict[int, float] | None = None, buttons: Iterable[int] = (),
        n_axes: int = AXIS_MAX, n_buttons: int = BUTTON_MAX) -> Joy:
    """A game_controller_node-sized Joy with the given axes set and buttons held."""
    values = [0.0] * n_axes
    for index, value in (axes or {}).items():
        values[index] = value
    pressed = [0] * n_buttons
    for index in buttons:
        pressed[index] = 1
    return Joy(axes=values, buttons=pressed)


def shaped(value: float) -> float:
    """What teleop makes of a stick reading: the deadzone cut out and rescaled."""
    return math.copysign(max(abs(value) - DEADZONE, 0.0) / (1.0 - DEADZONE), value)


class Pad:
    """The test's gamepad: Joy on `joy` at JOY_HZ while the probe spins."""

    def __init__(self, ros) -> None:
        self.ros = ros
        self.pub = ros.publisher(Joy, "joy")
        self.last_sent = 0.0

    def send(self, msg: Joy) -> None:
        self.pub.publish(msg)
        self.last_sent = time.monotonic()

    def hold_until(self, msg: Joy, done: Callable[[], bool], timeout: float = 5.0) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if time.monotonic() - self.last_sent >= 1.0 / JOY_HZ:
                self.send(msg)
            if done():
                return True
            self.ros.poll()
        return done()

    def hold(self, msg: Joy, seconds: float) -> None:
        self.hold_until(msg, lambda: False, seconds)


def start_teleop(ros, nodes: NodeProcesses, *params: str):
    """Start `teleop` with ``name:=value`` parameters; the probe records its commands."""
    commands = ros.subscribe(StepCommand, "step_command")
    ros_args = tuple(arg for p in params for arg in ("-p", p))
    proc = nodes.start("lipm_teleop", "teleop", ros_args=ros_args)
    pad = Pad(ros)
    assert ros.wait_for_subscriber(pad.pub), proc.output()
    assert ros.wait_for_publisher("step_command"), proc.output()
    return proc, pad, commands


def start_walking(pad: Pad, commands, axes: dict[int, float] | None = None) -> None:
    """Enable alone first (teleop answers: the link works both ways), then press walk."""
    for _ in range(3):  # a stall of the loaded machine longer than joy_timeout needs a retry
        commands.clear()
        if pad.hold_until(joy(axes, ENABLE), lambda: len(commands) > 0) and pad.hold_until(
            joy(axes, WALK), lambda: len(commands) > 0 and commands.messages[-1].walk, 2.0
        ):
            return
    pytest.fail("teleop did not start walking")


def last(commands) -> StepCommand:
    return commands.messages[-1]


def wait_for_output(ros, proc: NodeProcess, text: str) -> bool:
    return ros.wait_for(lambda: text in proc.output(), timeout=5.0)


def test_step_command_at_rate_while_joy_is_alive(ros, nodes) -> None:
    rate = 10.0  # half the Joy rate: commands follow the timer, not each Joy message
    _, pad, commands = start_teleop(ros, nodes, f"rate:={rate}")
    start_walking(pad, commands)
    commands.clear()
    window = 1.5
    pad.hold(joy(None, WALK), window)
    expected = rate * window
    assert 0.5 * expected <= len(commands) <= 1.4 * expected, len(commands)
    assert all(c.walk for c in commands.messages)


def test_stick_positions_give_stride_and_turn(ros, nodes) -> None:
    _, pad, commands = start_teleop(ros, nodes)
    start_walking(pad, commands)
    cases = [  # axes -> (stride_x, stride_y, turn)
        ({LEFTY: 1.0}, (SCALE_X, 0.0, 0.0)),  # left stick up: forward
        ({LEFTY: -1.0}, (-SCALE_X, 0.0, 0.0)),  # down: backward
        ({LEFTX: 0.5}, (0.0, SCALE_Y * shaped(0.5), 0.0)),  # half left: step left
        ({RIGHTX: -1.0}, (0.0, 0.0, -SCALE_TURN)),  # right stick right: turn right
        ({LEFTY: 0.6, RIGHTX: 0.3}, (SCALE_X * shaped(0.6), 0.0, SCALE_TURN * shaped(0.3))),
        ({LEFTY: 0.04, RIGHTX: -0.04}, (0.0, 0.0, 0.0)),  # inside the deadzone
    ]
    for axes, (sx, sy, turn) in cases:

        def arrived(sx: float = sx, sy: float = sy, turn: float = turn) -> bool:
            c = last(commands)
            return (
                c.walk and abs(c.stride_x - sx) < 1e-5 and abs(c.stride_y - sy) < 1e-5
                and abs(c.turn - turn) < 1e-5
            )

        assert pad.hold_until(joy(axes, WALK), arrived), (axes, last(commands))


def test_enable_released_stops_with_one_joy_message(ros, nodes) -> None:
    # A long joy_timeout: only the release itself can stop the walk here.
    _, pad, commands = start_teleop(ros, nodes, "joy_timeout:=5.0")
    start_walking(pad, commands, {LEFTY: 1.0})
    pad.hold(joy({LEFTY: 1.0}, ENABLE), 0.2)  # walking with walk released, stick up
    assert last(commands).walk and last(commands).stride_x > 0
    commands.clear()
    pad.send(joy({LEFTY: 1.0}))  # one message: enable released, stick still up
    assert ros.wait_for(lambda: any(not c.walk for c in commands.messages), timeout=3.0)
    stop = next(c for c in commands.messages if not c.walk)
    assert (stop.stride_x, stop.stride_y, stop.turn) == (0.0, 0.0, 0.0)


def test_joy_silence_stops_after_joy_timeout(ros, nodes) -> None:
    joy_timeout, rate = 0.3, 20.0
    proc, pad, commands = start_teleop(ros, nodes, f"joy_timeout:={joy_timeout}", f"rate:={rate}")
    start_walking(pad, commands, {LEFTY: 1.0})
    pad.hold(joy({LEFTY: 1.0}, WALK), 0.3)
    timeouts_before = proc.output().count("Joy silent")
    silent_from = pad.last_sent
    commands.clear()
    assert ros.wait_for(lambda: any(not c.walk for c in commands.messages), timeout=3.0)
    k = next(i for i, c in enumerate(commands.messages) if not c.walk)
    delay = commands.arrivals[k] - silent_from
    assert delay >= joy_timeout  # never before the timeout (how long after: the machine's load)
    stop = commands.messages[k]
    assert (stop.stride_x, stop.stride_y, stop.turn) == (0.0, 0.0, 0.0)
    ros.spin_for(0.3)
    assert len(commands) == k + 1  # nothing more while Joy stays silent
    assert ros.wait_for(lambda: proc.output().count("Joy silent") == timeouts_before + 1)
    # Joy again, walk still held: no fresh press, so no walking; then a fresh press walks.
    commands.clear()
    pad.hold(joy({LEFTY: 1.0}, WALK), 0.3)
    assert commands.messages and not any(c.walk for c in commands.messages)
    assert wait_for_output(ros, proc, "Joy input resumed")
    start_walking(pad, commands, {LEFTY: 1.0})
    assert proc.popen.poll() is None, proc.output()


def test_short_nan_and_out_of_range_joy_give_finite_neutral_commands(ros, nodes) -> None:
    proc, pad, commands = start_teleop(ros, nodes)
    start_walking(pad, commands, {LEFTY: 1.0})
    assert pad.hold_until(joy({LEFTY: 1.0}, WALK), lambda: last(commands).stride_x > 0)
    steps = [  # (Joy, the command it must give: walk, stride_x)
        (joy({LEFTY: math.nan, LEFTX: math.inf, RIGHTX: -math.inf}, WALK), (True, 0.0)),
        (joy({LEFTY: 5.0}, WALK), (True, SCALE_X)),  # clamped to full deflection
        (joy({LEFTX: 0.0}, WALK, n_axes=1), (True, 0.0)),  # stride_x's axis missing
        (joy(n_axes=0, n_buttons=0), (False, 0.0)),  # enable missing: released
    ]
    for msg, (walk, stride_x) in steps:

        def arrived(walk: bool = walk, stride_x: float = stride_x) -> bool:
            c = last(commands)
            return c.walk == walk and abs(c.stride_x - stride_x) < EPS

        assert pad.hold_until(msg, arrived), (msg, last(commands))
        c = last(commands)
        assert c.stride_y == 0.0 and c.turn == 0.0
    for c in commands.messages:
        assert all(map(math.isfinite, (c.stride_x, c.stride_y, c.turn)))
        assert abs(c.stride_x) <= SCALE_X + EPS
    for warning in ("non-finite axis value", "outside [-1, 1]: clamped",
                    "profile 'game_controller' expects at least 3 axes and 10 buttons"):
        assert wait_for_output(ros, proc, warning), proc.output()
    assert "WARN" in proc.output()


def assert_follows_scenario(commands: list[StepCommand]) -> None:
    """Forward first, then a right (negative) turn, then backward strides, then a stop."""
    walking = [c for c in commands if c.walk]
    assert walking, "never walked"
    assert not commands[-1].walk, "did not stop"
    for c in walking:
        assert all(map(math.isfinite, (c.stride_x, c.stride_y, c.turn)))
        assert -SCALE_X - EPS <= c.stride_x <= SCALE_X + EPS
        assert -SCALE_TURN - EPS <= c.turn <= 0.0  # turning right only
    moving = [c for c in walking if abs(c.stride_x) > EPS or abs(c.turn) > EPS]
    assert moving[0].stride_x > 0 and moving[0].turn == 0.0  # forward first
    assert moving[-1].stride_x < 0 and moving[-1].turn == 0.0  # backward at the end
    turning = [i for i, c in enumerate(walking) if c.turn < -EPS]
    forward = [i for i, c in enumerate(walking) if c.stride_x > EPS]
    backward = [i for i, c in enumerate(walking) if c.stride_x < -EPS]
    assert turning, "never turned"
    assert forward[0] < turning[0] and turning[-1] < backward[0]


def play(ros, nodes: NodeProcesses, scenario: str, duration: float) -> list[StepCommand]:
    """`virtual_gamepad` playing ``scenario`` into `teleop`; the StepCommands recorded."""
    teleop, _, commands = start_teleop(ros, nodes)
    scenario_arg = ("-p", f"scenario:={scenario}")
    gamepad = nodes.start("lipm_teleop", "virtual_gamepad", ros_args=scenario_arg)
    assert ros.wait_for(lambda: gamepad.popen.poll() is not None, timeout=duration + 20.0)
    assert gamepad.popen.returncode == 0, gamepad.output()
    ros.spin_for(0.2)  # the last commands still in flight
    assert "Traceback" not in teleop.output() + gamepad.output()
    return list(commands.messages)


SHORT_SCENARIO = """\
description: forward, a right turn, backward, stop (3 s)
duration: 3.0
frames:
  - time: 0.0
    buttons: [enable]
  - time: 0.3
    buttons: [enable, walk]
  - time: 0.5
    buttons: [enable]
    sticks: {stride_x: 1.0}
  - time: 1.0
    sticks: {stride_x: 1.0, turn: 0.0}
  - time: 1.2
    sticks: {stride_x: 0.5, turn: -1.0}
  - time: 1.8
    sticks: {stride_x: 0.0, turn: 0.0}
  - time: 2.0
    sticks: {stride_x: -1.0}
  - time: 2.6
    buttons: [enable, stop]
  - time: 2.8
    buttons: [enable]
"""


def test_virtual_gamepad_scenario_drives_teleop(ros, nodes, tmp_path: Path) -> None:
    path = tmp_path / "short.yaml"
    path.write_text(SHORT_SCENARIO)
    assert_follows_scenario(play(ros, nodes, str(path), 3.0))


def test_malformed_scenario_is_refused_naming_the_line(nodes, tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text("duration: 2.0\nframes:\n  - time: 0.0\n    buttons: [enable]\n"
                    "  - time: soon\n")
    proc = nodes.start("lipm_teleop", "virtual_gamepad", ros_args=("-p", f"scenario:={path}"))
    code = proc.wait(timeout=30.0)
    out = proc.output()
    assert code not in (None, 0), out
    assert f"{path}:5: time must be a number" in out, out
    assert "Traceback" not in out, out


def test_gamepad_bridge_without_a_device_waits_and_publishes_nothing(ros, nodes) -> None:
    received = ros.subscribe(Joy, "joy")
    proc = nodes.start("lipm_teleop", "gamepad_bridge")
    assert ros.wait_for_node("gamepad_bridge"), proc.output()
    assert wait_for_output(ros, proc, "waiting for a game controller at device_id 0")
    ros.spin_for(0.5)
    assert len(received) == 0
    assert proc.popen.poll() is None, proc.output()
    assert proc.output().count("waiting for a game controller") == 1
