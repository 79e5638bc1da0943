"""stabilizer through ROS: one JointState per WalkTarget, URDF joint names, bad sensors ignored."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from lipm_msgs.msg import WalkTarget
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Header

from lipm_common.step_command import StepCommand
from lipm_stabilizer.robot_model import resolve_robot_files
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.messages import fill_walk_target, pattern_stamp
from lipm_walk_gen.params import WalkParams

pytestmark = pytest.mark.ros

ORIGIN_NS = 1_000_000_000_000


def _targets(count: int) -> list[WalkTarget]:
    """A walk from rest, as the walk generator would publish it."""
    gen = WalkGenerator(WalkParams.defaults())
    gen.set_command(StepCommand(walk=True, stride_x=0.2))
    out = []
    for k in range(count):
        t = k / 200.0
        header = Header(stamp=pattern_stamp(ORIGIN_NS, t), frame_id="odom")
        out.append(fill_walk_target(WalkTarget(), header, gen.sample(t), ORIGIN_NS))
    return out


def _actuated_joints_of_urdf() -> set[str]:
    import xml.etree.ElementTree as ET

    urdf, _ = resolve_robot_files("talos", "", "")
    root = ET.parse(urdf).getroot()
    moving = [j for j in root.findall("joint") if j.get("type") not in ("fixed", "floating")]
    return {j.get("name") for j in moving}


def _diagnostic_value(arrays: list[DiagnosticArray], key: str) -> str | None:
    for array in reversed(arrays):
        for status in array.status:
            if status.name.startswith("stabilizer"):
                for kv in status.values:
                    if kv.key == key:
                        return kv.value
    return None


def test_one_joint_state_per_walk_target_with_its_stamp(ros, nodes):
    joints = ros.subscribe(JointState, "joint_states")
    proc = nodes.start("lipm_stabilizer", "stabilizer")
    pub = ros.publisher(WalkTarget, "walk_target", depth=400)
    assert ros.wait_for_subscriber(pub, timeout=30.0), proc.output()
    assert ros.wait_for_publisher("joint_states")
    targets = _targets(300)
    for msg in targets:
        pub.publish(msg)
        ros.spin_for(0.004)
    ok = ros.wait_for(lambda: len(joints) >= len(targets), timeout=10.0)
    assert ok, f"{len(joints)} of {len(targets)} joint states\n{proc.output()}"
    ros.spin_for(0.3)
    assert len(joints) == len(targets)
    assert [m.header.stamp for m in joints.messages] == [m.header.stamp for m in targets]
    assert {m.header.frame_id for m in joints.messages} == {"odom"}
    names = joints.messages[0].name
    assert len(names) == len(set(names)) == len(_actuated_joints_of_urdf())
    assert set(names) == _actuated_joints_of_urdf()
    q = np.array([m.position for m in joints.messages])
    assert np.isfinite(q).all() and np.isfinite([m.effort for m in joints.messages]).all()
    assert np.ptp(q, axis=0).max() > 0.05, "the legs never moved"


def test_non_finite_wrench_is_ignored_and_counted(ros, nodes):
    joints = ros.subscribe(JointState, "joint_states")
    diagnostics = ros.subscribe(DiagnosticArray, "/diagnostics")
    proc = nodes.start("lipm_stabilizer", "stabilizer")
    pub = ros.publisher(WalkTarget, "walk_target", depth=400)
    wrench_pub = ros.publisher(WrenchStamped, "left_foot_wrench")
    assert ros.wait_for_subscriber(pub, timeout=30.0), proc.output()
    assert ros.wait_for_subscriber(wrench_pub)
    for k, msg in enumerate(_targets(100)):
        if k % 10 == 0:
            bad = WrenchStamped(header=Header(stamp=msg.header.stamp, frame_id="left_sole_link"))
            bad.wrench.force.z = math.nan
            wrench_pub.publish(bad)
        pub.publish(msg)
        ros.spin_for(0.004)
    assert ros.wait_for(lambda: len(joints) >= 100, timeout=10.0), proc.output()
    rejected = lambda: _diagnostic_value(diagnostics.messages, "rejected_wrench")  # noqa: E731
    # /diagnostics comes at 1 Hz. DDS may drop the first samples of a just-matched reliable
    # writer, so every bad message that arrived is counted, and none more than were sent.
    assert ros.wait_for(lambda: rejected() not in (None, "0"), timeout=5.0), rejected()
    ros.spin_for(1.2)
    assert 1 <= int(rejected()) <= 10
    assert np.isfinite([m.position + m.velocity + m.effort for m in joints.messages]).all()
    assert "rejected a left_foot_wrench message" in proc.output()


def test_malformed_walk_targets_are_not_answered_and_are_counted(ros, nodes):
    joints = ros.subscribe(JointState, "joint_states")
    diagnostics = ros.subscribe(DiagnosticArray, "/diagnostics")
    proc = nodes.start("lipm_stabilizer", "stabilizer")
    pub = ros.publisher(WalkTarget, "walk_target", depth=400)
    assert ros.wait_for_subscriber(pub, timeout=30.0), proc.output()
    targets = _targets(60)
    sent_bad = 0
    for k, msg in enumerate(targets):
        if k % 10 == 5:  # a truncated message, then one with a NaN CoM
            pub.publish(serialize_message(msg)[:40])
            msg.com.x = math.nan
            sent_bad += 2
        pub.publish(msg)
        ros.spin_for(0.004)
    stamp = lambda m: (m.header.stamp.sec, m.header.stamp.nanosec)  # noqa: E731
    good = [stamp(m) for m in targets if math.isfinite(m.com.x)]
    assert ros.wait_for(lambda: len(joints) >= len(good), timeout=10.0), proc.output()
    rejected = lambda: _diagnostic_value(diagnostics.messages, "rejected_targets")  # noqa: E731
    assert ros.wait_for(lambda: rejected() not in (None, "0"), timeout=5.0), rejected()
    ros.spin_for(1.2)
    assert 1 <= int(rejected()) <= sent_bad
    answered = [stamp(m) for m in joints.messages]
    assert set(answered) <= set(good) and len(answered) == len(set(answered))
    assert "rejected a walk_target" in proc.output()


def _diagnostic_levels(arrays: list[DiagnosticArray]) -> list[tuple[int, str]]:
    return [
        (int.from_bytes(status.level, "little") if isinstance(status.level, bytes)
         else int(status.level), status.message)
        for array in arrays for status in array.status if status.name.startswith("stabilizer")
    ]


def _send(ros, pub, targets: list[WalkTarget], at: dict[int, object]) -> None:
    """Publish the targets at about 200 Hz; ``at[k]()`` runs just before target k."""
    for k, msg in enumerate(targets):
        if k in at:
            at[k]()
        pub.publish(msg)
        ros.spin_for(0.004)


def test_implausible_sensor_messages_are_refused_by_reason(ros, nodes):
    """Finite wrenches near the largest double on both feet (they used to overflow the ZMP and
    turn every later output to NaN), an IMU in no frame and in an unknown one, and a leaning
    IMU stamped 11 days ahead: each refused and counted by its reason, the output finite and
    free of any correction."""
    joints = ros.subscribe(JointState, "joint_states")
    diagnostics = ros.subscribe(DiagnosticArray, "/diagnostics")
    proc = nodes.start("lipm_stabilizer", "stabilizer")
    pub = ros.publisher(WalkTarget, "walk_target", depth=400)
    imu = ros.publisher(Imu, "imu")
    wrenches = {side: ros.publisher(WrenchStamped, f"{side}_foot_wrench")
                for side in ("left", "right")}
    for p in (pub, imu, *wrenches.values()):
        assert ros.wait_for_subscriber(p, timeout=30.0), proc.output()
    targets = _targets(500)
    big = sys.float_info.max

    def huge_wrenches(stamp) -> None:
        for side, p in wrenches.items():
            msg = WrenchStamped(header=Header(stamp=stamp, frame_id=f"{side}_sole_link"))
            msg.wrench.force.z = 0.5 * big
            msg.wrench.torque.x = msg.wrench.torque.y = big
            p.publish(msg)

    def imu_in(frame: str, stamp) -> None:
        msg = Imu(header=Header(stamp=stamp, frame_id=frame))
        msg.orientation.y, msg.orientation.w = math.sin(0.04), math.cos(0.04)  # leaning 0.08 rad
        msg.linear_acceleration.z = 9.81
        imu.publish(msg)

    def eleven_days_ahead(stamp):
        return type(stamp)(sec=stamp.sec + 11 * 86400, nanosec=stamp.nanosec)

    at = {}
    for k in range(100, 400, 20):
        stamp = targets[k - 1].header.stamp
        at[k] = (lambda s=stamp: huge_wrenches(s)) if k < 200 else (
            (lambda s=stamp: imu_in("", s)) if k < 260 else (
                (lambda s=stamp: imu_in("no_such_link", s)) if k < 320 else
                (lambda s=stamp: imu_in("imu_link", eleven_days_ahead(s)))))
    _send(ros, pub, targets, at)
    assert ros.wait_for(lambda: len(joints) >= len(targets), timeout=10.0), proc.output()
    value = lambda key: _diagnostic_value(diagnostics.messages, key)  # noqa: E731
    assert ros.wait_for(lambda: value("rejected_imu_future_stamp") is not None, timeout=5.0), (
        proc.output())
    ros.spin_for(1.2)
    assert int(value("rejected_wrench_force") or 0) >= 2  # checked before the torque
    assert int(value("rejected_imu_frame")) >= 2
    assert int(value("rejected_imu_future_stamp")) >= 1
    assert value("inclination_correction") == str(np.zeros(2))
    assert value("com_offset") == str(np.zeros(2))
    values = np.array([m.position + m.velocity + m.effort for m in joints.messages])
    assert np.isfinite(values).all()
    assert "rejected an imu message: frame" in proc.output()


def test_a_failing_tick_is_reported_and_the_node_walks_on(ros):
    """The core's IK raising (as the compiled kernels can) and answering NaN, in a stabilizer
    node spun in this process: every target still gets a finite joint state, /diagnostics
    reports ERROR with the reason, and the node keeps walking."""
    import threading

    import rclpy
    from failing_tick import FailingTick
    from rclpy.executors import SingleThreadedExecutor

    from lipm_stabilizer.stabilizer_node import StabilizerNode

    joints = ros.subscribe(JointState, "joint_states")
    diagnostics = ros.subscribe(DiagnosticArray, "/diagnostics")
    rclpy.init()  # the node's own (default) context, its own participant
    errors: list[BaseException] = []
    try:
        node = StabilizerNode()
        core = node._core
        core._whole_body_kernel = FailingTick(core._whole_body_kernel, raise_on={100, 101},
                                              nan_on={200})
        executor = SingleThreadedExecutor()
        executor.add_node(node)

        def spin() -> None:
            try:
                while rclpy.ok():
                    executor.spin_once(timeout_sec=0.05)
            except BaseException as err:  # the node dying is what this test looks for
                errors.append(err)

        thread = threading.Thread(target=spin, daemon=True)
        thread.start()
        pub = ros.publisher(WalkTarget, "walk_target", depth=400)
        assert ros.wait_for_subscriber(pub, timeout=30.0)
        targets = _targets(400)
        _send(ros, pub, targets, {})
        assert ros.wait_for(lambda: len(joints) >= len(targets) or errors, timeout=10.0)
        assert not errors, errors
        assert ros.wait_for(
            lambda: any(level == 2 for level, _ in _diagnostic_levels(diagnostics.messages)),
            timeout=5.0,
        )
    finally:
        rclpy.shutdown()
        thread.join(timeout=5.0)
    assert len(joints) == len(targets)
    values = np.array([m.position + m.velocity + m.effort for m in joints.messages])
    assert np.isfinite(values).all()
    messages = [msg for level, msg in _diagnostic_levels(diagnostics.messages) if level == 2]
    assert any("singular base Jacobian" in m or "not finite" in m for m in messages), messages
    q = np.array([m.position for m in joints.messages])
    assert np.ptp(q[250:], axis=0).max() > 0.01, "the legs stopped after the faults"
