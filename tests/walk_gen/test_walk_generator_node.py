"""walk_generator through ROS: the 200 Hz pattern clock, commands in, timeout, bad commands."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Pose, PoseArray, Twist
from lipm_msgs.msg import Footsteps, StepCommand, WalkTarget
from rclpy.qos import DurabilityPolicy, QoSProfile
from std_msgs.msg import Header

pytestmark = pytest.mark.ros

PERIOD_NS = 5_000_000  # 200 Hz


def _stamp_ns(msg: WalkTarget) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def _diagnostic(msg: DiagnosticArray, key: str) -> str:
    """The value of ``key`` in the walk generator's status of a /diagnostics message."""
    status = next(s for s in msg.status if s.name.startswith("walk_generator"))
    return next(kv.value for kv in status.values if kv.key == key)


def _com_x(msgs: list[WalkTarget]) -> np.ndarray:
    return np.array([m.com.x for m in msgs])


def _finite(msg: WalkTarget) -> bool:
    values = [msg.com.x, msg.com.y, msg.com.z, msg.zmp.x, msg.zmp.y, msg.zmp.z, msg.phase]
    values += [msg.com_velocity.x, msg.com_velocity.y, msg.com_acceleration.x]
    for pose in (msg.left_foot, msg.right_foot):
        values += [pose.position.x, pose.position.y, pose.position.z, pose.orientation.w]
    values += [msg.base_orientation.z, msg.base_orientation.w]
    return all(math.isfinite(v) for v in values)


def _start(ros, nodes, *params: str):
    targets = ros.subscribe(WalkTarget, "walk_target")
    ros_args: tuple[str, ...] = ()
    for p in params:
        ros_args += ("-p", p)
    proc = nodes.start("lipm_walk_gen", "walk_generator", ros_args=ros_args)
    assert ros.wait_for(lambda: len(targets) > 20, timeout=30.0), proc.output()
    return targets, proc


def _walk_for(ros, pub, seconds: float, **command) -> None:
    """Publish a command at 20 Hz for ``seconds``, as teleop does."""
    msg = StepCommand(walk=True, **command)
    for _ in range(round(seconds * 20)):
        pub.publish(msg)
        ros.spin_for(0.05)


