"""Regenerate docs/walk_topview.png and docs/walk_timeseries.png from the paper's experiment.

Run: python scripts/plot_paper_walk.py   (the section 4.3 walk with the Talos defaults)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO / "src" / p) for p in ("lipm_walk_gen", "lipm_common", "lipm_analysis")]

from lipm_analysis.plotting import plot_time_series, plot_top_view  # noqa: E402
from lipm_analysis.recording import WalkRecording  # noqa: E402
from lipm_common.sides import Side  # noqa: E402
from lipm_walk_gen import scenarios  # noqa: E402
from lipm_walk_gen.generator import WalkGenerator  # noqa: E402
from lipm_walk_gen.params import WalkParams  # noqa: E402
from lipm_walk_gen.rotation import heading  # noqa: E402


def main() -> None:
    params = WalkParams.defaults()
    gen = WalkGenerator(params)
    start = gen.sample(0.0)
    samples = scenarios.run(
        gen, scenarios.paper_experiment_commands(params), scenarios.walk_duration(params, 19)
    )
    rec = WalkRecording.from_samples(samples)
    initial = [
        (*start.left_foot.position[:2], heading(start.left_foot.quaternion), Side.LEFT),
        (*start.right_foot.position[:2], heading(start.right_foot.quaternion), Side.RIGHT),
    ]
    steps = [
        (*s.pose.position[:2], heading(s.pose.quaternion), s.side) for s in gen.footsteps()[0]
    ]
    footholds = np.array(initial + steps)
    timing = f"T_s {params.single_support_time} s + T_dbl {params.double_support_time} s"
    docs = REPO / "docs"
    docs.mkdir(exist_ok=True)
    top = plot_top_view(
        rec, footholds, params.foot_length, params.foot_width,
        f"Paper 4.3 experiment (like Fig. 12): 19 steps, {timing}, Talos z_c "
        f"{params.com_height} m\nsoles numbered 0-1 at start, then in step order",
    )
    top.savefig(docs / "walk_topview.png", dpi=110)
    series = plot_time_series(
        rec, f"Paper 4.3 experiment (like Fig. 5): CoM and ZMP in odom, {timing}"
    )
    series.savefig(docs / "walk_timeseries.png", dpi=110)
    print(f"wrote {docs / 'walk_topview.png'} and {docs / 'walk_timeseries.png'}")


if __name__ == "__main__":
    main()
