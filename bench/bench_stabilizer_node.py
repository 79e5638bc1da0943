"""stabilizer node: end-to-end latency from walk_target to joint_states, one for one.

Run: python bench/bench_stabilizer_node.py [seconds] [--runs N]   (default 60 s, or
BENCH_SECONDS; N runs one after the other, each with a node of its own, default 1)

Starts the installed ``stabilizer`` (its config file) in a ROS domain of its own. A separate
publisher process (``_ros_probe.py publish-targets``) sends WalkTargets of a continuous walk
from the walk generator core at 200 Hz on an absolute schedule and logs when it published each
stamp; a separate recorder process (``_ros_probe.py record joint_states``) logs when each
JointState arrived and its stamp (read from the raw message). Matched by stamp, latency =
arrival - publish: the WalkTarget's serialisation and transport, the node's conversion,
feedback + IK + inverse dynamics, the JointState's publication and transport back. Two
arrivals: in the probe's Python callback (CLOCK_MONOTONIC, one clock for every process of the
machine; it includes the probe's own executor), and at the probe's DDS reader (the rmw
``received_timestamp``, against the publish time on CLOCK_REALTIME, which Fast DDS stamps
with): what any subscriber, C++ or Python, gets before its own executor. The first 4 s are
reported apart, as start-up: the first tick solves from the reference posture, and readers
that have just matched are still settling (see ``_ros_probe.py``, which reads best effort for
that reason). Also reported: JointStates
missing, and the node's own compute time from its ``/diagnostics`` (p50/p99/max per 1 s
window). Figures depend on the machine and its load; they are reported, never asserted.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bench_common import (
    REPO,
    bench_seconds,
    compute_summary,
    emit_summary,
    isolated_ros_env,
    machine_note,
    ms_line,
    percentiles,
    probe_argv,
    start_recorder,
)

sys.path.insert(0, str(REPO / "tests"))
from ros_harness import NodeProcesses

ENV = isolated_ros_env()
WARMUP = 4.0  # [s] of start-up, reported apart (see the module docstring)
CONFIG = REPO / "src" / "lipm_stabilizer" / "config" / "stabilizer.yaml"


def analyse(sent: dict, received: dict) -> dict:
    published = dict(zip(sent["stamp_ns"], sent["publish_mono_ns"], strict=True))
    first = sent["publish_mono_ns"][0] + WARMUP * 1e9
    counted = {s for s, t in published.items() if t >= first}
    published_real = dict(zip(sent["stamp_ns"], sent["publish_real_ns"], strict=True))
    arrivals: dict[int, tuple[int, int]] = {}
    for stamp, t, t_rmw in zip(
        received["stamp_ns"], received["arrival_mono_ns"], received["received_real_ns"],
        strict=True,
    ):
        arrivals.setdefault(stamp, (t, t_rmw))
    matched = [s for s in counted if s in arrivals]
    latency = np.array([arrivals[s][0] - published[s] for s in matched]) * 1e-6
    startup = [
        arrivals[s][0] - published[s] for s in published if s not in counted and s in arrivals
    ]
    delivered = np.array([arrivals[s][1] - published_real[s] for s in matched]) * 1e-6
    pub_times = np.array(sorted(published[s] for s in counted))
    span = (pub_times[-1] - pub_times[0]) * 1e-9
    out = {
        "seconds": span,
        "targets": len(counted),
        "joint_states": int(latency.size),
        "missing": len(counted) - int(latency.size),
        "publish_rate_hz": (pub_times.size - 1) / span,
        "publish_jitter_ms": percentiles(
            np.abs(np.diff(pub_times) * 1e-6 - sent["period_ns"] * 1e-6)
        ),
        "latency_ms": percentiles(latency),
        "latency_over_2ms": int(np.sum(latency > 2.0)),
        "delivered_ms": percentiles(delivered),
        "delivered_over_2ms": int(np.sum(delivered > 2.0)),
        "startup_max_ms": max(startup, default=float("nan")) * 1e-6,
    }
    windows = [
        d["values"] for d in received["diagnostics"]
        if first + 1e9 <= d["arrival_ns"] <= pub_times[-1] + 0.5e9
    ]
    if windows:
        out["diag_windows"] = len(windows)
        out["compute_us"] = compute_summary(windows)
    return out


def report(r: dict) -> None:
    ms = ms_line
    print(f"stabilizer node: walk_target -> joint_states over {r['seconds']:.1f} s, "
          "WalkTargets at 200 Hz from separate processes")
    print(f"  {machine_note()}")
    print(f"  targets published         {r['targets']} ({r['publish_rate_hz']:.2f} Hz; "
          f"schedule jitter {ms(r['publish_jitter_ms'])})")
    print(f"  joint_states matched      {r['joint_states']} ({r['missing']} missing)")
    print(f"  latency to the probe's callback      {ms(r['latency_ms'])}  "
          f"({r['latency_over_2ms']} above 2 ms)")
    print(f"  latency to the probe's DDS reader    {ms(r['delivered_ms'])}  "
          f"({r['delivered_over_2ms']} above 2 ms)")
    print(f"  start-up ({WARMUP:g} s, left out above): latency max {r['startup_max_ms']:.1f} ms")
    if "compute_us" in r:
        c = r["compute_us"]
        print(f"  node compute per target   p50 {c['p50']:6.1f} us  p99 {c['p99']:6.1f} us "
              f"(median of {r['diag_windows']} 1 s windows; worst window "
              f"{c['p99_worst_window']:.1f})  max {c['max']:.1f} us")


def run(seconds: float) -> dict | None:
    """One run: a fresh node and probes; the analysis, or None when a probe wrote nothing."""
    log_dir = Path(tempfile.mkdtemp(prefix="bench_stabilizer_node_"))
    sent_path, recv_path = log_dir / "sent.json", log_dir / "joint_states.json"
    nodes = NodeProcesses(env=ENV, log_dir=log_dir)
    recorder = None
    try:
        nodes.start("lipm_stabilizer", "stabilizer", ros_args=("--params-file", str(CONFIG)))
        recorder = start_recorder("joint_states", recv_path, "stabilizer", ENV, seconds + 180.0)
        publisher = subprocess.run(
            probe_argv("publish-targets", str(sent_path), "--seconds", str(WARMUP + seconds)),
            env=ENV, timeout=seconds + 120.0, check=False,
        )
        if publisher.returncode != 0:
            raise RuntimeError(f"the WalkTarget publisher failed; logs in {log_dir}")
        recorder.wait(30.0)
    finally:
        if recorder is not None and recorder.poll() is None:
            recorder.terminate()
            recorder.wait(20.0)
        nodes.stop_all()
    time.sleep(0.1)
    if not (sent_path.exists() and recv_path.exists()):
        print(f"a probe wrote nothing; logs in {log_dir}", file=sys.stderr)
        return None
    return analyse(json.loads(sent_path.read_text()), json.loads(recv_path.read_text()))


def main() -> int:
    args = sys.argv[1:]
    runs = 1
    if "--runs" in args:
        at = args.index("--runs")
        runs = int(args[at + 1])
        del args[at : at + 2]
    seconds = float(args[0]) if args else bench_seconds(60.0)
    results = []
    for k in range(runs):
        if runs > 1:
            print(f"== run {k + 1} of {runs}", flush=True)
        result = run(seconds)
        if result is None:
            return 1
        report(result)
        results.append(result)
    reader = [r["delivered_ms"]["p99"] for r in results]
    callback = [r["latency_ms"]["p99"] for r in results]
    if runs > 1:
        print(f"p99 to the probe's DDS reader, per run [ms]: "
              f"{', '.join(f'{v:.2f}' for v in reader)}")
        print(f"p99 to the probe's callback, per run [ms]:   "
              f"{', '.join(f'{v:.2f}' for v in callback)}")
    last = results[-1]
    lat = last["latency_ms"]
    items = {
        "latency p50": f"{lat['p50']:.2f} ms",
        "latency p99": ", ".join(f"{v:.2f}" for v in callback) + " ms",
        "latency to DDS reader p99": ", ".join(f"{v:.2f}" for v in reader) + " ms",
        "latency max": f"{lat['max']:.2f} ms",
        "missing": ", ".join(str(r["missing"]) for r in results),
    }
    if "compute_us" in last:
        items["compute p99"] = f"{last['compute_us']['p99']:.0f} us"
    emit_summary(f"stabilizer node ({last['seconds']:.0f} s)", items)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
