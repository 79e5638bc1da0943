"""A second process for message round trips: republish every message of one type unchanged.

It runs through ``lipm_common.node_main.run``, as our executables do, so that a SIGINT that
lands inside a take stops it cleanly (exit 0) like them.

Usage: python echo_peer.py <module.msg.Type> <in_topic> <out_topic>
"""

import importlib
import sys

from rclpy.node import Node
from rclpy.qos import QoSProfile

from lipm_common.node_main import run


def echo_node() -> Node:
    module, _, type_name = sys.argv[1].rpartition(".")
    msg_type = getattr(importlib.import_module(module), type_name)
    node = Node("echo_peer")
    pub = node.create_publisher(msg_type, sys.argv[3], QoSProfile(depth=10))
    node.create_subscription(msg_type, sys.argv[2], pub.publish, QoSProfile(depth=10))
    return node


if __name__ == "__main__":
    sys.exit(run(echo_node, "echo_peer"))
