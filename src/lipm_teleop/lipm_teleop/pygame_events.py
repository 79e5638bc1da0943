"""The gamepad bridge's SDL side: pygame-ce game-controller events to ``sdl_joy`` events.

``ControllerEvents`` decides, as joy's game_controller_node does (joy/src/game_controller.cpp),
which controller is read: the one SDL announces at device index ``device_id``
(CONTROLLERDEVICEADDED), opened then and read until its instance is removed; events of other
instances are ignored. It reaches SDL only through the small ``Sdl`` interface, so the unit
tests drive it with synthetic ``pygame.event.Event`` values and a fake SDL. ``PygameSdl`` is
the real one: pygame-ce's SDL2 with the dummy video driver (no window, no display needed).

Also here: the bridge's parameters, named and ranged as game_controller_node's.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

from lipm_common.param_spec import ParamSpec, validate

from .sdl_joy import AXIS_MAX, AxisMotion, ButtonDown, ButtonUp, DeviceAdded, DeviceRemoved
from .sdl_joy import Event as JoyEvent

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # no banner on stdout at import
import pygame
from pygame._sdl2 import controller as sdl_controller

NODE_NAME = "gamepad_bridge"

SPECS: tuple[ParamSpec, ...] = (
    ParamSpec(
        "device_id", 0,
        "SDL device index of the game controller to read (0: the first one plugged in)",
        low=0, read_only=True,
    ),
    ParamSpec(
        "deadzone", 0.05,
        "Stick deadzone as a fraction of full deflection, rescaled so output stays continuous",
        low=0.0, high=1.0, read_only=True,
    ),
    ParamSpec(
        "autorepeat_rate", 20.0,
        "[Hz] republish the unchanged state this often (0: only on change)",
        low=0.0, high=1000.0, read_only=True,
    ),
    ParamSpec(
        "sticky_buttons", False,
        "true: each press toggles a button's reported state",
        read_only=True,
    ),
    ParamSpec(
        "coalesce_interval_ms", 1,
        "[ms] longest wait for the next SDL event while an axis change is pending (as "
        "game_controller_node's parameter of that name)",
        low=0, read_only=True,
    ),
)


@dataclass(frozen=True)
class BridgeParams:
    device_id: int
    deadzone: float
    autorepeat_rate: float
    sticky_buttons: bool
    coalesce_interval_ms: int

    @classmethod
    def from_values(cls, values: Mapping[str, Any]) -> BridgeParams:
        return cls(**validate(SPECS, values))  # type: ignore[arg-type]


class OpenController(Protocol):
    """An opened SDL game controller."""

    instance_id: int
    name: str

    def axes(self) -> tuple[int, ...]:
        """The raw value (-32768..32767) of each SDL_GameControllerAxis, in enum order."""
        ...

    def close(self) -> None: ...


class Sdl(Protocol):
    """What ``ControllerEvents`` needs of SDL's game-controller API."""

    def is_controller(self, device_index: int) -> bool: ...

    def open(self, device_index: int) -> OpenController:
        """Open a game controller; raises ``pygame.error`` when SDL cannot."""
        ...


class Log(Protocol):
    def info(self, message: str) -> Any: ...

    def warning(self, message: str) -> Any: ...


class ControllerEvents:
    """pygame events to ``sdl_joy`` events for the controller at ``device_id``."""

    def __init__(self, sdl: Sdl, device_id: int, log: Log) -> None:
        self._sdl = sdl
        self._device_id = device_id
        self._log = log
        self._open: OpenController | None = None
        self._log_waiting()

    @property
    def open_controller(self) -> OpenController | None:
        return self._open

    def convert(self, event: pygame.event.Event) -> JoyEvent | None:
        """The ``sdl_joy`` event ``event`` means for the bridge, or None (ignored/no event)."""
        match event.type:
            case pygame.CONTROLLERAXISMOTION if self._is_ours(event):
                return AxisMotion(event.axis, event.value)
            case pygame.CONTROLLERBUTTONDOWN if self._is_ours(event):
                return ButtonDown(event.button)
            case pygame.CONTROLLERBUTTONUP if self._is_ours(event):
                return ButtonUp(event.button)
            case pygame.CONTROLLERDEVICEADDED:
                return self._added(event.device_index)
            case pygame.CONTROLLERDEVICEREMOVED if self._is_ours(event):
                return self._removed()
            case pygame.JOYDEVICEADDED if not self._sdl.is_controller(event.device_index):
                self._log.warning(
                    f"joystick at device index {event.device_index} is not a game controller"
                    " (SDL has no mapping for it; SDL_GAMECONTROLLERCONFIG can add one): ignored"
                )
        return None

    def close(self) -> None:
        if self._open is not None:
            self._open.close()
            self._open = None

    def _is_ours(self, event: pygame.event.Event) -> bool:
        return self._open is not None and event.instance_id == self._open.instance_id

    def _added(self, device_index: int) -> DeviceAdded | None:
        if device_index != self._device_id or self._open is not None:
            return None
        try:
            self._open = self._sdl.open(device_index)
        except pygame.error as err:
            self._log.warning(f"unable to open game controller {device_index}: {err}")
            return None
        self._log.info(f"opened game controller {device_index}: {self._open.name}")
        return DeviceAdded(self._open.axes())

    def _removed(self) -> DeviceRemoved:
        assert self._open is not None  # _is_ours checked it
        self._log.info(f"game controller removed: {self._open.name}")
        self.close()
        self._log_waiting()
        return DeviceRemoved()

    def _log_waiting(self) -> None:
        self._log.info(f"waiting for a game controller at device_id {self._device_id}")


@dataclass
class _PygameController:
    controller: Any  # pygame._sdl2.controller.Controller
    instance_id: int
    name: str

    def axes(self) -> tuple[int, ...]:
        return tuple(self.controller.get_axis(axis) for axis in range(AXIS_MAX))

    def close(self) -> None:
        self.controller.quit()


class SdlInitError(RuntimeError):
    """SDL's video (event queue) or game-controller subsystem could not be started."""


class PygameSdl:
    """SDL2 through pygame-ce, headless: the event queue of the dummy video driver."""

    def __init__(self) -> None:
        # pygame's event functions need its video subsystem; the dummy driver opens no window
        # and needs no display, and with no window SDL never drops "background" pad events.
        os.environ["SDL_VIDEODRIVER"] = "dummy"
        try:
            pygame.display.init()
            sdl_controller.init()
        except pygame.error as err:
            raise SdlInitError(f"SDL could not be initialized: {err}") from None
        self.version = ".".join(map(str, pygame.get_sdl_version()))

    def is_controller(self, device_index: int) -> bool:
        return bool(sdl_controller.is_controller(device_index))

    def open(self, device_index: int) -> OpenController:
        pad = sdl_controller.Controller(device_index)
        return _PygameController(pad, pad.as_joystick().get_instance_id(), pad.name)

    @staticmethod
    def wait(timeout_ms: int) -> pygame.event.Event:
        """The next event, or a NOEVENT one after ``timeout_ms``."""
        return pygame.event.wait(max(timeout_ms, 1))  # 0 would mean: wait forever

    @staticmethod
    def quit() -> None:
        sdl_controller.quit()
        pygame.display.quit()
