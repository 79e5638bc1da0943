"""Stabilizer core cost per 200 Hz tick over a walk (figures printed, nothing asserted).

IK = the whole-body IK solve alone; tick = the whole ``Stabilizer.update`` (feedback, IK,
finite differences, inverse dynamics). Walk: the paper's experiment from the walk generator
core (19 steps of 0.8 s: forward, turning right, backward).
Run: ``python bench/bench_stabilizer_core.py`` from the repository root.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
# lipm_stabilizer from install/ (scripts/env.sh): its compiled kernels exist only in the build
for _path in ("src/lipm_common", "src/lipm_walk_gen", "tests/stabilizer", "bench"):
    sys.path.insert(0, str(REPO / _path))

from _bench_common import emit_summary, machine_note  # noqa: E402
from stabilizer_walks import paper_experiment_targets  # noqa: E402

from lipm_stabilizer.params import StabilizerParams  # noqa: E402
from lipm_stabilizer.stabilizer import Stabilizer  # noqa: E402


def main() -> None:
    targets = paper_experiment_targets()
    stab = Stabilizer(StabilizerParams.from_values({}))
    stab.update(targets[0])  # first tick converges from the reference posture: not timed
    ik, tick, iters, worst = [], [], [], 0.0
    for target in targets[1:]:
        d = stab.update(target).diagnostics
        ik.append(d["ik_time"])
        tick.append(d["compute_time"])
        iters.append(d["ik_iterations"])
        worst = max(worst, d["worst_effort_ratio"])
    ik_us, tick_us = np.array(ik) * 1e6, np.array(tick) * 1e6
    print(f"stabilizer core over the paper's experiment walk: {len(ik)} ticks of 5 ms")
    print(f"  {machine_note()}")
    for name, t in (("IK solve", ik_us), ("whole tick", tick_us)):
        print(
            f"  {name:10s} median {np.median(t):6.1f} us  p99 {np.percentile(t, 99):6.1f} us  "
            f"max {t.max():7.1f} us"
        )
    print(f"  IK Newton steps per tick: mean {np.mean(iters):.2f}, max {max(iters)}")
    print(f"  worst feed-forward torque / URDF effort limit: {worst:.3f}")
    emit_summary("stabilizer core", {
        "IK p50/p99": f"{np.median(ik_us):.0f}/{np.percentile(ik_us, 99):.0f} us",
        "tick p50/p99": f"{np.median(tick_us):.0f}/{np.percentile(tick_us, 99):.0f} us",
    })


if __name__ == "__main__":
    main()
