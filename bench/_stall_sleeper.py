"""The machine-freeze reference of ``reliability.py join-stall`` and ``bench_walk_node.py``: a
plain process, no ROS.

    python bench/_stall_sleeper.py START END [GAP_MS]

Sleeps 1 ms in a loop until CLOCK_MONOTONIC END [s] (or SIGTERM), then prints its longest
wake-up gap [s] among the wake-ups after START; with GAP_MS, then one line "END_OF_GAP GAP" [s]
per wake-up gap longer than GAP_MS. A joint_states gap with no such gap in this process was
the middleware's, not a machine that ran nobody (CLOCK_MONOTONIC: one clock for all
processes of the machine, so the window is the caller's).
"""

from __future__ import annotations

import signal
import sys
import time


def main() -> int:
    start, end = float(sys.argv[1]), float(sys.argv[2])
    stop: list[int] = []
    signal.signal(signal.SIGTERM, lambda signum, frame: stop.append(signum))
    listed = float(sys.argv[3]) * 1e-3 if len(sys.argv) > 3 else None
    longest = 0.0
    gaps: list[tuple[float, float]] = []
    last = time.monotonic()
    while last < end and not stop:
        time.sleep(0.001)
        now = time.monotonic()
        if now > start:
            longest = max(longest, now - last)
            if listed is not None and now - last > listed:
                gaps.append((now, now - last))
        last = now
    print(f"{longest:.6f}", flush=True)
    for at, gap in gaps:
        print(f"{at:.6f} {gap:.6f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
