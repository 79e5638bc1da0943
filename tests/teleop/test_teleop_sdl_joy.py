"""SDL2 game-controller events -> Joy arrays, as joy's game_controller_node does it."""

import numpy as np
import pytest

from lipm_teleop.sdl_joy import (
    AXIS_MAX,
    BUTTON_MAX,
    AxisMotion,
    ButtonDown,
    ButtonUp,
    DeviceAdded,
    DeviceRemoved,
    GameControllerJoy,
)

pytestmark = pytest.mark.unit

LEFTX, LEFTY, RIGHTX, TRIGGERLEFT = 0, 1, 2, 4


def opened(**kwargs) -> GameControllerJoy:
    conv = GameControllerJoy(0.0, **kwargs)
    conv.step(0.0, DeviceAdded((0,) * AXIS_MAX))
    return conv


def test_axis_scaling_signs_and_deadzone() -> None:
    conv = GameControllerJoy(0.0, deadzone=0.05)
    assert conv.axis_to_ros(0) == 0.0
    assert conv.axis_to_ros(-32768) == conv.axis_to_ros(-32767) == pytest.approx(1.0, abs=1e-6)
    assert conv.axis_to_ros(32767) == pytest.approx(-1.0, abs=1e-6)  # SDL down/right -> -1
    dz = 32767 * 0.05
    assert conv.axis_to_ros(int(dz)) == 0.0
    assert conv.axis_to_ros(-int(dz)) == 0.0
    assert abs(conv.axis_to_ros(int(dz) + 2)) < 1e-4  # continuous at the edge
    half = conv.axis_to_ros(round(dz + 0.5 * (32767 - dz)))
    assert half == pytest.approx(-0.5, abs=1e-4)
    assert half == float(np.float32(half))  # float32 like the message field


def test_triggers_read_zero_released_and_minus_one_pressed() -> None:
    conv = opened()
    assert conv.step(0.001, AxisMotion(TRIGGERLEFT, 0)) is None  # no change, no publish
    out = conv.step(0.002, AxisMotion(TRIGGERLEFT, 32767))
    assert out is not None and out.axes[TRIGGERLEFT] == pytest.approx(-1.0, abs=1e-6)


def test_layout_sizes_and_buttons() -> None:
    conv = opened()
    out = conv.step(0.01, ButtonDown(9))
    assert out is not None
    assert len(out.axes) == AXIS_MAX and len(out.buttons) == BUTTON_MAX
    assert out.buttons[9] == 1
    out = conv.step(0.02, ButtonUp(9))
    assert out is not None and out.buttons[9] == 0
    assert conv.step(0.03, ButtonDown(BUTTON_MAX)) is None  # ignored, as the C++ warns


def test_sticky_buttons_toggle_on_press_only() -> None:
    conv = opened(sticky_buttons=True)
    assert conv.step(0.01, ButtonDown(0)).buttons[0] == 1
    assert conv.step(0.02, ButtonUp(0)) is None
    assert conv.step(0.03, ButtonDown(0)).buttons[0] == 0


def test_axis_change_publishes_through_coalescing() -> None:
    conv = opened()
    assert conv.wait_timeout_ms() == 50
    out = conv.step(0.010, AxisMotion(LEFTY, -32767))  # stick up
    assert out is not None and out.axes[LEFTY] == pytest.approx(1.0, abs=1e-6)
    no_coalesce = opened(coalesce_interval_ms=0)
    assert no_coalesce.step(0.010, AxisMotion(LEFTX, -32767)).axes[LEFTX] > 0.99  # left = +1


def test_autorepeat_at_rate_even_while_unchanging_events_arrive() -> None:
    conv = opened(autorepeat_rate=20.0)
    assert conv.step(0.030, None) is None
    assert conv.step(0.050, None) is not None
    assert conv.step(0.060, AxisMotion(RIGHTX, 100)) is None  # inside the deadzone: no change
    assert conv.step(0.099, AxisMotion(RIGHTX, 120)) is None
    assert conv.step(0.100, AxisMotion(RIGHTX, 90)) is not None  # repeat not starved


def test_no_autorepeat_and_no_publishing_without_a_controller() -> None:
    quiet = opened(autorepeat_rate=0.0)
    assert quiet.wait_timeout_ms() == 200
    assert all(quiet.step(t, None) is None for t in (0.2, 1.0, 5.0))
    conv = GameControllerJoy(0.0)
    assert conv.step(1.0, ButtonDown(0)) is None and not conv.connected
    conv.step(1.1, DeviceAdded((0, -32767, 0, 0, 0, 0)))
    out = conv.step(1.2, None)
    assert out is not None and out.buttons[0] == 1 and out.axes[LEFTY] > 0.99
    conv.step(1.3, DeviceRemoved())
    assert conv.step(2.0, None) is None


@pytest.mark.parametrize(
    "kwargs",
    [{"deadzone": -0.1}, {"deadzone": 1.1}, {"autorepeat_rate": -1.0},
     {"autorepeat_rate": 1001.0}, {"coalesce_interval_ms": -1}],
)
def test_invalid_settings_are_refused(kwargs) -> None:
    with pytest.raises(ValueError):
        GameControllerJoy(0.0, **kwargs)
