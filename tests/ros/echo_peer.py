"""A second process for message round trips: republish every message of one type unchanged.

Usage: python echo_peer.py <module.msg.Type> <in_topic> <out_topic>
"""

import importlib
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile


def main() -> None:
    module, _, type_name = sys.argv[1].rpartition(".")
    msg_type = getattr(importlib.import_module(module), type_name)
    rclpy.init()
    node = rclpy.create_node("echo_peer")
    pub = node.create_publisher(msg_type, sys.argv[3], QoSProfile(depth=10))
    node.create_subscription(msg_type, sys.argv[2], pub.publish, QoSProfile(depth=10))
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        if rclpy.ok():  # not the SIGINT shutdown interrupting a take (see lipm_common.node_main)
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
