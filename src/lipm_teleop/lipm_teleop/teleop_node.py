"""ROS 2 node `teleop`: sensor_msgs/Joy in, lipm_msgs/StepCommand out (paper 4.2's input server).

Only converts: the mapping, the walking state and the safety timeouts are `lipm_teleop.mapping`.
A command is published at once when it changes and at `rate` while Joy input is alive.
"""

from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray
from lipm_msgs.msg import StepCommand
from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Joy
from std_msgs.msg import Header

from lipm_common.diagnostics import OK, WARN, diagnostic_array
from lipm_common.node_main import run
from lipm_common.param_spec import Value
from lipm_common.ros_params import ParameterBinding
from lipm_common.step_command import StepCommand as CoreCommand
from lipm_teleop.mapping import KIND_CLAMPED, KIND_NON_FINITE, KIND_SHORT, Teleop
from lipm_teleop.params import NODE_NAME, SPECS, TeleopParams, load_params

# Bad input repeats with every Joy message: warn about each kind at most this often. A timeout
# or a resumption is logged every time it happens.
THROTTLED = {KIND_SHORT, KIND_NON_FINITE, KIND_CLAMPED}
NOTICE_THROTTLE_S = 5.0


def _profile_defaults(read_only: dict[str, Value]) -> dict[str, Value]:
    """The chosen profile's values: defaults that parameters set by the user override."""
    return load_params({"profile": read_only["profile"]}).values()


class TeleopNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._binding = ParameterBinding(
            self, SPECS, TeleopParams.from_values, self._on_change, defaults=_profile_defaults
        )
        p = self._binding.params
        self._teleop = Teleop(p)
        self._last_sent: CoreCommand | None = None
        self._logged_at: dict[str, float] = {}
        qos = QoSProfile(depth=10)
        self._pub = self.create_publisher(StepCommand, "step_command", qos)
        self._pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", qos)
        self.create_subscription(Joy, "joy", self._on_joy, qos)
        self._timer = self.create_timer(1.0 / p.rate, self._on_timer)
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(
            f"profile {p.profile!r}: stride_x axis {p.axis_stride_x}, stride_y axis "
            f"{p.axis_stride_y}, turn axis {p.axis_turn}; walk button {p.walk_button}, stop "
            f"button {p.stop_button}, "
            + (f"hold button {p.enable_button} to walk" if p.require_enable_button else
               "no enable button")
        )

    def _on_change(self, new: TeleopParams, changed: set[str]) -> str | None:
        self._teleop.params = new
        if "rate" in changed:
            self._timer.cancel()
            self._timer = self.create_timer(1.0 / new.rate, self._on_timer)
        return None

    def _now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_joy(self, msg: Joy) -> None:
        command = self._teleop.on_joy(self._now(), list(msg.axes), list(msg.buttons))
        if command != self._last_sent:
            self._send(command)
        self._log_notices()

    def _on_timer(self) -> None:
        command = self._teleop.on_timer(self._now())
        if command is not None:
            self._send(command)
        self._log_notices()

    def _send(self, command: CoreCommand) -> None:
        self._last_sent = command
        self._pub.publish(
            StepCommand(
                header=Header(stamp=self.get_clock().now().to_msg()),
                walk=command.walk,
                stride_x=command.stride_x,
                stride_y=command.stride_y,
                turn=command.turn,
            )
        )

    def _log_notices(self) -> None:
        """Log each notice; bad-input warnings at most every 5 s per kind, others every time."""
        now = self._now()
        for notice in self._teleop.take_notices():
            if notice.kind in THROTTLED:
                if now - self._logged_at.get(notice.kind, -math.inf) < NOTICE_THROTTLE_S:
                    continue
                self._logged_at[notice.kind] = now
            # One call site per severity: rclpy refuses a call site whose severity changes.
            if notice.warning:
                self.get_logger().warning(notice.text)
            else:
                self.get_logger().info(notice.text)

    def _publish_diagnostics(self) -> None:
        c = self._teleop.counters
        values = {
            "joy_messages": c.messages,
            "short_messages": c.short_messages,
            "non_finite_values": c.non_finite_values,
            "clamped_values": c.clamped_values,
            "timeouts": c.timeouts,
            "walking": self._teleop.walking,
            "input_alive": self._teleop.input_alive,
        }
        ok = self._teleop.input_alive
        self._pub_diag.publish(
            diagnostic_array(
                self,
                "gamepad input",
                OK if ok else WARN,
                "Joy input alive" if ok else "no live Joy input: walk=false",
                values,
            )
        )


def main() -> None:
    raise SystemExit(run(TeleopNode, NODE_NAME, events_executor=True))
