"""Walk generator core cost per 200 Hz tick and per foothold update (median, p99, max).

Run: python bench/bench_walk_core.py [ticks]   (default 120000 ticks: 10 min of pattern time)

The walk gets a new command at every step (stride, lateral stride and turn varying, a stop and
restart every 25 steps), so every command recomputes the periodic gait (eq. 17 targets) and
every touch-down fixes the next foothold for it and builds its swing trajectory. Reported:
- every tick (``WalkGenerator.sample``), and the ticks without a touch-down;
- foothold update: the ticks in which a foot lands (touch-down, next foothold, swing set-up
  with its detour fitted);
- lift-off: the first tick of each single support (also counted in the ticks without a
  touch-down);
- ``set_command`` (validation, clamping, the periodic gait of the new command; at rest it also
  plans the start).
Then the same figures for ``WALK20_RUNS`` (default 20) walks of 20 steps at one command (0.1 m
strides, T_s 0.8 s, T_dbl 0.2 s, z_c 0.87 m), the walk PlaCo's is compared with: with
``PLACO_PYTHON`` naming a Python that has ``placo``, that Python runs PlaCo's walk pattern
generator on the same walk (``_placo_walk.py``) and its four trajectory getters per 200 Hz tick
are timed alike, in the same run (the machine's load changes from run to run).
The walk is run ``RUNS`` times (``BENCH_RUNS`` to change); each figure is the median over the
runs of that run's statistic (the machine may be shared: one run can be unlucky). Wall time
(``perf_counter``) is what a real-time loop sees; thread CPU time (``thread_time``) leaves out
the time the process was not running, i.e. most of what other load adds.
Figures depend on the machine and its load; they are reported, never asserted.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO / "src" / "lipm_walk_gen"), str(REPO / "src" / "lipm_common")]
sys.path.insert(0, str(REPO / "bench"))

from _bench_common import emit_summary, machine_note  # noqa: E402

from lipm_common.sides import Support  # noqa: E402
from lipm_common.step_command import StepCommand  # noqa: E402
from lipm_walk_gen.generator import WalkGenerator  # noqa: E402
from lipm_walk_gen.params import WalkParams  # noqa: E402

RUNS = int(os.environ.get("BENCH_RUNS", "3"))
SERIES = (
    ("tick", "tick (every sample)"),
    ("plain", "tick without touch-down"),
    ("landing", "foothold update (touch-down tick)"),
    ("liftoff", "lift-off tick"),
    ("command", "set_command"),
)


WALK20_RUNS = int(os.environ.get("WALK20_RUNS", "20"))
WALK20 = {"single_support_time": 0.8, "double_support_time": 0.2, "com_height": 0.87}
PLACO = Path(__file__).with_name("_placo_walk.py")


def _walk20(clock) -> dict[str, list[float]]:
    """The 20-step walk at one command, to rest; the cost of every call, by kind."""
    params = WalkParams.defaults().replace(**WALK20)
    gen = WalkGenerator(params)
    start = clock()
    gen.set_command(StepCommand(True, 0.1, 0.0, 0.0))
    costs: dict[str, list[float]] = {key: [] for key, _ in SERIES}
    costs["command"].append(clock() - start)
    landed, support, k = 0, Support.DOUBLE, 0
    while k < 10 or not gen.is_at_rest:
        start = clock()
        sample = gen.sample(k / params.rate)
        cost = clock() - start
        costs["tick"].append(cost)
        costs["landing" if sample.step_index != landed else "plain"].append(cost)
        if support == Support.DOUBLE != sample.support:
            costs["liftoff"].append(cost)
        landed, support = sample.step_index, sample.support
        if landed >= 20:
            gen.set_command(StepCommand(False))
        k += 1
    return costs


def _placo(clock_name: str) -> list[float] | None:
    """PlaCo's per-tick cost [s] over WALK20_RUNS walks, from ``PLACO_PYTHON`` (None: not
    set, or it failed)."""
    python = os.environ.get("PLACO_PYTHON", "").strip()
    if not python:
        return None
    done = subprocess.run([python, str(PLACO), str(WALK20_RUNS), clock_name],
                          capture_output=True, text=True, timeout=600)
    if done.returncode != 0:
        print(f"  PlaCo's walk failed: {done.stderr.strip().splitlines()[-1:]}")
        return None
    return [float(v) * 1e-9 for v in done.stdout.split()]


def _walk(ticks: int, clock) -> dict[str, list[float]]:
    """One benchmark walk; the cost of every call, by kind, measured with ``clock``."""
    params = WalkParams.defaults()
    gen = WalkGenerator(params)
    plain: list[float] = []
    landing: list[float] = []
    liftoff: list[float] = []
    commands: list[float] = []
    last_index = -1
    landed = 0
    support = Support.DOUBLE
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
        if support == Support.DOUBLE != sample.support:
            liftoff.append(cost)
        landed, support = sample.step_index, sample.support
    return {
        "tick": plain + landing, "plain": plain, "landing": landing, "liftoff": liftoff,
        "command": commands,
    }


def _figures(seconds: list[float]) -> tuple[int, float, float, float]:
    us = np.array(seconds) * 1e6
    return len(us), float(np.median(us)), float(np.percentile(us, 99)), float(us.max())


def main() -> None:
    ticks = int(sys.argv[1]) if len(sys.argv) > 1 else 120_000
    runs = {
        "wall": [_walk(ticks, time.perf_counter) for _ in range(RUNS)],
        "cpu": [_walk(ticks, time.thread_time) for _ in range(RUNS)],
    }
    print(f"walk generator core: {ticks} ticks per run ({ticks / 200 / 60:.0f} min of pattern "
          f"time), {RUNS} runs per clock; numpy {np.__version__}")
    print(f"  {machine_note()}")
    print("  median over the runs of each run's median / p99 / max [us]")
    summary: dict[str, str] = {}
    for clock, walks in runs.items():
        for key, label in SERIES:
            per_run = np.array([_figures(w[key])[1:] for w in walks])
            n = len(walks[0][key])
            med, p99, worst = np.median(per_run, axis=0)
            print(f"  {clock:<4} {label:<34} n={n:>7}  median {med:6.1f}  p99 {p99:7.1f}  "
                  f"max {worst:7.1f}   (p99 of the runs: "
                  f"{', '.join(f'{v:.0f}' for v in per_run[:, 1])})")
            if key in ("tick", "landing"):
                summary[f"{key} {clock} p50/p99"] = f"{med:.0f}/{p99:.0f} us"
    print(f"  the 20-step walk (T_s 0.8 s, T_dbl 0.2 s, z_c 0.87 m, 0.1 m strides), "
          f"{WALK20_RUNS} walks per clock, pooled [us]")
    clocks = {"wall": (time.perf_counter, "wall"), "cpu": (time.thread_time, "cpu")}
    for clock, (read, name) in clocks.items():
        walks = [_walk20(read) for _ in range(WALK20_RUNS + 1)][1:]  # the first one warms up
        for key, label in SERIES:
            n, med, p99, worst = _figures([c for w in walks for c in w[key]])
            print(f"  {clock:<4} {label:<34} n={n:>7}  median {med:6.1f}  p99 {p99:7.1f}  "
                  f"max {worst:7.1f}")
        placo = _placo(name)
        if placo is not None:
            n, med, p99, worst = _figures(placo)
            print(f"  {clock:<4} {'PlaCo, its 4 getters per tick':<34} n={n:>7}  median "
                  f"{med:6.1f}  p99 {p99:7.1f}  max {worst:7.1f}")
            summary[f"walk20 {clock} p50/p99 (PlaCo)"] = f"{med:.1f}/{p99:.1f} us"
        n, med, p99, _ = _figures([c for w in walks for c in w["tick"]])
        summary[f"walk20 {clock} p50/p99"] = f"{med:.1f}/{p99:.1f} us"
    emit_summary("walk generator core", summary)


if __name__ == "__main__":
    main()
