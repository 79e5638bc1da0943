"""The shipped launch file walks the paper's scenario (launch_testing).

``ros2 launch lipm_bringup walk.launch.py scenario:=paper_experiment``, with the viewers and the
joy driver left out (robot_state_publisher, rviz2 and joy are not installed here; the launch
file goes on without them): the walk graph walks the section 4.3 experiment, forward, turning
right, then backward, and comes to rest; every walk target gets its joint command; every node
stops cleanly. Skipped where ROS 2's launch_testing is not installed.
"""

from __future__ import annotations

import math
import time
import unittest
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("launch_testing")

import launch_testing.actions
import launch_testing.asserts
import rclpy
from launch import LaunchDescription
from launch.actions import IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
from lipm_msgs.msg import Footsteps, WalkTarget
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState

from lipm_analysis.bag_io import Foothold
from lipm_analysis.walk_summary import shape, steps
from lipm_common.sides import Side, Support
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.rotation import heading
from ros_harness import INSTALL

pytestmark = pytest.mark.ros

LAUNCH_FILE = INSTALL / "lipm_bringup" / "share" / "lipm_bringup" / "launch" / "walk.launch.py"
ARGUMENTS = {"scenario": "paper_experiment", "use_joy": "false", "use_rviz": "false",
             "use_robot_state_publisher": "false"}
PLAYED = 60.0  # [s] bound on the scenario's 19 s played, the start and the rest after it


@pytest.mark.launch_test
def generate_test_description() -> LaunchDescription:
    assert Path(LAUNCH_FILE).is_file(), "make build installs the launch file"
    walk = IncludeLaunchDescription(PythonLaunchDescriptionSource(str(LAUNCH_FILE)),
                                    launch_arguments=ARGUMENTS.items())
    return LaunchDescription([walk, launch_testing.actions.ReadyToTest()])


def _footholds(msg: Footsteps) -> dict[int, Foothold]:
    out = {}
    for f in (*msg.placed, *msg.planned):
        o = f.pose.orientation
        yaw = float(heading([o.x, o.y, o.z, o.w]))
        position = np.array((f.pose.position.x, f.pose.position.y, f.pose.position.z))
        out[f.index] = Foothold(f.index, Side(f.side), position, yaw, 0.0, 0.0)
    return out


class TestPaperScenario(unittest.TestCase):
    def test_the_graph_walks_the_paper_scenario(self) -> None:
        rclpy.init()
        node = rclpy.create_node("walk_launch_probe")
        targets: list[WalkTarget] = []
        joints: list[JointState] = []
        footholds: dict[int, Foothold] = {}
        qos = QoSProfile(depth=1000)
        node.create_subscription(WalkTarget, "walk_target", targets.append, qos)
        node.create_subscription(JointState, "joint_states", joints.append, qos)
        node.create_subscription(Footsteps, "footsteps",
                                 lambda m: footholds.update(_footholds(m)), qos)
        try:
            deadline = time.monotonic() + PLAYED

            def walked_and_rests() -> bool:
                last = targets[-40:]
                return len(footholds) > 0 and len(last) == 40 and all(
                    t.support == Support.DOUBLE and t.phase == 0.0 for t in last
                ) and targets[-1].step_index > 0

            while time.monotonic() < deadline and not walked_and_rests():
                rclpy.spin_once(node, timeout_sec=0.1)
            self.assertTrue(walked_and_rests(), f"{len(targets)} targets, {len(footholds)} "
                            "footholds: the walk did not come to rest")
        finally:
            node.destroy_node()
            rclpy.shutdown()
        placed = [footholds[k] for k in sorted(footholds)]
        self.assertEqual([f.index for f in placed], list(range(len(placed))))
        half = 0.5 * WalkParams.defaults().step_width  # the walk starts about the odom origin
        start = (Foothold(-1, Side.LEFT, np.array((0.0, half, 0.0)), 0.0, 0.0, 0.0),
                 Foothold(-1, Side.RIGHT, np.array((0.0, -half, 0.0)), 0.0, 0.0, 0.0))
        kinds = [kind for kind, _, _ in shape(steps(tuple(placed), start))]
        # Section 4.3: forward, then turning right, then backward (in place at the ends).
        walked = [k for k in kinds if k != "in place"]
        self.assertEqual(walked[0], "forward", kinds)
        self.assertIn("turn right", walked, kinds)
        self.assertEqual(walked[-1], "backward", kinds)
        self.assertLess(walked.index("turn right"), len(walked) - 1 - walked[::-1].index(
            "backward"), kinds)
        # Once up, the stabilizer answers every walk target (the last ones may be on their way).
        answered = {(j.header.stamp.sec, j.header.stamp.nanosec) for j in joints}
        first = min(answered)
        stamps = {(t.header.stamp.sec, t.header.stamp.nanosec) for t in targets}
        missing = {s for s in stamps if s >= first} - answered
        self.assertLessEqual(len(missing), 2, "walk targets without their joint command")
        self.assertTrue(all(math.isfinite(v) for j in joints for v in j.position))


@launch_testing.post_shutdown_test()
class TestShutdown(unittest.TestCase):
    def test_every_node_stops_cleanly(self, proc_info) -> None:
        launch_testing.asserts.assertExitCodes(proc_info)
