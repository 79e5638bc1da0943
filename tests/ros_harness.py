"""Start node executables as subprocesses and talk to them from the test, through ROS.

Every process gets the test run's own ``ROS_DOMAIN_ID`` with discovery on this machine only
(``lipm_bringup.dds``, set by ``conftest``), so parallel runs on one machine never see each
other; waits poll the ROS graph instead of sleeping blindly; ``NodeProcesses.stop_all`` ends
exactly the processes this harness started, by PID (and their process groups).
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile

REPO = Path(__file__).resolve().parents[1]
INSTALL = REPO / "install"


def executable(package: str, name: str) -> Path:
    """The console script that ``ros2 run <package> <name>`` would execute."""
    return INSTALL / package / "lib" / package / name


def wait_until(predicate: Callable[[], bool], timeout: float, poll: Callable[[], None]) -> bool:
    """Call ``poll`` until ``predicate`` holds or ``timeout`` seconds pass; return the outcome."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        poll()
    return predicate()


@dataclass
class NodeProcess:
    """One started executable, its output captured in a log file."""

    argv: list[str]
    popen: subprocess.Popen[bytes]
    log_path: Path

    def output(self) -> str:
        return self.log_path.read_text(errors="replace")

    def signal(self, sig: int) -> None:
        if self.popen.poll() is None:
            os.killpg(self.popen.pid, sig)

    def wait(self, timeout: float) -> int | None:
        try:
            return self.popen.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None


@dataclass
class NodeProcesses:
    """The processes one test started; ``stop_all`` runs in the fixture's teardown."""

    env: dict[str, str]
    log_dir: Path
    started: list[NodeProcess] = field(default_factory=list)

    def start(
        self, package: str, name: str, *args: str, ros_args: tuple[str, ...] = ()
    ) -> NodeProcess:
        argv = [str(executable(package, name)), *args]
        if ros_args:
            argv += ["--ros-args", *ros_args]
        log_path = self.log_dir / f"{name}-{len(self.started)}.log"
        with log_path.open("wb") as log:
            popen = subprocess.Popen(
                argv, env=self.env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
            )
        proc = NodeProcess(argv, popen, log_path)
        self.started.append(proc)
        return proc

    def stop_all(self) -> None:
        for proc in self.started:
            proc.signal(signal.SIGINT)
        for proc in self.started:
            if proc.wait(5.0) is None:
                proc.signal(signal.SIGKILL)
                proc.wait(5.0)


@dataclass
class Received:
    """Messages of one subscription, with the monotonic time each one arrived."""

    messages: list[Any] = field(default_factory=list)
    arrivals: list[float] = field(default_factory=list)
    subscription: Any = None

    def matched(self) -> int:
        """How many publishers this subscription has matched (discovery is per direction: the
        graph may show a publisher whose samples do not reach us yet)."""
        return self.subscription.get_publisher_count()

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

        received.subscription = self.node.create_subscription(
            msg_type, topic, on_message, QoSProfile(depth=depth))
        return received

    def publisher(self, msg_type: Any, topic: str, depth: int = 10) -> Any:
        return self.node.create_publisher(msg_type, topic, QoSProfile(depth=depth))


@contextmanager
def probe(name: str) -> Iterator[RosProbe]:
    """A node ``name`` in an rclpy context of its own, spun by its own executor."""
    import rclpy

    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node(name, context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        yield RosProbe(node, executor)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
