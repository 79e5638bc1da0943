"""ROS 2 node `virtual_gamepad`: plays a scenario file as sensor_msgs/Joy, with its footstep
plans and WalkTo goals, then exits: 0, or 1 when a goal did not do what the scenario asked.

The Joy messages have the layout of the chosen gamepad profile, so `teleop` with the same
profile reads them as it would read that pad. Playback starts once `joy` (and `footstep_plan`
for a scenario with plans) has `min_subscribers` subscribers, or after `wait_for_subscriber`
seconds, and, for a scenario with goals, once the `walk_to` action server is there: without it
after `server_timeout` the goals cannot be sent and the node exits 1. It follows the node's
clock at `rate`, publishing each plan and sending each goal at its frame's time.

A goal outlives the scenario's last frame: the walk it sets off is what a demo records, so the
node exits only once every goal sent has its result, or `result_timeout` after the scenario
ended; it then cancels the goal still in progress (a robot should not walk on toward a goal
nobody follows) and exits once the cancel is answered, or after ``CANCEL_WAIT``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

from action_msgs.msg import GoalStatus
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion
from lipm_msgs.action import WalkTo
from lipm_msgs.msg import FootstepPlan, PlannedFootstep
from rclpy.action import ActionClient
from rclpy.action.client import ClientGoalHandle
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.task import Future
from rclpy.time import Time
from sensor_msgs.msg import Joy
from std_msgs.msg import Header

from lipm_common.node_main import NodeFailure, run
from lipm_common.ros_params import ParameterBinding, ParameterError
from lipm_common.throttle import Throttle
from lipm_teleop.params import load_params
from lipm_teleop.scenario import (
    Cancel,
    Frame,
    Goal,
    Plan,
    ScenarioError,
    load_scenario,
    render,
)
from lipm_teleop.virtual_gamepad import NODE_NAME, SPECS, VirtualGamepadParams, scenario_path

PLAN_FRAME = "odom"  # the walk's fixed frame, in which a scenario's footholds are given
FEEDBACK_PERIOD = 1.0  # [s] between two feedback lines of one goal (it comes at each step)
CANCEL_WAIT = 2.0  # [s] for the server to answer the cancel of a goal that timed out
STATUS_NAMES = {
    GoalStatus.STATUS_SUCCEEDED: "succeeded",
    GoalStatus.STATUS_ABORTED: "aborted",
    GoalStatus.STATUS_CANCELED: "canceled",
}


def ground_pose(x: float, y: float, yaw: float) -> Pose:
    """A pose on the ground: x, y and the heading yaw about z."""
    return Pose(position=Point(x=x, y=y),
                orientation=Quaternion(z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw)))


@dataclass
class _Sent:
    """One goal sent: its label, whether the server has answered, whether the scenario asked to
    cancel it (before its answer, if that was still on its way)."""

    label: str
    answered: bool = False
    cancel_asked: bool = False  # by the scenario: a canceled end is what it wanted
    cancel_on_answer: bool = False


class GoalClient:
    """The scenario's WalkTo goals: sends them, logs their feedback (throttled) and results,
    counts those still to end and those that did not do what the scenario asked, and cancels
    the one in progress."""

    def __init__(self, node: Node, client: ActionClient | None = None) -> None:
        """``client``: the node's walk_to ActionClient (made here by default)."""
        self._node = node
        self._client = client or ActionClient(node, WalkTo, "walk_to")
        self._throttle = Throttle(FEEDBACK_PERIOD)
        self._active: tuple[ClientGoalHandle, _Sent] | None = None
        self._newest: _Sent | None = None
        self.pending = 0
        """Goals sent whose result has not come (the walk they set off may still go on)."""
        self.failures: list[str] = []
        """Goals rejected, or ended otherwise than succeeded or canceled by the scenario."""

    def server_ready(self) -> bool:
        return self._client.server_is_ready()

    def send(self, frame: Frame, goal: Goal, stamp: Time) -> None:
        label = f"goal of line {frame.line} ({goal.x:g}, {goal.y:g}, {goal.yaw:g} in {goal.frame})"
        request = WalkTo.Goal(
            pose=PoseStamped(header=Header(stamp=stamp.to_msg(), frame_id=goal.frame),
                             pose=ground_pose(goal.x, goal.y, goal.yaw)),
            position_tolerance=goal.position_tolerance, yaw_tolerance=goal.yaw_tolerance,
        )
        self.pending += 1
        self._newest = sent = _Sent(label)
        self._node.get_logger().info(f"sending the {label}")
        future = self._client.send_goal_async(
            request, feedback_callback=partial(self._on_feedback, label)
        )
        future.add_done_callback(partial(self._on_response, sent))

    def cancel(self, asked: bool = True) -> bool:
        """Ask the server to cancel the goal in progress: the newest one sent, once accepted if
        its answer is still on its way; False when there is none. ``asked``: the scenario's
        cancel (its canceled goal did what was asked), not the gamepad giving up on a result."""
        newest = self._newest
        if newest is not None and not newest.answered:
            newest.cancel_asked = asked
            newest.cancel_on_answer = True
        elif self._active is not None:
            handle, sent = self._active
            sent.cancel_asked = asked
            handle.cancel_goal_async()
        else:
            return False
        return True

    def _on_response(self, sent: _Sent, future: Future) -> None:
        handle: ClientGoalHandle = future.result()
        sent.answered = True
        if not handle.accepted:
            self.pending -= 1
            self.failures.append(f"the {sent.label} was rejected")
            self._node.get_logger().warn(self.failures[-1])
            return
        self._active = (handle, sent)
        if sent.cancel_on_answer:
            handle.cancel_goal_async()
        handle.get_result_async().add_done_callback(partial(self._on_result, sent, handle))

    def _on_feedback(self, label: str, message: WalkTo.Impl.FeedbackMessage) -> None:
        if not self._throttle.ready(label):
            return
        f = message.feedback
        self._node.get_logger().info(
            f"{label}: {f.distance_remaining:.3f} m and {f.yaw_remaining:+.3f} rad to go, "
            f"{f.steps_taken} steps taken, {f.steps_remaining} to take"
        )

    def _on_result(self, sent: _Sent, handle: ClientGoalHandle, future: Future) -> None:
        self.pending -= 1
        if self._active is not None and self._active[0] is handle:
            self._active = None
        response = future.result()
        r = response.result
        status = STATUS_NAMES.get(response.status, f"ended with status {response.status}")
        line = (f"the {sent.label} {status}: position error {r.position_error:.3f} m, yaw error "
                f"{r.yaw_error:+.3f} rad, {r.steps_taken} steps ({r.message})")
        # one call site per severity: rclpy's logger refuses another severity at the same one
        if response.status == GoalStatus.STATUS_SUCCEEDED:
            self._node.get_logger().info(line)
            return
        self._node.get_logger().warn(line)
        if not (response.status == GoalStatus.STATUS_CANCELED and sent.cancel_asked):
            self.failures.append(line)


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
        self._events = list(scenario.events)
        qos = QoSProfile(depth=10)
        self._pub = self.create_publisher(Joy, "joy", qos)
        self._outputs = [self._pub]
        self._plan_pub = None
        if scenario.has(Plan):
            self._plan_pub = self.create_publisher(FootstepPlan, "footstep_plan", qos)
            self._outputs.append(self._plan_pub)
        self._goals = GoalClient(self) if scenario.has(Goal) else None
        self._waited = 0
        self._start_ns: int | None = None
        self._next = 0
        self._max_wait_ticks = round(p.wait_for_subscriber * p.rate)
        self._server_ticks = round(p.server_timeout * p.rate)
        self._server_timeout = p.server_timeout
        self._result_timeout = p.result_timeout
        self._results_by: Time | None = None  # the end of the wait for the goals' results
        self._canceled = False
        self._min_subscribers = p.min_subscribers
        self._timer = self.create_timer(1.0 / p.rate, self._on_timer)
        self.get_logger().info(
            f"scenario {path} ({scenario.duration:g} s, {len(samples)} Joy messages at "
            f"{p.rate:g} Hz, {len(self._events)} plans, goals and cancels) in the "
            f"{p.profile!r} layout"
        )

    def _ready(self) -> bool:
        """Whether to start playing (see the module docstring); NodeFailure when the goals'
        action server did not come."""
        subscribed = all(pub.get_subscription_count() >= self._min_subscribers
                         for pub in self._outputs)
        if self._goals is not None and not self._goals.server_ready():
            if self._waited >= self._server_ticks:
                raise NodeFailure(
                    f"no walk_to action server after {self._server_timeout:g} s: the "
                    "scenario's goals cannot be sent (is walk_generator running?)"
                )
        elif subscribed or self._waited >= self._max_wait_ticks:
            return True
        self._waited += 1
        return False

    def _on_timer(self) -> None:
        now = self.get_clock().now()
        if self._start_ns is None:
            if not self._ready():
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
        while self._events and self._events[0].time <= elapsed:
            self._play(self._events.pop(0), now)
        if self._next >= len(self._samples) and not self._events:
            self._end(now)

    def _play(self, frame: Frame, now: Time) -> None:
        event = frame.event
        if isinstance(event, Plan):
            assert self._plan_pub is not None
            self._plan_pub.publish(FootstepPlan(
                header=Header(stamp=now.to_msg(), frame_id=PLAN_FRAME),
                footsteps=[PlannedFootstep(side=int(f.side), pose=ground_pose(f.x, f.y, f.yaw),
                                           duration=f.duration)
                           for f in event.footholds],
            ))
            self.get_logger().info(
                f"published the footstep plan of line {frame.line} ({len(event.footholds)} "
                "footholds)"
            )
            return
        assert self._goals is not None
        if isinstance(event, Goal):
            self._goals.send(frame, event, now)
        elif isinstance(event, Cancel) and not self._goals.cancel():
            self.get_logger().warn(f"cancel of line {frame.line}: no goal in progress")

    def _end(self, now: Time) -> None:
        """Exit once every goal has its result, or give up on it after result_timeout."""
        if self._goals is None or not self._goals.pending:
            self._stop("scenario finished")
        elif self._results_by is None:
            self._results_by = now + Duration(seconds=self._result_timeout)
            self.get_logger().info(
                f"scenario finished; waiting up to {self._result_timeout:g} s for the result "
                "of the goal in progress"
            )
        elif now >= self._results_by:
            if self._canceled or not self._goals.cancel(asked=False):
                self._goals.failures.append("no goal result, even after canceling it")
                self._stop("scenario finished without the goal's result")
                return
            self._canceled = True
            self._results_by = now + Duration(seconds=CANCEL_WAIT)
            self.get_logger().warn(
                f"no goal result {self._result_timeout:g} s after the scenario: canceling the "
                "goal in progress"
            )

    def _stop(self, reason: str) -> None:
        """End playing; exit 1 (``NodeFailure``) when a goal did not do what the scenario asked,
        so that a demo cannot pass on a refused or failed goal."""
        self.get_logger().info(reason)
        self._timer.cancel()
        if self._goals is not None and self._goals.failures:
            raise NodeFailure(f"{len(self._goals.failures)} goal(s) did not succeed: "
                              + "; ".join(self._goals.failures))
        self.context.try_shutdown()


def main() -> None:
    raise SystemExit(run(VirtualGamepadNode, NODE_NAME, events_executor=True))
