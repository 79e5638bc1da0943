"""ROS 2 node `virtual_gamepad`: plays a scenario file as sensor_msgs/Joy, then exits 0.

The Joy messages have the layout of the chosen gamepad profile, so `teleop` with the same
profile reads them as it would read that pad. Playback starts once `joy` has `min_subscribers`
subscribers (or after `wait_for_subscriber` seconds) and follows the node's clock at `rate`.
"""

from __future__ import annotations

from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Joy
from std_msgs.msg import Header

from lipm_common.node_main import run
from lipm_common.ros_params import ParameterBinding, ParameterError
from lipm_teleop.params import load_params
from lipm_teleop.scenario import ScenarioError, load_scenario, render
from lipm_teleop.virtual_gamepad import NODE_NAME, SPECS, VirtualGamepadParams, scenario_path


class VirtualGamepadNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        p = ParameterBinding(self, SPECS, VirtualGamepadParams.from_values).params
        path = scenario_path(p.scenario)
        try:
            scenario = load_scenario(path)
            samples = list(render(scenario, load_params({"profile": p.profile}), p.rate))
        except (ScenarioError, ValueError) as err:
            raise ParameterError(f"scenario refused: {err}") from None
        self._samples = samples
        self._pub = self.create_publisher(Joy, "joy", QoSProfile(depth=10))
        self._waited = 0
        self._start_ns: int | None = None
        self._next = 0
        self._max_wait_ticks = round(p.wait_for_subscriber * p.rate)
        self._min_subscribers = p.min_subscribers
        self._timer = self.create_timer(1.0 / p.rate, self._on_timer)
        self.get_logger().info(
            f"scenario {path} ({scenario.duration:g} s, {len(samples)} Joy messages at "
            f"{p.rate:g} Hz) in the {p.profile!r} layout"
        )

    def _on_timer(self) -> None:
        now = self.get_clock().now()
        if self._start_ns is None:
            waiting = self._pub.get_subscription_count() < self._min_subscribers
            if waiting and self._waited < self._max_wait_ticks:
                self._waited += 1
                return
            self._start_ns = now.nanoseconds
            self.get_logger().info("playing")
        elapsed = (now.nanoseconds - self._start_ns) * 1e-9
        # Publish every sample that is due (all but the newest only after a late timer).
        while self._next < len(self._samples) and self._samples[self._next].time <= elapsed:
            sample = self._samples[self._next]
            self._pub.publish(
                Joy(
                    header=Header(stamp=now.to_msg(), frame_id="virtual_gamepad"),
                    axes=list(sample.axes),
                    buttons=list(sample.buttons),
                )
            )
            self._next += 1
        if self._next >= len(self._samples):
            self.get_logger().info("scenario finished")
            self._timer.cancel()
            self.context.try_shutdown()


def main() -> None:
    raise SystemExit(run(VirtualGamepadNode, NODE_NAME))
