"""walk_generator node: rate, jitter, deadline misses and tick compute time while walking.

Run: python bench/bench_walk_node.py [seconds]   (default 60, or BENCH_SECONDS)

Starts the installed ``walk_generator`` (its config file) in a ROS domain of its own, drives it
walking with StepCommand at 20 Hz (stride, lateral stride and turn varying continuously) and
measures from a separate subscriber process (``_ros_probe.py record``), which reads each
``walk_target``'s stamp from the raw message and records its arrival time:
- achieved rate and inter-arrival jitter (p50, p99, max) of ``walk_target``;
- stamp -> arrival: how late after its pattern instant a sample arrives (timer lateness, the
  tick's compute, transport and the probe's own wake-up);
- deadline misses: the node's own count from ``/diagnostics`` and samples missing from the
  stamp sequence (a skipped tick leaves a 10 ms stamp gap);
- the node's tick compute time (compute, message fill, publish), from the p50/p99/max that its
  ``/diagnostics`` report per 1 s window, and its garbage collections and their longest pause;
- whose each missed sample was: a plain process sleeping 1 ms in a loop (``_stall_sleeper.py``)
  lists its wake-up gaps over ``STALL_MS``; a miss whose late tick overlaps one of them came
  with a machine that ran nobody for that long (the machine's); and the node counts the misses
  in which its tick's thread was running (CPU time) most of the late interval: its own work
  (a collection, a long callback), not a wait for a CPU. On a saturated machine a busy node
  waits for a CPU while the sleeper still gets its short turns: the node's count tells then.
The window starts 2 s after the first walk command (the weight shift is under way) and ends at
the last one. Figures depend on the machine and its load; they are reported, never asserted.
"""

from __future__ import annotations

import json
import math
import os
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
    diagnostic_column,
    emit_summary,
    isolated_ros_env,
    machine_note,
    ms_line,
    percentiles,
    probe_argv,
)

ENV = isolated_ros_env()
os.environ.update(ENV)  # this process's probe joins the same domain and transport
sys.path.insert(0, str(REPO / "tests"))

import rclpy  # noqa: E402
from lipm_msgs.msg import StepCommand  # noqa: E402
from rclpy.qos import QoSProfile  # noqa: E402

from ros_harness import NodeProcesses  # noqa: E402

RATE = 200.0
COMMAND_RATE = 20.0
SETTLE = 2.0
CONFIG = REPO / "src" / "lipm_walk_gen" / "config" / "walk_generator.yaml"
SLEEPER = Path(__file__).with_name("_stall_sleeper.py")
STALL_MS = 3.0
"""[ms] A wake-up gap of the 1 ms sleeper longer than this: the machine did not run it."""


def command(t: float) -> StepCommand:
    """The walk: forward 0.05..0.25 m per step, sideways +-0.04 m, turning +-0.25 rad."""
    return StepCommand(
        walk=True,
        stride_x=0.15 + 0.1 * math.sin(2.0 * math.pi * t / 9.7),
        stride_y=0.04 * math.sin(2.0 * math.pi * t / 13.1),
        turn=0.25 * math.sin(2.0 * math.pi * t / 17.3),
    )


def drive(seconds: float, probe_ready) -> None:
    """Publish the walk's StepCommands at 20 Hz for ``seconds`` once both listeners are up."""
    rclpy.init()
    node = rclpy.create_node("bench_walk_commander")
    pub = node.create_publisher(StepCommand, "step_command", QoSProfile(depth=10))
    deadline = time.monotonic() + 30.0
    # The walk generator and the probe both subscribe step_command.
    while (pub.get_subscription_count() < 2 or not probe_ready()) and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    if pub.get_subscription_count() < 2:
        raise RuntimeError("walk_generator or the probe never subscribed to step_command")
    start = time.monotonic()
    k = 0
    while (t := k / COMMAND_RATE) <= seconds:
        wait = start + t - time.monotonic()
        if wait > 0:
            time.sleep(wait)
        pub.publish(command(t))
        k += 1
    node.destroy_node()
    rclpy.try_shutdown()


def machine_stalls(sleeper_output: str) -> list[tuple[float, float]]:
    """The sleeper's wake-up gaps over STALL_MS as (start, end) [s, CLOCK_MONOTONIC]."""
    lines = sleeper_output.split("\n")[1:]
    return [(end - gap, end) for end, gap in (map(float, line.split()) for line in lines if line)]


