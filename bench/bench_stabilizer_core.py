"""Stabilizer core cost per 200 Hz tick over a walk (figures printed, nothing asserted).

IK = the whole-body IK solve alone; tick = the whole ``Stabilizer.update`` (feedback, IK,
finite differences, inverse dynamics). Walk: the paper's experiment from the walk generator
core (19 steps of 0.8 s: forward, turning right, backward), twice: back to back (the caches
warm), and paced at 200 Hz, sleeping between ticks as the node does (the caches cold: what
the process ran before, the other processes and the idle CPU have evicted the tick's code
and data in the 5 ms between). The paced walk takes 19 s.
Run: ``python bench/bench_stabilizer_core.py`` from the repository root.
"""

from __future__ import annotations

import sys
import time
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
from lipm_stabilizer.walk_target import Target  # noqa: E402

PERIOD = 0.005
"""[s] The walk's tick."""


def _walk(targets: list[Target], paced: bool) -> dict[str, np.ndarray | float]:
    """Per tick: IK and whole-tick times [us], IK steps; the worst effort ratio."""
    stab = Stabilizer(StabilizerParams.from_values({}))
    stab.update(targets[0])  # first tick converges from the reference posture: not timed
    ik, tick, iters, worst = [], [], [], 0.0
    due = time.monotonic()
    for target in targets[1:]:
        if paced:
            due += PERIOD
            while (wait := due - time.monotonic()) > 0.0:
                time.sleep(wait)
        d = stab.update(target).diagnostics
        ik.append(d["ik_time"])
        tick.append(d["compute_time"])
        iters.append(d["ik_iterations"])
        worst = max(worst, d["worst_effort_ratio"])
    return {"ik": np.array(ik) * 1e6, "tick": np.array(tick) * 1e6,
            "iterations": np.array(iters), "worst": worst}


def main() -> None:
    targets = paper_experiment_targets()
    warm, cold = _walk(targets, paced=False), _walk(targets, paced=True)
    print(f"stabilizer core over the paper's experiment walk: {len(targets) - 1} ticks of 5 ms")
    print(f"  {machine_note()}")
    for name, key in (("IK solve", "ik"), ("whole tick", "tick")):
        for label, run in (("back to back", warm), ("paced 200 Hz", cold)):
            t = run[key]
            assert isinstance(t, np.ndarray)
            print(
                f"  {name:10s} {label}  median {np.median(t):6.1f} us  "
                f"p99 {np.percentile(t, 99):6.1f} us  max {t.max():7.1f} us"
            )
    print(f"  IK Newton steps per tick: mean {np.mean(warm['iterations']):.2f}, "
          f"max {np.max(warm['iterations'])}")
    print(f"  worst feed-forward torque / URDF effort limit: {warm['worst']:.3f}")

    def p50_p99(t: np.ndarray | float) -> str:
        assert isinstance(t, np.ndarray)
        return f"{np.median(t):.0f}/{np.percentile(t, 99):.0f} us"

    emit_summary("stabilizer core", {
        "IK p50/p99": p50_p99(warm["ik"]),
        "tick p50/p99": p50_p99(warm["tick"]),
        "paced tick p50/p99": p50_p99(cold["tick"]),
    })


if __name__ == "__main__":
    main()
