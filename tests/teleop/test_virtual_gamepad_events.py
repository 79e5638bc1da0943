"""`virtual_gamepad` playing a scenario's plans, goals and cancels through ROS, against the
test's own `footstep_plan` subscriber and a `walk_to` action server that ends each goal when the
test says so (or when it is canceled)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import pytest
from lipm_msgs.action import WalkTo
from lipm_msgs.msg import FootstepPlan, PlannedFootstep
from rclpy.action import ActionServer, CancelResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.task import Future
from sensor_msgs.msg import Joy

from ros_harness import NodeProcess, NodeProcesses

pytestmark = pytest.mark.ros

EVENTS = """\
duration: 2.0
frames:
  - time: 0.0
  - time: 0.2
    plan:
      - {side: right, x: 0.1, y: -0.085, yaw: -0.2}
      - {side: left, x: 0.1, y: 0.085}
  - time: 0.4
    goal: {x: 1.0, y: 0.5, yaw: 0.5, frame: base_link, position_tolerance: 0.05}
  - time: 1.0
    cancel: true
  - time: 1.4
    goal: {x: 2.0, y: 0.0, yaw: -1.0, frame: odom}
"""


def yaw_of(q) -> float:
    return 2.0 * math.atan2(q.z, q.w)


class FakeWalkTo:
    """A walk_to server: records each goal, sends one feedback, and ends the goal when
    ``finish`` is called (succeeded) or when a cancel comes (canceled)."""

    def __init__(self, ros) -> None:
        self.requests: list[WalkTo.Goal] = []
        self.outcomes: list[str] = []
        self._running: list[Future] = []
        self.server = ActionServer(ros.node, WalkTo, "walk_to", self._execute,
                                   cancel_callback=self._on_cancel)

    async def _execute(self, handle: ServerGoalHandle) -> WalkTo.Result:
        self.requests.append(handle.request)
        handle.publish_feedback(WalkTo.Feedback(distance_remaining=1.25, yaw_remaining=0.5,
                                                steps_taken=1, steps_remaining=4))
        done = Future()
        self._running.append(done)
        await done
        if handle.is_cancel_requested:
            handle.canceled()
            self.outcomes.append("canceled")
            return WalkTo.Result(steps_taken=1, message="canceled")
        handle.succeed()
        self.outcomes.append("succeeded")
        return WalkTo.Result(position_error=0.0125, yaw_error=-0.01, steps_taken=5,
                             message="reached")

    def _on_cancel(self, _handle: ServerGoalHandle) -> CancelResponse:
        self.finish()
        return CancelResponse.ACCEPT

    def finish(self) -> None:
        """End the goal running longest (its execute resumes at the next spin)."""
        self._running.pop(0).set_result(None)

    @property
    def running(self) -> int:
        return len(self._running)


@pytest.fixture
def server(ros) -> Iterator[FakeWalkTo]:
    fake = FakeWalkTo(ros)
    yield fake
    fake.server.destroy()


def start_gamepad(nodes: NodeProcesses, tmp_path: Path, *ros_args: str) -> NodeProcess:
    path = tmp_path / "events.yaml"
    path.write_text(EVENTS)
    return nodes.start("lipm_teleop", "virtual_gamepad", ros_args=(
        "-p", f"scenario:={path}", "-p", "wait_for_subscriber:=5.0", *ros_args))


def test_plans_and_goals_go_out_and_the_gamepad_waits_for_the_result(ros, server, nodes,
                                                                       tmp_path):
    plans = ros.subscribe(FootstepPlan, "footstep_plan")
    joys = ros.subscribe(Joy, "joy")
    gamepad = start_gamepad(nodes, tmp_path)
    waiting = "scenario finished; waiting up to 60 s for the result"
    assert ros.wait_for(lambda: waiting in gamepad.output(), timeout=20.0), gamepad.output()
    # the scenario is over, a goal is still running: the gamepad stays
    assert len(joys) > 0 and server.running == 1
    ros.spin_for(0.5)
    assert gamepad.popen.poll() is None, gamepad.output()
    server.finish()
    assert ros.wait_for(lambda: gamepad.popen.poll() is not None, timeout=10.0)
    out = gamepad.output()
    assert gamepad.popen.returncode == 0, out

    (plan,) = plans.messages
    assert plan.header.frame_id == "odom"
    assert [s.side for s in plan.footsteps] == [PlannedFootstep.RIGHT, PlannedFootstep.LEFT]
    assert [(s.pose.position.x, s.pose.position.y) for s in plan.footsteps] == [
        (0.1, -0.085), (0.1, 0.085)]
    assert [yaw_of(s.pose.orientation) for s in plan.footsteps] == pytest.approx([-0.2, 0.0])
    assert all(s.duration == 0.0 for s in plan.footsteps)

    first, second = server.requests
    assert first.pose.header.frame_id == "base_link"
    assert (first.pose.pose.position.x, first.pose.pose.position.y) == (1.0, 0.5)
    assert yaw_of(first.pose.pose.orientation) == pytest.approx(0.5)
    assert (first.position_tolerance, first.yaw_tolerance) == (0.05, 0.0)
    assert second.pose.header.frame_id == "odom"
    assert yaw_of(second.pose.pose.orientation) == pytest.approx(-1.0)
    assert server.outcomes == ["canceled", "succeeded"]  # the scenario's cancel, then the end
    assert "1.250 m and +0.500 rad to go, 1 steps taken, 4 to take" in out
    assert "canceled: position error 0.000 m" in out
    assert "succeeded: position error 0.013 m, yaw error -0.010 rad, 5 steps (reached)" in out
    assert "Traceback" not in out


def test_without_a_result_the_gamepad_cancels_its_goal_and_exits(ros, server, nodes, tmp_path):
    ros.subscribe(FootstepPlan, "footstep_plan")
    ros.subscribe(Joy, "joy")
    gamepad = start_gamepad(nodes, tmp_path, "-p", "result_timeout:=0.5")
    assert ros.wait_for(lambda: gamepad.popen.poll() is not None, timeout=20.0)
    out = gamepad.output()
    assert gamepad.popen.returncode == 1, out  # a goal that did not do what the scenario asked
    assert server.outcomes == ["canceled", "canceled"]  # the scenario's cancel, the timeout's
    assert "no goal result 0.5 s after the scenario: canceling the goal in progress" in out
    assert "1 goal(s) did not succeed: the goal of line 12" in out and "Traceback" not in out


def test_a_scenario_with_goals_and_no_server_exits_1_saying_why(nodes, tmp_path):
    # an action name of its own: the graph may still show another test's server for a while
    gamepad = start_gamepad(nodes, tmp_path, "-p", "server_timeout:=0.5",
                            "-r", "walk_to:=nobody_serves_walk_to")
    assert gamepad.wait(timeout=20.0) == 1, gamepad.output()
    out = gamepad.output()
    assert "no walk_to action server after 0.5 s: the scenario's goals cannot be sent" in out
    assert "playing" not in out and "Traceback" not in out
