"""Joy -> StepCommand: per-profile mapping, walking state machine, timeouts, bad input."""

import itertools
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from lipm_teleop.mapping import (
    KIND_CLAMPED,
    KIND_NON_FINITE,
    KIND_RESUMED,
    KIND_SHORT,
    KIND_TIMEOUT,
    STOP,
    StepCommand,
    Teleop,
    shape_axis,
)
from lipm_teleop.params import TeleopParams, load_params
from lipm_teleop.scenario import PAD_SIZES

pytestmark = pytest.mark.unit

PROFILES = ("game_controller", "xbox", "ps4", "f710")


class Pad:
    """A pad of one profile, driven by human gestures rather than indices."""

    def __init__(self, profile: str) -> None:
        self.params = load_params({"profile": profile})
        n_axes, n_buttons = PAD_SIZES[profile]
        self.axes = [0.0] * n_axes
        self.buttons = [0] * n_buttons
        self.teleop = Teleop(self.params)
        self.t = 0.0

    def hold(self, *names: str) -> None:
        self.buttons = [0] * len(self.buttons)
        for name in names:
            self.buttons[getattr(self.params, f"{name}_button")] = 1

    def stick(self, up: float = 0.0, left: float = 0.0, turn_right: float = 0.0) -> None:
        # joy_node and game_controller_node both report up and left as +1
        self.axes[self.params.axis_stride_x] = up
        self.axes[self.params.axis_stride_y] = left
        self.axes[self.params.axis_turn] = -turn_right

    def send(self, dt: float = 0.05) -> StepCommand:
        self.t += dt
        return self.teleop.on_joy(self.t, self.axes, self.buttons)

    def start_walking(self) -> StepCommand:
        self.hold("enable")
        self.send()
        self.hold("enable", "walk")
        return self.send()


@pytest.mark.parametrize("profile", PROFILES)
def test_stick_directions_on_every_profile(profile: str) -> None:
    pad = Pad(profile)
    assert pad.start_walking() == StepCommand(True, 0.0, 0.0, 0.0)  # stepping in place
    pad.stick(up=1.0)
    assert pad.send() == StepCommand(True, 0.25, 0.0, 0.0)
    pad.stick(up=-1.0, left=1.0)
    assert pad.send() == StepCommand(True, -0.25, 0.1, 0.0)
    pad.stick(turn_right=1.0)
    assert pad.send() == StepCommand(True, 0.0, 0.0, -0.34)
    pad.stick(turn_right=-0.5)
    cmd = pad.send()
    assert cmd.turn == pytest.approx(0.34 * (0.5 - 0.05) / 0.95)


@pytest.mark.parametrize("profile", PROFILES)
def test_triggers_and_dpad_do_not_move_the_robot(profile: str) -> None:
    pad = Pad(profile)
    pad.start_walking()
    p = pad.params
    mapped = {p.axis_stride_x, p.axis_stride_y, p.axis_turn}
    for value in (-1.0, 1.0):  # triggers fully pressed / d-pad pushed
        pad.axes = [0.0 if i in mapped else value for i in range(len(pad.axes))]
        assert pad.send() == StepCommand(True, 0.0, 0.0, 0.0)


def test_deadzone_is_continuous_at_its_edge() -> None:
    dz = 0.2
    assert shape_axis(dz, dz) == 0.0
    assert shape_axis(dz + 1e-9, dz) == pytest.approx(0.0, abs=1e-8)
    assert shape_axis(-(dz + 1e-9), dz) <= 0.0
    assert shape_axis(0.6, dz) == pytest.approx(0.5)
    assert shape_axis(-0.6, dz) == pytest.approx(-0.5)
    assert shape_axis(1.0, dz) == 1.0 and shape_axis(-1.0, dz) == -1.0
    values = [shape_axis(dz + k * 1e-4, dz) for k in range(100)]
    assert all(b >= a for a, b in itertools.pairwise(values))
    assert max(b - a for a, b in itertools.pairwise(values)) < 2e-4


def test_out_of_range_and_non_finite_axes() -> None:
    assert shape_axis(3.0, 0.05) == 1.0 and shape_axis(-7.0, 0.05) == -1.0
    assert shape_axis(math.nan, 0.05) == 0.0 and shape_axis(-math.inf, 0.05) == 0.0
    pad = Pad("xbox")
    pad.start_walking()
    pad.axes[1] = math.nan
    pad.axes[0] = math.inf
    pad.axes[3] = -5.0
    assert pad.send() == StepCommand(True, 0.0, 0.0, -0.34)
    c = pad.teleop.counters
    assert (c.non_finite_values, c.clamped_values) == (2, 1)
    kinds = {n.kind for n in pad.teleop.take_notices()}
    assert kinds == {KIND_NON_FINITE, KIND_CLAMPED}
    assert pad.teleop.take_notices() == []


def test_negative_scale_flips_an_inverted_axis() -> None:
    teleop = Teleop(TeleopParams.from_values({"scale_turn": -0.34}))
    teleop.on_joy(0.0, [0.0] * 6, [0] * 10 + [0])
    buttons = [0] * 11
    buttons[9] = buttons[0] = 1
    assert teleop.on_joy(0.1, [0, 0, 1.0, 0, 0, 0], buttons).turn == -0.34


