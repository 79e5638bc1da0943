"""pygame-ce game-controller events -> sdl_joy events -> Joy arrays, as game_controller_node.

No input device exists on the test machines: the events are synthetic pygame events, SDL's
controller API is a fake, and the real headless SDL queue is checked with posted events."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import pygame
import pytest

from lipm_teleop.mapping import Teleop
from lipm_teleop.params import load_params
from lipm_teleop.pygame_events import BridgeParams, ControllerEvents, PygameSdl
from lipm_teleop.sdl_joy import (
    AXIS_MAX,
    AxisMotion,
    ButtonDown,
    ButtonUp,
    DeviceAdded,
    DeviceRemoved,
    GameControllerJoy,
)

pytestmark = pytest.mark.unit

LEFTX, LEFTY, RIGHTX = 0, 1, 2
A, LEFTSHOULDER = 0, 9
UP, RIGHT = -32768, 32767  # raw SDL stick values: up and left are negative


@dataclass
class FakeController:
    instance_id: int
    name: str
    raw_axes: tuple[int, ...] = (0,) * AXIS_MAX
    closed: bool = False

    def axes(self) -> tuple[int, ...]:
        return self.raw_axes

    def close(self) -> None:
        self.closed = True


@dataclass
class FakeSdl:
    """Game controllers by device index; ``None``: a joystick SDL has no mapping for."""

    devices: dict[int, FakeController | None]
    opened: list[int] = field(default_factory=list)

    def is_controller(self, device_index: int) -> bool:
        return self.devices.get(device_index) is not None

    def open(self, device_index: int) -> FakeController:
        pad = self.devices.get(device_index)
        if pad is None:
            raise pygame.error("Could not open gamecontroller")
        self.opened.append(device_index)
        return pad


@dataclass
class Log:
    lines: list[tuple[str, str]] = field(default_factory=list)

    def info(self, message: str) -> None:
        self.lines.append(("info", message))

    def warning(self, message: str) -> None:
        self.lines.append(("warning", message))

    def count(self, level: str, text: str) -> int:
        return sum(1 for lv, line in self.lines if lv == level and text in line)


def added(device_index: int) -> pygame.event.Event:
    return pygame.event.Event(pygame.CONTROLLERDEVICEADDED, device_index=device_index)


def removed(instance_id: int) -> pygame.event.Event:
    return pygame.event.Event(pygame.CONTROLLERDEVICEREMOVED, instance_id=instance_id)


def axis(instance_id: int, index: int, value: int) -> pygame.event.Event:
    return pygame.event.Event(
        pygame.CONTROLLERAXISMOTION, instance_id=instance_id, axis=index, value=value
    )


def button(instance_id: int, index: int, down: bool = True) -> pygame.event.Event:
    kind = pygame.CONTROLLERBUTTONDOWN if down else pygame.CONTROLLERBUTTONUP
    return pygame.event.Event(kind, instance_id=instance_id, button=index)


def test_only_the_controller_at_device_id_is_opened_and_read() -> None:
    pad = FakeController(instance_id=7, name="Pad B", raw_axes=(0, UP, 0, 0, 0, 0))
    sdl = FakeSdl({0: FakeController(3, "Pad A"), 1: pad})
    log = Log()
    events = ControllerEvents(sdl, device_id=1, log=log)
    assert log.count("info", "waiting for a game controller at device_id 1") == 1
    assert events.convert(added(0)) is None and sdl.opened == []
    assert events.convert(axis(3, LEFTX, UP)) is None  # not opened: nothing is ours
    assert events.convert(added(1)) == DeviceAdded((0, UP, 0, 0, 0, 0))
    assert events.open_controller is pad and log.count("info", "Pad B") == 1
    assert events.convert(added(1)) is None and sdl.opened == [1]  # opened once
    assert events.convert(axis(3, LEFTX, UP)) is None  # the other pad's instance
    assert events.convert(axis(7, RIGHTX, RIGHT)) == AxisMotion(RIGHTX, RIGHT)
    assert events.convert(button(7, A)) == ButtonDown(A)
    assert events.convert(button(7, A, down=False)) == ButtonUp(A)
    assert events.convert(button(3, A)) is None


def test_removal_of_our_instance_closes_it_and_waits_again() -> None:
    pad = FakeController(instance_id=4, name="Pad")
    log = Log()
    events = ControllerEvents(FakeSdl({0: pad}), device_id=0, log=log)
    events.convert(added(0))
    assert events.convert(removed(5)) is None and not pad.closed
    assert events.convert(removed(4)) == DeviceRemoved()
    assert pad.closed and events.open_controller is None
    assert log.count("info", "removed") == 1 and log.count("info", "waiting") == 2
    assert events.convert(axis(4, LEFTY, UP)) is None
    assert events.convert(added(0)) == DeviceAdded((0,) * AXIS_MAX)  # plugged in again


def test_unopenable_and_unmapped_devices_warn_and_are_ignored() -> None:
    log = Log()
    events = ControllerEvents(FakeSdl({0: None}), device_id=0, log=log)
    assert events.convert(added(0)) is None and events.open_controller is None
    assert log.count("warning", "unable to open game controller 0") == 1
    joystick = pygame.event.Event(pygame.JOYDEVICEADDED, device_index=0, guid="0")
    assert events.convert(joystick) is None
    assert log.count("warning", "not a game controller") == 1


def test_other_events_and_timeouts_are_no_events() -> None:
    events = ControllerEvents(FakeSdl({}), device_id=0, log=Log())
    assert events.convert(pygame.event.Event(pygame.NOEVENT)) is None
    assert events.convert(pygame.event.Event(pygame.JOYAXISMOTION, instance_id=0)) is None


def test_pad_to_joy_to_step_command_in_the_game_controller_profile() -> None:
    """Left stick up = +stride_x, right stick right = negative turn, through the bridge."""
    pad = FakeController(instance_id=0, name="Pad", raw_axes=(0, UP, 0, 0, 0, 0))
    events = ControllerEvents(FakeSdl({0: pad}), device_id=0, log=Log())
    joy = GameControllerJoy(0.0, coalesce_interval_ms=0)
    teleop = Teleop(load_params({"profile": "game_controller"}))
    script = [added(0), button(0, LEFTSHOULDER), button(0, A), axis(0, RIGHTX, RIGHT)]
    published = []
    for k, event in enumerate(script):
        arrays = joy.step(0.01 * (k + 1), events.convert(event))
        if arrays is not None:
            published.append(arrays)
            command = teleop.on_joy(0.01 * (k + 1), arrays.axes, arrays.buttons)
    assert len(published) == 3  # the device add itself publishes nothing
    last = published[-1]
    assert last.axes[LEFTY] == pytest.approx(1.0) and last.axes[RIGHTX] == pytest.approx(-1.0)
    assert last.buttons[LEFTSHOULDER] == 1 and last.buttons[A] == 1
    assert command.walk and command.stride_x == pytest.approx(0.25)
    assert command.turn == pytest.approx(-0.34)


def test_out_of_range_parameters_are_refused() -> None:
    for bad in ({"deadzone": 1.5}, {"autorepeat_rate": 1001.0}, {"coalesce_interval_ms": -1},
                {"device_id": -1}):
        with pytest.raises(ValueError, match="must be"):
            BridgeParams.from_values(bad)


@pytest.fixture
def sdl(monkeypatch: pytest.MonkeyPatch) -> Iterator[PygameSdl]:
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")  # restored after the test
    real = PygameSdl()
    yield real
    real.quit()


def test_real_sdl_starts_headless_and_delivers_controller_events(sdl: PygameSdl) -> None:
    assert pygame.display.get_driver() == "dummy"
    assert sdl.wait(20).type == pygame.NOEVENT  # times out with no device
    assert not sdl.is_controller(0)
    with pytest.raises(pygame.error):
        sdl.open(0)
    pygame.event.post(axis(2, LEFTY, UP))
    events = ControllerEvents(FakeSdl({0: FakeController(2, "Pad")}), device_id=0, log=Log())
    events.convert(added(0))
    assert events.convert(sdl.wait(1000)) == AxisMotion(LEFTY, UP)
