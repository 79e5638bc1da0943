"""SDL2 game-controller events to sensor_msgs/Joy arrays, as the joy package's
game_controller_node does it (ros-drivers/joystick_drivers, joy/src/game_controller.cpp).

Pure: the gamepad bridge feeds it SDL events as values (no pygame/SDL import here).

- Layout: SDL_CONTROLLER_AXIS_MAX (6) axes and SDL_CONTROLLER_BUTTON_MAX (21 with SDL >= 2.0.14)
  buttons, indexed by SDL's game-controller enums (see config/game_controller.yaml).
- Axes: raw -32768..32767; -32768 counts as -32767; a raw deadzone of ``32767 * deadzone`` is cut
  out and the rest rescaled by ``-1 / (1 - deadzone) / 32767`` (a float32), so up/left read +1,
  the output is continuous at the deadzone edge, and triggers (raw 0..32767) read 0 released and
  -1 fully pressed. Results are float32 values like the message's.
- Publishing: on a button or axis value change (while an axis change is pending the SDL wait is
  at most ``coalesce_interval_ms``), and every ``1 / autorepeat_rate`` without one; nothing
  while no controller is open.

One difference, deliberately: joy 3.3.0 as released for Jazzy checks autorepeat only when the SDL
wait timed out, so a stream of events that change nothing (stick noise inside the deadzone)
starves it (ros-drivers/joystick_drivers#304, #312). This follows the upstream source at
commit 88e6bc59, which checks whenever the event did not publish, as joy_node does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

AXIS_MAX = 6
BUTTON_MAX = 21
FRAME_ID = "joy"


@dataclass(frozen=True)
class AxisMotion:
    axis: int
    value: int  # raw SDL value, -32768..32767


@dataclass(frozen=True)
class ButtonDown:
    button: int


@dataclass(frozen=True)
class ButtonUp:
    button: int


@dataclass(frozen=True)
class DeviceAdded:
    axes: tuple[int, ...]  # raw state of every axis when the controller was opened


@dataclass(frozen=True)
class DeviceRemoved:
    pass


Event = AxisMotion | ButtonDown | ButtonUp | DeviceAdded | DeviceRemoved


@dataclass(frozen=True)
class JoyArrays:
    axes: tuple[float, ...]
    buttons: tuple[int, ...]


class GameControllerJoy:
    """game_controller_node's state and publish decisions; times are seconds (monotonic)."""

    def __init__(
        self,
        now: float,
        deadzone: float = 0.05,
        autorepeat_rate: float = 20.0,
        sticky_buttons: bool = False,
        coalesce_interval_ms: int = 1,
        button_count: int = BUTTON_MAX,
    ) -> None:
        if not 0.0 <= deadzone <= 1.0:
            raise ValueError("Deadzone must be between 0.0 and 1.0")
        if not 0.0 <= autorepeat_rate <= 1000.0:
            raise ValueError("Autorepeat rate must be between 0.0 and 1000.0")
        if coalesce_interval_ms < 0:
            raise ValueError("coalesce_interval_ms must be positive")
        self._unscaled_deadzone = 32767.0 * deadzone
        # deadzone 1.0 cuts out everything; the C++ would compute 0 * -inf = NaN, here it is 0
        self._scale = float(np.float32(-1.0 / (1.0 - deadzone) / 32767.0)) if deadzone < 1 else 0.0
        self._autorepeat = autorepeat_rate > 0.0
        # with no autorepeat the node still wakes every 200 ms (to notice shutdown)
        self._interval_ms = int(1000.0 / autorepeat_rate) if self._autorepeat else 200
        self._sticky = sticky_buttons
        self._coalesce_ns = coalesce_interval_ms * 1_000_000
        self._coalesce_ms = coalesce_interval_ms
        self._axes = [0.0] * AXIS_MAX
        self._buttons = [0] * button_count
        self._connected = False
        self._publish_soon = False
        self._publish_soon_ns = _ns(now)
        self._last_publish_ns = _ns(now)

    @property
    def connected(self) -> bool:
        return self._connected

    def wait_timeout_ms(self) -> int:
        """How long to wait for the next SDL event before calling ``step(now, None)``."""
        if self._publish_soon:
            return min(self._interval_ms, self._coalesce_ms)
        return self._interval_ms

    def axis_to_ros(self, raw: int) -> float:
        """One raw SDL axis value as game_controller_node reports it."""
        value = float(max(int(raw), -32767))
        if value > self._unscaled_deadzone:
            value -= self._unscaled_deadzone
        elif value < -self._unscaled_deadzone:
            value += self._unscaled_deadzone
        else:
            value = 0.0
        return float(np.float32(value * self._scale))

    def step(self, now: float, event: Event | None) -> JoyArrays | None:
        """One turn of the node's event loop: handle ``event`` (None: the wait timed out) and
        return the Joy arrays to publish now, if any."""
        now_ns = _ns(now)
        publish = False
        match event:
            case AxisMotion(axis, value):
                publish = self._axis(now_ns, axis, value)
            case ButtonDown(button) if 0 <= button < len(self._buttons):
                self._buttons[button] = 1 - self._buttons[button] if self._sticky else 1
                publish = True
            case ButtonUp(button) if 0 <= button < len(self._buttons):
                if not self._sticky:
                    self._buttons[button] = 0
                    publish = True
            case DeviceAdded(axes):
                self._connected = True
                for i, raw in enumerate(axes[:AXIS_MAX]):
                    self._axes[i] = self.axis_to_ros(raw)
            case DeviceRemoved():
                self._connected = False
        since_ms = (now_ns - self._last_publish_ns) // 1_000_000
        repeat_due = self._autorepeat and since_ms >= self._interval_ms
        if not publish and (repeat_due or self._publish_soon):
            self._last_publish_ns = now_ns
            self._publish_soon = False
            publish = True
        if publish and self._connected:
            return JoyArrays(tuple(self._axes), tuple(self._buttons))
        return None

    def _axis(self, now_ns: int, axis: int, raw: int) -> bool:
        if not 0 <= axis < AXIS_MAX:
            return False
        last = self._axes[axis]
        self._axes[axis] = self.axis_to_ros(raw)
        if last == self._axes[axis]:
            return False
        if self._coalesce_ns > 0 and not self._publish_soon:
            self._publish_soon = True
            self._publish_soon_ns = now_ns
            return False
        if now_ns - self._publish_soon_ns >= self._coalesce_ns:
            self._publish_soon = False
            return True
        return False


def _ns(seconds: float) -> int:
    return round(seconds * 1e9)