def classify_misses(
    stamps: np.ndarray, mono: np.ndarray, real: np.ndarray, stalls: list[tuple[float, float]]
) -> tuple[int, int]:
    """(missed samples in a machine stall, missed samples without one).

    A missed sample's tick ran late from its pattern instant (its stamp) to the arrival of the
    next sample; the stamp is on the node's clock (real time), mapped to CLOCK_MONOTONIC by the
    probe's own offset (median of arrival real - arrival monotonic)."""
    offset = float(np.median(real - mono))
    period_ns = 1e9 / RATE
    machine = node = 0
    for i in np.flatnonzero(np.diff(stamps) > 1.5 * period_ns):
        missed = round((stamps[i + 1] - stamps[i]) / period_ns) - 1
        begin = (stamps[i] + period_ns - offset) * 1e-9  # the first missed sample's instant
        end = mono[i + 1] * 1e-9
        if any(a < end and b > begin for a, b in stalls):
            machine += missed
        else:
            node += missed
    return machine, node


def analyse(data: dict, stalls: list[tuple[float, float]] | None = None) -> dict:
    walk = data["walk_commands_mono_ns"]
    if not walk:
        raise RuntimeError("the probe saw no walk command")
    begin, end = walk[0] + SETTLE * 1e9, walk[-1]
    mono = np.array(data["arrival_mono_ns"], dtype=np.int64)
    real = np.array(data["arrival_real_ns"], dtype=np.int64)
    stamps = np.array(data["stamp_ns"], dtype=np.int64)
    inside = (mono >= begin) & (mono <= end)
    mono, real, stamps = mono[inside], real[inside], stamps[inside]
    period_ns = 1e9 / RATE
    steps = np.diff(stamps)
    gaps = np.round(steps / period_ns).astype(int)
    span = (mono[-1] - mono[0]) * 1e-9
    out = {
        "seconds": span,
        "received": int(mono.size),
        "expected": round(span * RATE) + 1,
        "rate_hz": (mono.size - 1) / span,
        "inter_arrival_ms": percentiles(np.diff(mono) * 1e-6),
        "jitter_ms": percentiles(np.abs(np.diff(mono) * 1e-6 - 1e3 / RATE)),
        "stamp_to_arrival_ms": percentiles((real - stamps) * 1e-6),
        "stamp_missing": int(np.sum(np.clip(gaps - 1, 0, None))),
        "stamp_not_increasing": int(np.sum(steps <= 0)),
    }
    if stalls is not None:
        begin_s, end_s = mono[0] * 1e-9, mono[-1] * 1e-9
        inside_stalls = [(a, b) for a, b in stalls if b > begin_s and a < end_s]
        out["machine_stalls"] = len(inside_stalls)
        out["machine_stall_max_ms"] = max((b - a for a, b in inside_stalls), default=0.0) * 1e3
        out["missed_machine"], out["missed_node"] = classify_misses(stamps, mono, real, stalls)
    windows = [
        d["values"] for d in data["diagnostics"]
        if begin + 1e9 <= d["arrival_ns"] <= end + 0.5e9
    ]
    if windows:
        out["diag_windows"] = len(windows)
        misses = diagnostic_column(windows, "deadline_misses_last_s")
        out["diag_deadline_misses"] = int(misses.sum())
        busy = diagnostic_column(windows, "deadline_misses_busy_last_s")
        out["diag_busy_misses"] = int(busy.sum()) if busy.size else None
        out["diag_rate_hz"] = percentiles(diagnostic_column(windows, "rate_hz"))
        out["compute_us"] = compute_summary(windows)
        if any("gc_collections_last_s" in w for w in windows):
            out["gc_collections"] = int(diagnostic_column(windows, "gc_collections_last_s").sum())
            out["gc_pause_ms_max"] = float(
                diagnostic_column(windows, "gc_pause_ms_max_last_s").max())
            cpu = diagnostic_column(windows, "gc_pause_cpu_ms_max_last_s")
            out["gc_pause_cpu_ms_max"] = float(cpu.max()) if cpu.size else math.nan
    return out


