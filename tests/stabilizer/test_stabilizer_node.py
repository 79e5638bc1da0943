"""stabilizer through ROS: one JointState per WalkTarget, URDF joint names, bad sensors ignored."""

from __future__ import annotations

import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from lipm_msgs.msg import WalkTarget
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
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