def test_pattern_clock_stamps_are_exact_and_never_repeat(ros, nodes):
    diagnostics = ros.subscribe(DiagnosticArray, "/diagnostics")
    targets, proc = _start(ros, nodes)
    assert ros.wait_for(lambda: len(targets) > 400, timeout=30.0), proc.output()
    stamps = np.array([_stamp_ns(m) for m in targets.messages])
    gaps = np.diff(stamps)
    assert np.all(gaps > 0), "a stamp repeated or went back"
    assert np.all(gaps % PERIOD_NS == 0), "stamps off the 5 ms pattern clock"
    # A late timer skips samples but never shifts the grid, and counts what it skipped.
    skipped = int(np.sum(gaps // PERIOD_NS - 1))
    reports = len(diagnostics)
    assert ros.wait_for(lambda: len(diagnostics) > reports, timeout=5.0)
    misses = int(_diagnostic(diagnostics.messages[-1], "deadline_misses"))
    assert misses >= skipped
    # While standing it keeps publishing the standing target.
    assert all(m.support == WalkTarget.SUPPORT_DOUBLE for m in targets.messages)
    assert np.ptp(_com_x(targets.messages)) < 1e-9


def test_step_command_makes_it_walk_forward_and_plan_footsteps(ros, nodes):
    targets, proc = _start(ros, nodes)
    steps = ros.subscribe(Footsteps, "footsteps")
    pub = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for_subscriber(pub)
    x0 = targets.messages[-1].com.x
    _walk_for(ros, pub, 4.0, stride_x=0.2)
    assert targets.messages[-1].com.x - x0 > 0.2, proc.output()
    assert {m.support for m in targets.messages} >= {1, 2}, "never in single support"
    planned = [f for m in steps.messages for f in m.planned]
    assert planned and max(f.pose.position.x for f in planned) > 0.2


def test_cmd_vel_is_velocity_times_step_period(ros, nodes):
    targets, proc = _start(ros, nodes)
    pub = ros.publisher(Twist, "cmd_vel")
    assert ros.wait_for_subscriber(pub)
    x0 = targets.messages[-1].com.x
    msg = Twist()
    msg.linear.x = -0.2  # backward: 0.16 m per 0.8 s step
    for _ in range(80):
        pub.publish(msg)
        ros.spin_for(0.05)
    assert targets.messages[-1].com.x - x0 < -0.15, proc.output()


def test_no_command_for_command_timeout_brings_it_to_rest(ros, nodes):
    targets, proc = _start(ros, nodes, "command_timeout:=0.3")
    pub = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for_subscriber(pub)
    _walk_for(ros, pub, 2.0, stride_x=0.15)
    assert any(m.support != WalkTarget.SUPPORT_DOUBLE for m in targets.messages)

    # Silence: the generator finishes its step, takes at most three footholds and stands.
    def at_rest() -> bool:
        last = targets.messages[-40:]
        return all(m.support == WalkTarget.SUPPORT_DOUBLE for m in last) and all(
            abs(m.com_velocity.x) < 1e-9 and abs(m.com_velocity.y) < 1e-9 for m in last
        )

    assert ros.wait_for(at_rest, timeout=8.0), proc.output()
    assert "no command for 0.3 s" in proc.output()


def test_non_finite_command_is_rejected_and_never_reaches_the_output(ros, nodes):
    targets, proc = _start(ros, nodes)
    pub = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for_subscriber(pub)
    _walk_for(ros, pub, 1.5, stride_x=0.1)
    for bad in (math.nan, math.inf):
        _walk_for(ros, pub, 0.5, stride_x=bad, turn=bad)
    _walk_for(ros, pub, 1.0, stride_x=0.1)
    assert all(_finite(m) for m in targets.messages)
    assert "rejected a non-finite command" in proc.output()


def _set(ros, name: str, value: float):
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(ros.node, "walk_generator")
    assert client.wait_for_services(timeout_sec=10.0)
    future = client.set_parameters([Parameter(name, value=value)])
    assert ros.wait_for(future.done, timeout=10.0)
    return future.result().results[0]


def test_timing_change_is_refused_while_walking_and_taken_at_rest(ros, nodes):
    targets, proc = _start(ros, nodes)
    pub = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for_subscriber(pub)
    _walk_for(ros, pub, 1.5, stride_x=0.1)
    refused = _set(ros, "single_support_time", 0.5)
    assert not refused.successful and "cannot change while walking" in refused.reason
    assert _set(ros, "max_stride_x", 0.2).successful  # a command limit applies at once
    invalid = _set(ros, "double_support_time", -1.0)
    assert not invalid.successful and "double_support_time must be" in invalid.reason
    pub.publish(StepCommand(walk=False))

    def standing() -> bool:
        return all(abs(m.com_velocity.x) < 1e-12 for m in targets.messages[-20:])

    assert ros.wait_for(standing, timeout=10.0), proc.output()
    x_rest = targets.messages[-1].com.x
    assert _set(ros, "single_support_time", 0.5).successful
    ros.spin_for(0.3)
    # The new pattern starts where the robot stands: no jump.
    assert abs(targets.messages[-1].com.x - x_rest) < 1e-9
    assert all(_finite(m) for m in targets.messages)


def _inside(point: tuple[float, float], ring: list[tuple[float, float]]) -> bool:
    """Point in a closed convex ring (either orientation), boundary included."""
    crosses = [
        (bx - ax) * (point[1] - ay) - (by - ay) * (point[0] - ax)
        for (ax, ay), (bx, by) in itertools.pairwise(ring)
    ]
    return all(c >= -1e-9 for c in crosses) or all(c <= 1e-9 for c in crosses)


def test_markers_show_soles_support_polygon_and_the_zmp_inside_it(ros, nodes):
    from visualization_msgs.msg import Marker, MarkerArray

    markers = ros.subscribe(MarkerArray, "footstep_markers")
    _targets, proc = _start(ros, nodes)
    pub = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for_subscriber(pub)
    _walk_for(ros, pub, 3.0, stride_x=0.2)

    def polygons() -> int:
        return sum(any(m.ns == "support_polygon" and m.action == Marker.ADD for m in a.markers)
                   for a in markers.messages)

    assert ros.wait_for(lambda: polygons() > 60, timeout=20.0), proc.output()
    namespaces = {m.ns for array in markers.messages for m in array.markers}
    assert {"placed", "planned", "support_polygon", "zmp", "com"} <= namespaces, namespaces
    for array in markers.messages:
        by_ns = {m.ns: m for m in array.markers if m.action == Marker.ADD}
        if "support_polygon" in by_ns:
            ring = [(q.x, q.y) for q in by_ns["support_polygon"].points]
            zmp = by_ns["zmp"].pose.position
            assert ring[0] == ring[-1] and len(ring) >= 5
            assert _inside((zmp.x, zmp.y), ring), (zmp, ring)


def _stance(frame_id: str, left: tuple, right: tuple) -> PoseArray:
    """Two soles as the stabilizer publishes them: x, y, heading each."""
    msg = PoseArray(header=Header(frame_id=frame_id))
    for x, y, yaw in (left, right):
        pose = Pose()
        pose.position.x, pose.position.y = x, y
        pose.orientation.z, pose.orientation.w = math.sin(0.5 * yaw), math.cos(0.5 * yaw)
        msg.poses.append(pose)
    return msg


def test_a_walk_generator_starts_on_the_stance_a_stabilizer_publishes(ros, nodes):
    """A stance already published (transient local, as the stabilizer does) is where the
    pattern starts, at rest; commands then walk on from there."""
    stance = ros.node.create_publisher(
        PoseArray, "stance", QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    )
    left, right = (2.0, -0.9, 0.5), (2.07, -1.05, 0.5)
    stance.publish(_stance("odom", left, right))
    targets, proc = _start(ros, nodes, "stance_wait:=10.0")  # discovery on a loaded machine
    first = targets.messages[0]
    for foot, (x, y, yaw) in ((first.left_foot, left), (first.right_foot, right)):
        assert (foot.position.x, foot.position.y) == pytest.approx((x, y), abs=1e-9)
        assert 2.0 * math.atan2(foot.orientation.z, foot.orientation.w) == pytest.approx(yaw)
    mid = (0.5 * (left[0] + right[0]), 0.5 * (left[1] + right[1]))
    assert (first.com.x, first.com.y) == pytest.approx(mid, abs=1e-9)
    assert "the pattern starts where the robot stands" in proc.output()
    pub = ros.publisher(StepCommand, "step_command")
    _walk_for(ros, pub, 3.0, stride_x=0.2)
    last = targets.messages[-1]
    heading_x = math.cos(0.5) * (last.com.x - mid[0]) + math.sin(0.5) * (last.com.y - mid[1])
    assert heading_x > 0.1, "did not walk on along the stance's heading"


def test_without_a_stance_the_pattern_starts_at_the_origin(ros, nodes):
    stance = ros.node.create_publisher(
        PoseArray, "stance", QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    )
    stance.publish(_stance("map", (2.0, 0.1, 0.0), (2.0, -0.1, 0.0)))  # not the walk's frame
    # long enough for discovery to deliver it: with 3 s, about one run in six here ended the
    # wait before the stance arrived
    targets, proc = _start(ros, nodes, "stance_wait:=6.0")
    first = targets.messages[0]
    assert (first.com.x, first.com.y) == pytest.approx((0.0, 0.0), abs=1e-12)
    assert "ignored a stance" in proc.output()
    assert "the pattern starts at the origin" in proc.output()
