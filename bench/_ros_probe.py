"""The separate measuring processes of the node benchmarks (started by bench_*_node.py).

    python bench/_ros_probe.py record TOPIC OUT.json --node NAME [--until-idle S] [--timeout S]
    python bench/_ros_probe.py publish-targets OUT.json --seconds S [--rate HZ]

``record`` subscribes TOPIC (any message with a std_msgs/Header first) raw and, for every
message, stores its arrival time in the probe's callback (CLOCK_MONOTONIC and CLOCK_REALTIME,
ns), the middleware's reception time (rmw ``received_timestamp``: when Fast DDS delivered it to
this process's reader, CLOCK_REALTIME, before this process's executor saw it) and its header
stamp read straight from the CDR bytes (no Python deserialisation, so the probe adds little of
its own to what it measures). It subscribes TOPIC best effort, as a 200 Hz consumer would: a
reliable reader that has just joined can hold a burst of messages back for a long while
(in-order delivery waits on the repair of a sample lost while matching), which would be measured as
the node's latency; best effort counts a lost message as missing instead. It also keeps the
``/diagnostics`` statuses of node NAME and the arrival times of ``step_command`` (when the walk
was commanded). It writes everything to OUT.json when it stops: SIGINT/SIGTERM, ``--until-idle``
seconds without a TOPIC message once some came, or ``--timeout``.

``publish-targets`` publishes WalkTargets of a walk from the walk generator core (strides and
turn varying every step), filled as the walk generator node fills them and serialised by rclpy
beforehand, at ``--rate`` on an absolute schedule, stamp k = origin + k / rate, and writes
(stamp, CLOCK_MONOTONIC and CLOCK_REALTIME just before ``publish``) per message to OUT.json.
CLOCK_MONOTONIC is one clock for all processes of the machine, so the two logs can be joined.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from lipm_walk_gen.pattern import PatternSample


def _stamp_ns(data: bytes) -> int:
    """Header stamp [ns] of a plain little-endian CDR message (what the nodes publish)."""
    from lipm_common import cdr

    sec, nanosec = cdr.header_stamp(data)
    return sec * 1_000_000_000 + nanosec


def _message_type(topic: str) -> type:
    if topic == "joint_states":
        from sensor_msgs.msg import JointState

        return JointState
    from lipm_msgs.msg import WalkTarget

    return WalkTarget


def record(args: argparse.Namespace) -> int:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from lipm_msgs.msg import StepCommand
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    rclpy.init()
    node = rclpy.create_node(f"bench_probe_{args.topic}")
    # One executor for the whole run: rclpy.spin_once(node) adds and removes the node (and
    # rebuilds its wait set) on every call, which delayed each arrival by a few hundred us.
    # Not the EventsExecutor (as the stabilizer spins): here it delivered no raw message with
    # its info to the two-argument callback below.
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    mono: list[int] = []
    real: list[int] = []
    stamps: list[int] = []
    diagnostics: list[dict[str, object]] = []
    commands: list[int] = []
    received: list[int] = []

    def on_message(data: bytes, info: dict[str, int]) -> None:  # info: rmw's message info
        mono.append(time.monotonic_ns())
        real.append(time.time_ns())
        received.append(info["received_timestamp"])
        stamps.append(_stamp_ns(data))

    def on_diagnostics(msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name.startswith(args.node):
                values = {kv.key: kv.value for kv in status.values}
                diagnostics.append({"arrival_ns": time.monotonic_ns(), "values": values})

    def on_command(msg: StepCommand) -> None:
        if msg.walk:
            commands.append(time.monotonic_ns())

    node.create_subscription(
        _message_type(args.topic), args.topic, on_message,
        QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT), raw=True
    )
    node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, QoSProfile(depth=50))
    node.create_subscription(StepCommand, "step_command", on_command, QoSProfile(depth=50))
    stop = {"now": False}

    def on_signal(signum: int, frame: object) -> None:
        stop["now"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    deadline = time.monotonic() + args.timeout
    print("READY", flush=True)
    try:
        while not stop["now"] and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            if args.until_idle and mono and time.monotonic_ns() - mono[-1] > args.until_idle * 1e9:
                break
    finally:
        Path(args.out).write_text(
            json.dumps(
                {
                    "topic": args.topic,
                    "arrival_mono_ns": mono,
                    "arrival_real_ns": real,
                    "received_real_ns": received,
                    "stamp_ns": stamps,
                    "diagnostics": diagnostics,
                    "walk_commands_mono_ns": commands,
                }
            )
        )
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def _walk_samples(seconds: float, rate: float) -> list[PatternSample]:
    """Samples of a continuous walk from the core: a new command every step, never stopping."""
    from lipm_common.step_command import StepCommand
    from lipm_walk_gen.generator import WalkGenerator
    from lipm_walk_gen.params import WalkParams

    params = WalkParams.defaults().replace(rate=rate)
    gen = WalkGenerator(params)
    samples: list[PatternSample] = []
    last = -1
    for k in range(int(seconds * rate) + 1):
        t = k / rate
        step = int(t / params.step_period)
        if step != last:
            last = step
            gen.set_command(StepCommand(
                True, 0.15 + 0.1 * math.sin(0.3 * step), 0.03 * math.cos(0.7 * step),
                0.2 * math.sin(0.45 * step),
            ))
        samples.append(gen.sample(t))
    return samples


def publish_targets(args: argparse.Namespace) -> int:
    import rclpy
    from lipm_msgs.msg import WalkTarget
    from rclpy.qos import QoSProfile
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Header

    from lipm_walk_gen.messages import fill_walk_target, pattern_stamp

    samples = _walk_samples(args.seconds, args.rate)
    rclpy.init()
    node = rclpy.create_node("bench_target_publisher")
    pub = node.create_publisher(WalkTarget, "walk_target", QoSProfile(depth=10))
    deadline = time.monotonic() + 30.0
    while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    if pub.get_subscription_count() == 0:
        print("no subscriber on walk_target", file=sys.stderr)
        return 1
    time.sleep(0.5)  # let discovery settle on both sides
    origin = time.time_ns()
    # serialised beforehand (the bytes rclpy would publish): each publish then costs the same,
    # which keeps the schedule exact
    messages = [serialize_message(fill_walk_target(
        WalkTarget(), Header(stamp=pattern_stamp(origin, s.t), frame_id="odom"), s, origin))
        for s in samples]
    stamps = [origin + round(s.t * 1e9) for s in samples]
    sent: list[int] = []
    sent_real: list[int] = []
    period_ns = round(1e9 / args.rate)
    start = time.monotonic_ns() + 10_000_000
    for k, msg in enumerate(messages):
        wait = start + k * period_ns - time.monotonic_ns()
        if wait > 0:
            time.sleep(wait * 1e-9)
        sent.append(time.monotonic_ns())
        sent_real.append(time.time_ns())
        pub.publish(msg)
    Path(args.out).write_text(json.dumps({"stamp_ns": stamps, "publish_mono_ns": sent,
                                          "publish_real_ns": sent_real, "period_ns": period_ns}))
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rec = sub.add_parser("record")
    rec.add_argument("topic")
    rec.add_argument("out")
    rec.add_argument("--node", required=True)
    rec.add_argument("--until-idle", type=float, default=0.0)
    rec.add_argument("--timeout", type=float, default=600.0)
    pub = sub.add_parser("publish-targets")
    pub.add_argument("out")
    pub.add_argument("--seconds", type=float, required=True)
    pub.add_argument("--rate", type=float, default=200.0)
    args = parser.parse_args()
    return record(args) if args.command == "record" else publish_targets(args)


if __name__ == "__main__":
    raise SystemExit(main())
