"""The machine-freeze reference of ``reliability.py join-stall``: a plain process, no ROS.

    python bench/_stall_sleeper.py START END

Sleeps 1 ms in a loop until CLOCK_MONOTONIC END [s], then prints its longest wake-up gap
[s] among the wake-ups after START. A joint_states gap with no such gap in this process was
the middleware's, not a machine that ran nobody (CLOCK_MONOTONIC: one clock for all
processes of the machine, so the window is the caller's).
"""

from __future__ import annotations

import sys
import time


def main() -> int:
    start, end = float(sys.argv[1]), float(sys.argv[2])
    longest = 0.0
    last = time.monotonic()
    while last < end:
        time.sleep(0.001)
        now = time.monotonic()
        if now > start:
            longest = max(longest, now - last)
        last = now
    print(f"{longest:.6f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
