"""simulator through ROS: /clock on the publishing period and never ahead of real_time_factor,
sensors in the stabilizer's frames, a joint_command moves the robot, a bad one is rejected and
counted."""

from __future__ import annotations

import itertools
import time

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState

pytestmark = [pytest.mark.ros, pytest.mark.sim]


RTF = 0.5


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def test_clock_sensors_and_commands(ros, nodes):
    clock = ros.subscribe(Clock, "/clock")
    joints = ros.subscribe(JointState, "joint_states")
    imu = ros.subscribe(Imu, "imu")
    wrenches = {s: ros.subscribe(WrenchStamped, f"{s}_foot_wrench") for s in ("left", "right")}
    diagnostics = ros.subscribe(DiagnosticArray, "/diagnostics")
    launched = time.monotonic()
    proc = nodes.start("lipm_sim", "simulator", ros_args=("-p", f"real_time_factor:={RTF}"))
    assert ros.wait_for(lambda: len(clock) >= 20, timeout=30.0), proc.output()
    clock.clear()
    ros.spin_for(1.0)
    ticks = [_seconds(m.clock) for m in clock.messages]
    assert all(abs(b - a - 0.005) < 1e-6 for a, b in itertools.pairwise(ticks))
    # Paced on the wall clock from its start: never ahead of it (late is allowed: a slow machine).
    assert ticks[-1] <= RTF * (time.monotonic() - launched) + 0.005

    assert imu.messages[-1].header.frame_id == "imu_link"
    weight = 0.0
    for side, sub in wrenches.items():
        msg = sub.messages[-1]
        assert msg.header.frame_id == f"{side}_sole_link"
        weight += msg.wrench.force.z
    assert 850.0 < weight < 920.0  # Talos's 90.27 kg standing in half sitting

    names = list(joints.messages[-1].name)
    command = ros.publisher(JointState, "joint_command")
    assert ros.wait_for_subscriber(command, timeout=10.0)
    index = names.index("arm_left_4_joint")
    target = list(joints.messages[-1].position)
    target[index] -= 0.3
    command.publish(JointState(name=names, position=target))
    command.publish(JointState(name=["no_such_joint"], position=[0.0]))
    moved = lambda: abs(joints.messages[-1].position[index] - target[index]) < 0.05  # noqa: E731
    assert ros.wait_for(moved, timeout=5.0), proc.output()

    def rejected() -> bool:
        values = {kv.key: kv.value for a in diagnostics.messages for s in a.status
                  for kv in s.values if s.name.startswith("simulator")}
        return values.get("rejected_commands") == "1"

    assert ros.wait_for(rejected, timeout=5.0), proc.output()
    assert proc.popen.poll() is None
