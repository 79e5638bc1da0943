"""ROS 2 node `gamepad_bridge`: a real gamepad through SDL2 (pygame-ce) to sensor_msgs/Joy.

It publishes on `joy` what joy's game_controller_node would: one layout for every pad SDL
knows (6 axes, 21 buttons, see config/game_controller.yaml), the same deadzone, autorepeat
and coalescing (`lipm_teleop.sdl_joy`). As in game_controller_node, an event thread waits
on SDL's queue; it hands each message to the executor through a guard condition, so only
the executor publishes and a shutdown never races a publish. The force-feedback topic
(`joy/set_feedback`) of game_controller_node is not provided.
"""

from __future__ import annotations

import queue
import threading
import time

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.time import Time
from sensor_msgs.msg import Joy
from std_msgs.msg import Header

from lipm_common.node_main import run
from lipm_common.ros_params import ParameterBinding, ParameterError
from lipm_teleop.pygame_events import (
    NODE_NAME,
    SPECS,
    BridgeParams,
    ControllerEvents,
    PygameSdl,
    SdlInitError,
)
from lipm_teleop.sdl_joy import FRAME_ID, GameControllerJoy, JoyArrays

JOIN_TIMEOUT_S = 2.0  # the event thread wakes at least every 200 ms


class GamepadBridgeNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        p = ParameterBinding(self, SPECS, BridgeParams.from_values).params
        self._core = GameControllerJoy(
            time.monotonic(),
            deadzone=p.deadzone,
            autorepeat_rate=p.autorepeat_rate,
            sticky_buttons=p.sticky_buttons,
            coalesce_interval_ms=p.coalesce_interval_ms,
        )
        try:
            self._sdl = PygameSdl()
        except SdlInitError as err:
            raise ParameterError(str(err)) from None  # reported in one line, exit 2
        self.get_logger().info(
            f"SDL {self._sdl.version} game controllers; deadzone {p.deadzone:g}, "
            f"autorepeat_rate {p.autorepeat_rate:g} Hz, coalesce_interval_ms "
            f"{p.coalesce_interval_ms}, sticky_buttons {p.sticky_buttons}"
        )
        self._events = ControllerEvents(self._sdl, p.device_id, self.get_logger())
        self._pub = self.create_publisher(Joy, "joy", QoSProfile(depth=10))
        self._outbox: queue.SimpleQueue[tuple[Time, JoyArrays]] = queue.SimpleQueue()
        self._wake = self.create_guard_condition(self._publish_outbox)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._event_loop, name="sdl_events")
        self._thread.start()

    def _event_loop(self) -> None:
        """game_controller_node's eventThread: wait for an SDL event or the timeout, step."""
        while not self._stop.is_set():
            event = self._sdl.wait(self._core.wait_timeout_ms())
            arrays = self._core.step(time.monotonic(), self._events.convert(event))
            if arrays is not None:
                self._outbox.put((self.get_clock().now(), arrays))
                self._wake.trigger()

    def _publish_outbox(self) -> None:
        while not self._outbox.empty():
            stamp, arrays = self._outbox.get()
            self._pub.publish(
                Joy(
                    header=Header(stamp=stamp.to_msg(), frame_id=FRAME_ID),
                    axes=list(arrays.axes),
                    buttons=list(arrays.buttons),
                )
            )

    def destroy_node(self) -> None:
        self._stop.set()
        self._thread.join(JOIN_TIMEOUT_S)
        self._events.close()
        self._sdl.quit()
        super().destroy_node()


def main() -> None:
    raise SystemExit(run(GamepadBridgeNode, NODE_NAME))
