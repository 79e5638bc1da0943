"""The one ``main`` of every executable: start rclpy, spin a node, stop cleanly.

SIGINT and SIGTERM shut the context down (rclpy's own signal handlers); spinning then ends
with ``ExternalShutdownException`` or ``KeyboardInterrupt`` (or, when the shutdown lands inside
rclpy, another exception raised while rclpy is no longer ok), which is a normal stop: exit 0, no
traceback. An invalid parameter at start-up is reported in one line and exits 2.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

import rclpy
import rclpy.logging
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from lipm_common.ros_params import ParameterError


def run(make_node: Callable[[], Node], name: str) -> int:
    """Create the node with ``make_node`` and spin it until shutdown; return the exit code."""
    rclpy.init(args=sys.argv)
    # The executor first: a signal during the node's construction then finds it complete.
    executor = SingleThreadedExecutor()
    node: Node | None = None
    code = 0
    try:
        node = make_node()
        executor.add_node(node)
        executor.spin()
    except ParameterError as err:
        rclpy.logging.get_logger(name).fatal(str(err))
        code = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # A signal's shutdown can land inside rclpy (a message being taken, the node being
        # created) and surface as another exception. That is still a requested stop.
        if rclpy.ok():
            raise
    finally:
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code
