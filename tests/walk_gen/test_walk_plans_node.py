"""walk_generator through ROS: footstep plans on `footstep_plan` and goals of the `walk_to`
action, checked on the published pattern at every 200 Hz sample."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Pose, PoseStamped
from lipm_msgs.action import WalkTo
from lipm_msgs.msg import FootstepPlan, Footsteps, PlannedFootstep, StepCommand, WalkTarget
from rclpy.action import ActionClient
from rclpy.action.client import ClientGoalHandle
from std_msgs.msg import Header

from lipm_analysis.bag_io import walk_recording
from lipm_analysis.recording import WalkRecording
from lipm_analysis.walk_checks import violations
from lipm_walk_gen import scenarios
from lipm_walk_gen.footstep_plan import PlannedStep
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.rotation import heading, yaw_quaternion

pytestmark = pytest.mark.ros

TALOS = WalkParams.defaults()
PLAN = list(scenarios.TWELVE_FOOTHOLD_PLAN)


def _pose(x: float, y: float, yaw: float) -> Pose:
    pose = Pose()
    pose.position.x, pose.position.y = x, y
    q = pose.orientation
    q.x, q.y, q.z, q.w = yaw_quaternion(yaw)
    return pose


def _plan_msg(steps: list[PlannedStep]) -> FootstepPlan:
    return FootstepPlan(header=Header(frame_id="odom"), footsteps=[
        PlannedFootstep(side=int(s.side), pose=_pose(*s.pose)) for s in steps])


def _recording(msgs: list[WalkTarget]) -> WalkRecording:
    first = msgs[0].header.stamp
    return walk_recording(msgs, first.sec * 1_000_000_000 + first.nanosec)


def _landed(steps: Footsteps) -> dict[int, tuple[int, float, float, float]]:
    return {f.index: (f.side, f.pose.position.x, f.pose.position.y,
                      float(heading(np.array([f.pose.orientation.x, f.pose.orientation.y,
                                              f.pose.orientation.z, f.pose.orientation.w]))))
            for f in steps.placed}


def _start(ros, nodes):
    targets = ros.subscribe(WalkTarget, "walk_target", depth=20000)
    footsteps = ros.subscribe(Footsteps, "footsteps")
    proc = nodes.start("lipm_walk_gen", "walk_generator", ros_args=("-p", "stance_wait:=0.0"))
    assert ros.wait_for(lambda: len(targets) > 20, timeout=30.0), proc.output()
    return targets, footsteps, proc


def _at_rest(targets, after: int) -> bool:
    """The last second of samples stands still, and the walk moved since sample ``after``."""
    msgs = targets.messages
    if len(msgs) < after + 400:
        return False
    tail = msgs[-200:]
    return all(m.support == WalkTarget.SUPPORT_DOUBLE for m in tail) and np.ptp(
        [m.com.x for m in tail]) < 1e-9 and msgs[-1].step_index > msgs[after].step_index


def test_a_plan_is_walked_exactly_and_a_bad_one_is_refused_at_its_index(ros, nodes):
    targets, footsteps, proc = _start(ros, nodes)
    diagnostics = ros.subscribe(DiagnosticArray, "/diagnostics")
    plans = ros.publisher(FootstepPlan, "footstep_plan")
    gamepad = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for_subscriber(plans) and ros.wait_for_subscriber(gamepad)
    begin = len(targets)
    plans.publish(_plan_msg(PLAN))
    refused = sent = False
    for k in range(600):  # up to 30 s: an idle gamepad at 20 Hz does not interrupt the plan
        gamepad.publish(StepCommand(walk=False))
        last = targets.messages[-1]
        if not sent and k > 40 and last.support != 0 and 0.2 < last.phase < 0.6:
            # mid-walk, mid-swing: the rest of the plan from the next foothold not yet fixed
            # (the one after the swing's), with its third foothold out of reach
            bad = PLAN[last.next_footstep.index + 1:]
            bad[2] = PlannedStep(bad[2].side, (bad[2].pose[0] + 0.3, *bad[2].pose[1:]))
            plans.publish(_plan_msg(bad))
            sent = True
        ros.spin_for(0.05)
        refused = refused or any("foothold 2" in s.message for m in diagnostics.messages
                                 for s in m.status)
        if refused and _at_rest(targets, begin):
            break
    assert refused, proc.output()
    assert "refused a footstep_plan, the walk goes on: foothold 2: a stride" in proc.output()
    assert _at_rest(targets, begin), proc.output()
    landed = _landed(footsteps.messages[-1])
    assert len(landed) >= 8
    walked = {i: landed[i] for i in sorted(landed)[-8:]}
    for (side, x, y, yaw), planned in zip(walked.values(), PLAN[-8:], strict=True):
        assert side == planned.side
        assert math.dist((x, y), planned.pose[:2]) < 1e-3 and abs(yaw - planned.pose[2]) < 1e-3
    # every foothold, through the samples: each swing lands where the plan says
    msgs = targets.messages[begin - 1:]
    rec = _recording(msgs)
    assert np.all(np.diff(rec.t) > 0)
    assert violations(rec, TALOS) == []
    ends = [k for k in range(1, len(msgs)) if msgs[k].step_index != msgs[k - 1].step_index]
    assert len(ends) == len(PLAN)
    for k, planned in zip(ends, PLAN, strict=True):
        foot = msgs[k].left_foot if planned.side == 1 else msgs[k].right_foot
        q = foot.orientation
        assert math.dist((foot.position.x, foot.position.y), planned.pose[:2]) < 1e-3
        assert abs(float(heading(np.array([q.x, q.y, q.z, q.w]))) - planned.pose[2]) < 1e-3


def _landed_at(targets, ns: int) -> int:
    """Footholds landed at the first sample stamped at or after ``ns``."""
    return next(m.step_index for m in targets.messages
                if m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec >= ns)


def _send(ros, client, x: float, y: float, yaw: float, frame: str = "base_link"):
    feedback: list[WalkTo.Feedback] = []
    goal = WalkTo.Goal(pose=PoseStamped(header=Header(frame_id=frame), pose=_pose(x, y, yaw)))
    future = client.send_goal_async(goal, feedback_callback=lambda m: feedback.append(m.feedback))
    assert ros.wait_for(future.done, timeout=10.0)
    handle: ClientGoalHandle = future.result()
    assert handle.accepted
    return handle, feedback


def _result(ros, handle: ClientGoalHandle, timeout: float = 60.0):
    future = handle.get_result_async()
    assert ros.wait_for(future.done, timeout=timeout)
    return future.result()


def test_walk_to_reaches_goals_ahead_aside_and_behind_turned(ros, nodes):
    targets, _, proc = _start(ros, nodes)
    client = ActionClient(ros.node, WalkTo, "walk_to")
    assert client.wait_for_server(timeout_sec=10.0), proc.output()
    start = len(targets)
    for x, y, yaw in ((1.0, 0.0, 0.0), (0.0, 0.5, 0.0), (-1.0, 0.0, math.pi)):
        before = targets.messages[-1]
        handle, feedback = _send(ros, client, x, y, yaw)
        response = _result(ros, handle)
        result = response.result
        assert response.status == 4, (result.message, proc.output())  # SUCCEEDED
        assert result.position_error < 0.02 and abs(result.yaw_error) < math.radians(2.0)
        assert result.steps_taken >= 2
        assert len(feedback) >= result.steps_taken  # one at every touch-down at least
        assert feedback[-1].steps_remaining == 0
        # the walking frame moved by the goal, seen from where it started (base_link)
        after = targets.messages[-1]
        yaw0 = float(heading(np.array([before.base_orientation.x, before.base_orientation.y,
                                       before.base_orientation.z, before.base_orientation.w])))
        c, s = math.cos(yaw0), math.sin(yaw0)
        dx, dy = after.com.x - before.com.x, after.com.y - before.com.y
        assert math.dist((c * dx + s * dy, -s * dx + c * dy), (x, y)) < 0.02
    assert violations(_recording(targets.messages[start:]), TALOS) == []


def test_cancel_stops_within_the_stop_of_today_and_a_new_goal_or_a_command_preempts(ros, nodes):
    targets, _, proc = _start(ros, nodes)
    client = ActionClient(ros.node, WalkTo, "walk_to")
    assert client.wait_for_server(timeout_sec=10.0), proc.output()
    handle, feedback = _send(ros, client, 3.0, 0.0, 0.0)
    assert ros.wait_for(lambda: len(feedback) >= 3, timeout=20.0)
    sent = time.time_ns()  # the nodes' clock: the stamps of the pattern
    cancel = handle.cancel_goal_async()
    assert ros.wait_for(cancel.done, timeout=10.0)
    response = _result(ros, handle)
    assert response.status == 5, response.result.message  # CANCELED
    assert response.result.steps_taken == targets.messages[-1].step_index  # from rest at 0
    assert targets.messages[-1].step_index - _landed_at(targets, sent) <= 3
    assert targets.messages[-1].support == WalkTarget.SUPPORT_DOUBLE

    # a new goal aborts the one in progress
    first, feedback = _send(ros, client, 3.0, 0.0, 0.0)
    assert ros.wait_for(lambda: len(feedback) >= 2, timeout=20.0)
    handle, feedback = _send(ros, client, 3.0, 0.0, 0.0)
    response = _result(ros, first)
    assert response.status == 6 and "new goal" in response.result.message  # ABORTED

    # a gamepad that starts walking takes the walk from that one; its timeout then stops it
    assert ros.wait_for(lambda: len(feedback) >= 2, timeout=20.0)
    gamepad = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for_subscriber(gamepad)
    for _ in range(20):
        gamepad.publish(StepCommand(walk=True, stride_x=0.1, turn=0.2))
        ros.spin_for(0.05)
    response = _result(ros, handle)
    assert response.status == 6 and "velocity command" in response.result.message  # ABORTED
    begin = len(targets)
    assert ros.wait_for(lambda: _at_rest(targets, begin - 400), timeout=30.0), proc.output()
    assert "no command for 0.5 s: stopping the walk" in proc.output()


def test_a_goal_while_walking_stops_first_and_a_cancel_during_that_stop_ends_it(ros, nodes):
    targets, _, proc = _start(ros, nodes)
    client = ActionClient(ros.node, WalkTo, "walk_to")
    gamepad = ros.publisher(StepCommand, "step_command")
    assert client.wait_for_server(timeout_sec=10.0) and ros.wait_for_subscriber(gamepad)

    def pad(seconds: float, stride: float) -> None:  # a gamepad holding walk, at 20 Hz
        for _ in range(round(seconds * 20)):
            gamepad.publish(StepCommand(walk=True, stride_x=stride))
            ros.spin_for(0.05)

    pad(3.0, 0.2)
    assert targets.messages[-1].step_index >= 2, proc.output()
    handle, feedback = _send(ros, client, 0.4, 0.3, 0.5)
    pad(2.0, 0.2)  # held, not new: the goal keeps the walk
    response = _result(ros, handle)
    assert response.status == 4, (response.result.message, proc.output())  # SUCCEEDED
    assert response.result.position_error < 0.02
    assert feedback and feedback[-1].steps_remaining == 0
    assert "stopping the walk first" in proc.output()

    pad(3.0, 0.15)  # a new command walks again
    sent = time.time_ns()
    handle, _ = _send(ros, client, 1.0, 0.0, 0.0)
    cancel = handle.cancel_goal_async()
    assert ros.wait_for(cancel.done, timeout=10.0)
    pad(1.0, 0.15)  # held after the goal: the stop goes on
    response = _result(ros, handle)
    assert response.status == 5, (response.result.message, proc.output())  # CANCELED
    assert targets.messages[-1].step_index - _landed_at(targets, sent) <= 3
    begin = len(targets)
    ros.spin_for(1.0)
    assert all(m.support == WalkTarget.SUPPORT_DOUBLE for m in targets.messages[begin:])
