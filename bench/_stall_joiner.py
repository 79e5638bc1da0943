"""A ROS process joining the domain for ``reliability.py join-stall``.

    python bench/_stall_joiner.py SECONDS

An rclpy node subscribing joint_states with the default (reliable) QoS, as a user's node
would, for SECONDS, then gone; it prints how many it received (whether it matched at all).
Reliable and matched, so the stabilizer sends to it: under Fast DDS's shared-memory transport
that first send opens and checks this process's port, the check that stalls the stabilizer's
publish().
"""

from __future__ import annotations

import os
import sys
import time

import rclpy
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState


def main() -> int:
    seconds = float(sys.argv[1])
    rclpy.init()
    node = rclpy.create_node(f"stall_joiner_{os.getpid()}")
    received = 0

    def on_message(_data: bytes) -> None:
        nonlocal received
        received += 1

    node.create_subscription(JointState, "joint_states", on_message, QoSProfile(depth=10),
                             raw=True)  # raw: no Python decoding
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    print(f"joint_states received: {received}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