def report(r: dict) -> None:
    ms = ms_line
    print(f"walk_generator node while walking (StepCommand {COMMAND_RATE:g} Hz, strides and turn "
          f"varying), {r['seconds']:.1f} s measured by a separate subscriber process")
    print(f"  {machine_note()}")
    print(f"  walk_target received      {r['received']} of {r['expected']} "
          f"({r['rate_hz']:.2f} Hz achieved, target {RATE:g} Hz)")
    print(f"  inter-arrival             {ms(r['inter_arrival_ms'])}")
    print(f"  jitter |dt - 5 ms|        {ms(r['jitter_ms'])}")
    print(f"  stamp -> arrival          {ms(r['stamp_to_arrival_ms'])}")
    print(f"  missing stamps            {r['stamp_missing']} (gaps in the 5 ms sequence), "
          f"{r['stamp_not_increasing']} repeated or going back")
    if "machine_stalls" in r:
        print(f"  machine stalls            {r['machine_stalls']} sleeper gaps > {STALL_MS:g} ms "
              f"(longest {r['machine_stall_max_ms']:.1f} ms); missed samples in one "
              f"{r['missed_machine']}, without one (the node's) {r['missed_node']}")
    if "compute_us" in r:
        c = r["compute_us"]
        busy = r.get("diag_busy_misses")
        print(f"  deadline misses (node)    {r['diag_deadline_misses']} in {r['diag_windows']} "
              "1 s /diagnostics windows" + ("" if busy is None else
              f"; {busy} with the tick's thread running most of the late time (the node's work)"))
        print(f"  node tick compute         p50 {c['p50']:6.1f} us  p99 {c['p99']:6.1f} us "
              f"(median of windows; worst window {c['p99_worst_window']:.1f})  max "
              f"{c['max']:.1f} us")
        if "gc_collections" in r:
            print(f"  garbage collections       {r['gc_collections']} in the node, longest "
                  f"{r['gc_pause_ms_max']:.2f} ms ({r['gc_pause_cpu_ms_max']:.2f} ms of the "
                  "collector's CPU time)")
    else:
        print("  no /diagnostics window inside the measurement")


def main() -> int:
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else bench_seconds(60.0)
    log_dir = Path(tempfile.mkdtemp(prefix="bench_walk_node_"))
    out = log_dir / "walk_target.json"
    nodes = NodeProcesses(env=ENV, log_dir=log_dir)
    probe = None
    now = time.monotonic()
    sleeper = subprocess.Popen(
        [sys.executable, str(SLEEPER), f"{now:.6f}", f"{now + seconds + 60.0:.6f}", str(STALL_MS)],
        stdout=subprocess.PIPE, text=True,
    )
    try:
        nodes.start("lipm_walk_gen", "walk_generator", ros_args=("--params-file", str(CONFIG)))
        probe = subprocess.Popen(
            probe_argv("record", "walk_target", str(out), "--node", "walk_generator",
                       "--timeout", str(seconds + 120.0)),
            env=ENV, stdout=subprocess.PIPE, text=True,
        )
        ready = {"ok": False}

        def probe_ready() -> bool:
            if not ready["ok"]:
                ready["ok"] = probe.stdout.readline().strip() == "READY"
            return ready["ok"]

        drive(SETTLE + seconds, probe_ready)
        time.sleep(0.5)
    finally:
        if probe is not None:
            probe.terminate()
            probe.wait(20.0)
        nodes.stop_all()
        sleeper.terminate()  # it stops and prints its gaps
    stalls = None
    try:
        sleeper_output, _ = sleeper.communicate(timeout=5.0)
        stalls = machine_stalls(sleeper_output) if sleeper.returncode == 0 else None
    except subprocess.TimeoutExpired:
        sleeper.kill()
    if not out.exists():
        print(f"the probe wrote nothing; logs in {log_dir}", file=sys.stderr)
        return 1
    result = analyse(json.loads(out.read_text()), stalls)
    report(result)
    items = {
        "rate": f"{result['rate_hz']:.2f} Hz",
        "jitter p99": f"{result['jitter_ms']['p99']:.2f} ms",
        "inter-arrival max": f"{result['inter_arrival_ms']['max']:.2f} ms",
        "missed (node/stamps)": f"{result.get('diag_deadline_misses', 'n/a')}/"
                                f"{result['stamp_missing']}",
    }
    if "compute_us" in result:
        items["tick p99"] = f"{result['compute_us']['p99']:.0f} us"
    emit_summary(f"walk_generator node ({result['seconds']:.0f} s)", items)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
