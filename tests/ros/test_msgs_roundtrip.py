"""Every lipm_msgs type crosses two processes over DDS with all its fields intact."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from lipm_msgs.msg import Footstep, Footsteps, StepCommand, WalkTarget
from std_msgs.msg import Header

pytestmark = pytest.mark.ros

ECHO = Path(__file__).with_name("echo_peer.py")


def _pose(x: float, y: float, z: float, yaw: float) -> Pose:
    return Pose(
        position=Point(x=x, y=y, z=z),
        orientation=Quaternion(z=math.sin(yaw / 2), w=math.cos(yaw / 2)),
    )


def _footstep(index: int, side: int, x: float) -> Footstep:
    return Footstep(
        index=index, side=side, pose=_pose(x, 0.085, 0.0, 0.3), touchdown=Time(sec=12, nanosec=5)
    )


def _header() -> Header:
    return Header(stamp=Time(sec=1700000000, nanosec=123456789), frame_id="odom")


SAMPLES = {
    "StepCommand": StepCommand(
        header=_header(), walk=True, stride_x=0.25, stride_y=-0.05, turn=-0.34
    ),
    "Footstep": _footstep(7, Footstep.RIGHT, 1.25),
    "Footsteps": Footsteps(
        header=_header(),
        placed=[_footstep(0, Footstep.LEFT, 0.0), _footstep(1, Footstep.RIGHT, 0.2)],
        planned=[_footstep(2, Footstep.LEFT, 0.4)],
    ),
    "WalkTarget": WalkTarget(
        header=_header(),
        step_index=3,
        support=WalkTarget.SUPPORT_LEFT,
        phase=0.625,
        com=Point(x=0.31, y=0.02, z=0.85),
        com_velocity=Vector3(x=0.4, y=-0.1, z=0.0),
        com_acceleration=Vector3(x=0.5, y=-1.5, z=0.0),
        zmp=Point(x=0.3, y=0.085, z=0.0),
        left_foot=_pose(0.3, 0.085, 0.0, 0.1),
        right_foot=_pose(0.2, -0.085, 0.04, 0.0),
        base_orientation=Quaternion(z=math.sin(0.05), w=math.cos(0.05)),
        next_footstep=_footstep(4, Footstep.RIGHT, 0.5),
    ),
}


@pytest.mark.parametrize("type_name", sorted(SAMPLES))
def test_message_round_trip_between_processes(ros, tmp_path, type_name: str) -> None:
    sample = SAMPLES[type_name]
    msg_type = type(sample)
    received = ros.subscribe(msg_type, f"echo_out_{type_name}")
    pub = ros.publisher(msg_type, f"echo_in_{type_name}")
    log = (tmp_path / "echo.log").open("wb")
    peer = subprocess.Popen(
        [
            sys.executable,
            str(ECHO),
            f"lipm_msgs.msg.{type_name}",
            pub.topic_name,
            f"echo_out_{type_name}",
        ],
        env=dict(os.environ),
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        assert ros.wait_for_subscriber(pub), "echo peer never subscribed"
        assert ros.wait_for_publisher(f"echo_out_{type_name}")
        # Publish until the echo arrives: discovery of the reverse path may lag a little.
        assert ros.wait_for(lambda: pub.publish(sample) or len(received) > 0, timeout=10.0)
        echoed = received.messages[0]
        assert echoed == sample  # rosidl messages compare field by field
        assert echoed is not sample
    finally:
        os.killpg(peer.pid, signal.SIGINT)
        try:
            peer.wait(5)
        except subprocess.TimeoutExpired:
            os.killpg(peer.pid, signal.SIGKILL)
        log.close()
    assert peer.returncode == 0, (tmp_path / "echo.log").read_text()
