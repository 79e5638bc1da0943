"""Fixtures for tests that go through ROS: an isolated domain, started nodes, a probe node."""

from __future__ import annotations

import os
import time
import uuid
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

# One DDS domain per test run, discovery on this machine only: set before rclpy starts so the
# test process and every node it starts share it, and no other run on the machine sees them.
os.environ["ROS_DOMAIN_ID"] = str(100 + os.getpid() % 100)
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile

from ros_harness import NodeProcesses, wait_until


@dataclass
class Received:
    """Messages of one subscription, with the monotonic time each one arrived."""

    messages: list[Any] = field(default_factory=list)
    arrivals: list[float] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.messages)

    def clear(self) -> None:
        self.messages.clear()
        self.arrivals.clear()


class RosProbe:
    """The test's own node: publish, subscribe, and wait on the ROS graph."""

    def __init__(self, node: Node, executor: SingleThreadedExecutor) -> None:
        self.node = node
        self.executor = executor

    def spin_for(self, seconds: float) -> None:
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            self.executor.spin_once(timeout_sec=min(left, 0.05))

    def poll(self) -> None:
        self.executor.spin_once(timeout_sec=0.02)

    def wait_for(self, predicate: Any, timeout: float = 10.0) -> bool:
        return wait_until(predicate, timeout, self.poll)

    def wait_for_node(self, name: str, timeout: float = 15.0) -> bool:
        return self.wait_for(lambda: name in self.node.get_node_names(), timeout)

    def wait_for_subscriber(self, publisher: Any, timeout: float = 15.0) -> bool:
        return self.wait_for(lambda: publisher.get_subscription_count() > 0, timeout)

    def wait_for_publisher(self, topic: str, timeout: float = 15.0) -> bool:
        return self.wait_for(lambda: self.node.count_publishers(topic) > 0, timeout)

    def subscribe(self, msg_type: Any, topic: str, depth: int = 1000) -> Received:
        received = Received()

        def on_message(msg: Any) -> None:
            received.messages.append(msg)
            received.arrivals.append(time.monotonic())

        self.node.create_subscription(msg_type, topic, on_message, QoSProfile(depth=depth))
        return received

    def publisher(self, msg_type: Any, topic: str, depth: int = 10) -> Any:
        return self.node.create_publisher(msg_type, topic, QoSProfile(depth=depth))


@pytest.fixture
def ros() -> Iterator[RosProbe]:
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node(f"test_probe_{uuid.uuid4().hex[:8]}", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        yield RosProbe(node, executor)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


@pytest.fixture
def nodes(tmp_path: Path) -> Iterator[NodeProcesses]:
    """Start executables; whatever a test started is stopped when it ends, pass or fail."""
    started = NodeProcesses(env=dict(os.environ), log_dir=tmp_path)
    try:
        yield started
    finally:
        started.stop_all()