def test_enable_release_stops_on_that_same_message() -> None:
    pad = Pad("game_controller")
    pad.start_walking()
    pad.stick(up=1.0)
    pad.hold("enable")
    assert pad.send().walk
    pad.hold()
    assert pad.send() == STOP
    pad.hold("enable")
    assert pad.send() == STOP, "re-pressing enable alone does not restart"
    pad.hold("enable", "walk")
    assert pad.send().walk


def test_walk_needs_enable_and_a_fresh_press() -> None:
    pad = Pad("ps4")
    pad.hold("walk")
    assert pad.send() == STOP
    pad.hold("walk", "enable")
    assert pad.send() == STOP, "walk held before enable is not a press"
    pad.hold("enable")
    pad.send()
    pad.hold("enable", "walk")
    assert pad.send().walk
    pad.hold("enable")
    assert pad.send().walk, "walking continues after the walk button is released"


def test_stop_button_stops_and_wins_over_walk() -> None:
    pad = Pad("f710")
    pad.start_walking()
    pad.hold("enable", "stop")
    assert pad.send() == STOP
    pad.hold("enable")
    assert pad.send() == STOP
    pad.hold("enable", "walk", "stop")
    assert pad.send() == STOP


def test_without_required_enable() -> None:
    teleop = Teleop(TeleopParams.from_values({"require_enable_button": False}))
    teleop.on_joy(0.0, [0.0] * 6, [0] * 11)
    assert teleop.on_joy(0.05, [0.0, 1.0, 0, 0, 0, 0], [1] + [0] * 10).stride_x == 0.25


def test_timer_repeats_while_alive_and_stops_once_on_timeout() -> None:
    pad = Pad("game_controller")
    teleop = pad.teleop
    assert teleop.on_timer(0.0) is None  # no Joy yet: nothing to publish
    pad.start_walking()
    pad.stick(up=1.0)
    cmd = pad.send()
    t_last = pad.t
    assert teleop.on_timer(t_last + 0.25) == cmd
    assert teleop.on_timer(t_last + 0.5) == cmd
    assert teleop.on_timer(t_last + 0.55) == STOP
    assert teleop.counters.timeouts == 1
    assert [n.kind for n in teleop.take_notices()] == [KIND_TIMEOUT]
    assert teleop.on_timer(t_last + 0.6) is None
    assert teleop.on_timer(t_last + 5.0) is None
    assert teleop.counters.timeouts == 1 and not teleop.input_alive
    pad.t = t_last + 6.0
    assert pad.send() == STOP, "input back with walk still held: no restart"
    assert [n.kind for n in teleop.take_notices()] == [KIND_RESUMED]
    assert teleop.input_alive
    pad.hold("enable")
    pad.send()
    pad.hold("enable", "walk")
    assert pad.send().walk


def test_no_joy_at_all_gives_one_stop_after_the_timeout() -> None:
    teleop = Teleop(load_params({}))
    assert teleop.on_timer(10.0) is None
    assert teleop.on_timer(10.5) is None
    assert teleop.on_timer(10.55) == STOP
    assert teleop.on_timer(10.6) is None
    assert teleop.counters.timeouts == 1
    assert "no Joy received" in teleop.take_notices()[0].text


@pytest.mark.parametrize("profile", PROFILES)
def test_short_message_is_neutral_and_warns_with_sizes(profile: str) -> None:
    pad = Pad(profile)
    pad.start_walking()
    cmd = pad.teleop.on_joy(pad.t + 0.05, [1.0, 1.0], [1, 1])
    assert cmd == STOP  # the enable button is missing, so released
    (notice,) = [n for n in pad.teleop.take_notices() if n.kind == KIND_SHORT]
    p = pad.params
    assert repr(profile) in notice.text
    assert f"{p.axes_needed} axes and {p.buttons_needed} buttons" in notice.text
    assert pad.teleop.counters.short_messages == 1


def test_short_axes_with_buttons_present_read_neutral() -> None:
    pad = Pad("xbox")
    pad.start_walking()
    assert pad.teleop.on_joy(pad.t + 0.05, [0.0, 1.0], pad.buttons) == StepCommand(
        True, 0.25, 0.0, 0.0
    )


def _fresh_walking_teleop() -> Teleop:
    teleop = Teleop(load_params({"profile": "xbox"}))
    buttons = [0] * 11
    buttons[4] = 1
    teleop.on_joy(0.0, [0.0] * 8, buttons)
    buttons[0] = 1
    teleop.on_joy(0.01, [0.0] * 8, buttons)
    return teleop


axis_values = st.floats(allow_nan=True, allow_infinity=True, width=32)


@given(
    axes=st.lists(axis_values, max_size=12),
    buttons=st.lists(st.integers(-(2**31), 2**31 - 1), max_size=16),
)
def test_any_joy_gives_a_finite_command_within_the_scales(axes, buttons) -> None:
    teleop = _fresh_walking_teleop()
    p = teleop.params
    for cmd in (teleop.on_joy(0.02, axes, buttons), teleop.on_timer(0.03)):
        assert cmd is not None
        assert all(math.isfinite(v) for v in (cmd.stride_x, cmd.stride_y, cmd.turn))
        assert abs(cmd.stride_x) <= abs(p.scale_stride_x)
        assert abs(cmd.stride_y) <= abs(p.scale_stride_y)
        assert abs(cmd.turn) <= abs(p.scale_turn)
        if not cmd.walk:
            assert cmd == STOP
