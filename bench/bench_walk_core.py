"""Walk generator core cost per 200 Hz tick and per foothold update (median, p99, max).

Run: python bench/bench_walk_core.py [ticks]   (default 120000 ticks: 10 min of pattern time)

The walk gets a new command at every step (stride, lateral stride and turn varying, a stop and
restart every 25 steps), so every touch-down recomputes the periodic gait (eq. 17 targets),
fixes the next foothold and builds its swing trajectory. Reported:
- every tick (``WalkGenerator.sample``), and the ticks without a touch-down;
- foothold update: the ticks in which a foot lands (touch-down, next foothold, swing);
- ``set_command`` (validation and clamping; at rest it also plans the start).
Figures depend on the machine and its load; they are reported, never asserted.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO / "src" / "lipm_walk_gen"), str(REPO / "src" / "lipm_common")]

from lipm_walk_gen.generator import WalkGenerator  # noqa: E402
from lipm_walk_gen.params import WalkParams  # noqa: E402
from lipm_walk_gen.pattern import StepCommand  # noqa: E402


def _stats(name: str, seconds: list[float]) -> None:
    us = np.array(seconds) * 1e6
    print(
        f"{name:<38} n={len(us):>7}  median {np.median(us):6.1f} us  "
        f"p99 {np.percentile(us, 99):6.1f} us  max {us.max():7.1f} us"
    )


def main() -> None:
    ticks = int(sys.argv[1]) if len(sys.argv) > 1 else 120_000
    params = WalkParams.defaults()
    gen = WalkGenerator(params)
    clock = time.perf_counter
    plain: list[float] = []
    landing: list[float] = []
    commands: list[float] = []
    last_index = -1
    landed = 0
    for k in range(ticks):
        t = k / params.rate
        step = int(t / params.step_period)
        if step != last_index:
            last_index = step
            cmd = StepCommand(
                step % 25 != 24,
                0.25 * math.sin(0.3 * step),
                0.06 * math.cos(0.7 * step),
                0.3 * math.sin(0.45 * step),
            )
            start = clock()
            gen.set_command(cmd)
            commands.append(clock() - start)
        start = clock()
        sample = gen.sample(t)
        cost = clock() - start
        (landing if sample.step_index != landed else plain).append(cost)
        landed = sample.step_index
    print(f"Python {sys.version.split()[0]}, numpy {np.__version__}, {ticks} ticks")
    _stats("tick (every sample)", plain + landing)
    _stats("tick without touch-down", plain)
    _stats("foothold update (touch-down tick)", landing)
    _stats("set_command", commands)


if __name__ == "__main__":
    main()
