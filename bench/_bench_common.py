"""Shared by the benchmarks: statistics, the machine-readable summary line, ROS isolation.

Each ``bench_*.py`` prints its own table and, last, one line ``BENCH_SUMMARY {json}`` that
``run_benches.py`` (``make bench``) gathers into the compact summary at the end. Figures are
reported, never asserted: they depend on the machine and on what else runs on it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
SUMMARY_TAG = "BENCH_SUMMARY"
PROBE = Path(__file__).with_name("_ros_probe.py")


def bench_seconds(default: float) -> float:
    """Measured duration of a node benchmark: ``BENCH_SECONDS`` if set, else ``default``."""
    value = os.environ.get("BENCH_SECONDS", "")
    return float(value) if value.strip() else default


def percentiles(values: Sequence[float] | np.ndarray) -> dict[str, float]:
    """p50, p99 and max (NaN for no values)."""
    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return {"p50": float("nan"), "p99": float("nan"), "max": float("nan")}
    return {
        "p50": float(np.median(a)),
        "p99": float(np.percentile(a, 99)),
        "max": float(a.max()),
    }


def machine_note() -> str:
    """One line about the machine's load, printed with every table."""
    load = os.getloadavg()
    return (
        f"{os.cpu_count()} CPUs, load average {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} "
        f"(1/5/15 min); Python {sys.version.split()[0]}"
    )


def emit_summary(name: str, items: dict[str, str]) -> None:
    """The last line of a benchmark: its headline figures, already formatted."""
    print(f"{SUMMARY_TAG} " + json.dumps({"bench": name, "items": items}), flush=True)


def isolated_ros_env(base: dict[str, str] | None = None) -> dict[str, str]:
    """Environment for a benchmark's ROS processes: a domain of its own, this machine only,
    over UDP (``lipm_bringup.dds``: no shared-memory transport, whose port check stalls a
    publish for 333 ms after a process joins).

    Domains 200..229 (tests use 1..101, demos 1..101 too, from their PIDs), picked from the PID;
    ``BENCH_ROS_DOMAIN_ID`` names one instead (a machine shared with others who run benches).
    """
    from lipm_bringup.dds import localhost_env

    env = dict(os.environ if base is None else base)
    chosen = env.get("BENCH_ROS_DOMAIN_ID", "").strip()
    env.update(localhost_env(int(chosen) if chosen else 200 + os.getpid() % 30))
    return env


def diagnostic_column(windows: Sequence[dict], key: str) -> np.ndarray:
    """One value of a node's 1 Hz /diagnostics windows, as an array (windows without it skipped)."""
    return np.array([float(w[key]) for w in windows if key in w])


def compute_summary(windows: Sequence[dict]) -> dict[str, float]:
    """The node's own tick compute time over its diagnostics windows [us]."""
    p99 = diagnostic_column(windows, "compute_us_p99")
    return {
        "p50": float(np.median(diagnostic_column(windows, "compute_us_p50"))),
        "p99": float(np.median(p99)),
        "p99_worst_window": float(p99.max()),
        "max": float(diagnostic_column(windows, "compute_us_max").max()),
    }


def ms_line(p: dict[str, float]) -> str:
    """p50 / p99 / max of a percentiles() dict in milliseconds, aligned for the tables."""
    return f"p50 {p['p50']:6.3f}  p99 {p['p99']:6.3f}  max {p['max']:7.3f} ms"


def probe_argv(*args: str) -> list[str]:
    """Command line of a measuring process, ``_ros_probe.py`` (its usage: that file)."""
    return [sys.executable, str(PROBE), *args]


def start_recorder(
    topic: str, out: Path, node: str, env: dict[str, str], timeout: float
) -> subprocess.Popen[str]:
    """``_ros_probe.py record`` of ``topic`` into ``out`` (stopping 3 s after its last message),
    returned once it has subscribed; RuntimeError if it does not come up."""
    recorder = subprocess.Popen(
        probe_argv("record", topic, str(out), "--node", node, "--until-idle", "3",
                   "--timeout", str(timeout)),
        env=env, stdout=subprocess.PIPE, text=True,
    )
    if recorder.stdout is None or recorder.stdout.readline().strip() != "READY":
        recorder.kill()
        recorder.wait()
        raise RuntimeError(f"the {topic} recorder did not start")
    return recorder
