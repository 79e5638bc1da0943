"""Where the stabilizer's walk_target -> joint_states latency goes, message by message.

Run: python bench/stabilizer_latency_breakdown.py [--seconds S] [--cached-core]

The same probes as ``bench_stabilizer_node.py`` (a WalkTarget publisher and a joint_states
recorder, separate processes), but the ``StabilizerNode`` runs in this process, so that each
message's way can be timed (CLOCK_REALTIME, the clock Fast DDS stamps with): from the
publisher's ``publish`` to the node's callback, the conversion of the message into a target,
the core (feedback + IK + feed-forward), the JointState's fill and ``publish``, its delivery to
the recorder's DDS reader and on to the recorder's Python callback. ``--cached-core`` replaces
the core by its first output: what the path costs without any computation. Not part of
``make bench``; figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bench_common import isolated_ros_env, machine_note, probe_argv, start_recorder
from bench_stabilizer_node import WARMUP

SEGMENTS = (
    "publish -> node callback",
    "conversion to a target",
    "core",
    "JointState fill",
    "JointState publish",
    "publish end -> recorder's reader",
    "recorder's reader -> its callback",
    "total, to the recorder's reader",
)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=15.0)
    parser.add_argument("--cached-core", action="store_true")
    args = parser.parse_args()
    env = isolated_ros_env()
    os.environ.update(env)  # this process's node joins the probes' domain
    import rclpy
    from lipm_msgs.msg import WalkTarget
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile

    from lipm_common import cdr
    from lipm_common.node_main import make_events_executor
    from lipm_stabilizer.stabilizer_node import StabilizerNode

    rclpy.init()
    node = StabilizerNode()
    for sub in list(node.subscriptions):  # re-subscribed below, with the callback timed
        if sub.topic_name == "/walk_target":
            node.destroy_subscription(sub)
    row: dict[str, int] = {}
    rows: list[dict[str, int]] = []
    publish, update = node._pub_command.publish, node._core.update
    cached = []

    def timed_update(target):
        row["core"] = time.time_ns()
        if not args.cached_core:
            out = update(target)
        else:
            cached[:] = cached or [update(target)]
            out = cached[0]
        row["core_end"] = time.time_ns()
        return out

    def timed_publish(msg) -> None:
        row["publish"] = time.time_ns()
        publish(msg)
        row["publish_end"] = time.time_ns()

    def on_target(data: bytes) -> None:
        row.clear()
        row["callback"] = time.time_ns()
        node._on_target(data)
        sec, nanosec = cdr.header_stamp(data)
        row["stamp"] = sec * 1_000_000_000 + nanosec
        rows.append(dict(row))

    node._core.update = timed_update
    node._pub_command.publish = timed_publish
    node.create_subscription(
        WalkTarget, "walk_target", on_target, QoSProfile(depth=100), raw=True
    )
    log_dir = Path(tempfile.mkdtemp(prefix="stabilizer_latency_"))
    sent_path, recv_path = log_dir / "sent.json", log_dir / "joint_states.json"
    recorder = start_recorder("joint_states", recv_path, "stabilizer", env, args.seconds + 120.0)
    publisher = None
    try:
        publisher = subprocess.Popen(
            probe_argv("publish-targets", str(sent_path), "--seconds", str(WARMUP + args.seconds)),
            env=env,
        )
        executor = make_events_executor() or SingleThreadedExecutor()  # as the node's main
        executor.add_node(node)
        while publisher.poll() is None:
            executor.spin_once(timeout_sec=0.1)
        recorder.wait(30.0)
    finally:
        for proc in (publisher, recorder):
            if proc is not None and proc.poll() is None:
                proc.terminate()
                proc.wait(20.0)
        node.destroy_node()
        rclpy.try_shutdown()
    sent, recv = json.loads(sent_path.read_text()), json.loads(recv_path.read_text())
    published = dict(zip(sent["stamp_ns"], sent["publish_real_ns"], strict=True))
    reader = dict(zip(recv["stamp_ns"], recv["received_real_ns"], strict=True))
    callback = dict(zip(recv["stamp_ns"], recv["arrival_real_ns"], strict=True))
    start = sent["publish_real_ns"][0] + WARMUP * 1e9
    values: dict[str, list[int]] = {name: [] for name in SEGMENTS}
    for r in rows:
        s = r["stamp"]
        if s not in published or s not in reader or published[s] < start:
            continue
        ends = (r["callback"], r["core"], r["core_end"], r["publish"], r["publish_end"],
                reader[s], callback[s])
        begins = (published[s], *ends[:-1])
        for name, begin, end in zip(SEGMENTS, begins, ends, strict=False):
            values[name].append(end - begin)
        values[SEGMENTS[-1]].append(reader[s] - published[s])
    label = " (core replaced by a cached output)" if args.cached_core else ""
    print(f"stabilizer latency, message by message{label}: "
          f"{len(values[SEGMENTS[-1]])} messages after {WARMUP:g} s")
    print(f"  {machine_note()}")
    for name in SEGMENTS:
        v = np.array(values[name]) * 1e-3
        print(f"  {name:34s} p50 {np.median(v):6.0f}  p90 {np.percentile(v, 90):6.0f}  "
              f"p99 {np.percentile(v, 99):6.0f} us")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
