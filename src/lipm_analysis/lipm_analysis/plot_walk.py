"""``plot_walk``: the pictures and the summary of a recorded walk, from any rosbag2 bag.

    plot_walk BAG [--output DIR] [--robot talos | --urdf FILE --srdf FILE] [--title TEXT]
    plot_walk BAG --check [--params walk_generator.yaml]

Reads the bag with ``rosbags`` (no ROS needed; a bag of ``ros2 bag record`` too) and writes
``walk_topview.png`` (like the paper's Fig. 12), ``walk_timeseries.png`` (like Fig. 5),
``walk_robot.png`` (the robot's forward kinematics at several instants) and ``summary.txt``.
The top view outlines the footholds of every recorded ``footstep_plan`` over those walked.
A picture whose topics are missing is skipped with a note; the summary says what it lacks. A
simulated run's bag (``walk_demo --sim``) adds the measured ZMP and the ground-truth CoM to the
plots, draws the simulated robot (measured joints, ground-truth base) and its figures of merit
to the summary.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import yaml

from lipm_analysis.bag_io import Foothold, Points, WalkBag, matching_stamps, read_bag, walk_since
from lipm_analysis.plotting import Trace, plot_time_series, plot_top_view
from lipm_analysis.robot_figure import plot_robot_snapshots
from lipm_analysis.robot_replay import (
    Residuals,
    RobotReplay,
    ik_residuals,
    load,
    replay_configurations,
)
from lipm_analysis.walk_checks import violations
from lipm_analysis.walk_summary import format_summary
from lipm_common.sides import Side, Support
from lipm_walk_gen.params import SPECS, WalkParams

SNAPSHOTS = 5
DPI = 110
SUPPORT_NAMES = {Support.DOUBLE: "double support", Support.LEFT: "left support",
                 Support.RIGHT: "right support"}


def start_feet(bag: WalkBag) -> tuple[Foothold, Foothold] | None:
    """The feet where they stand at the first walk_target sample."""
    if bag.walk is None:
        return None
    w = bag.walk
    return (Foothold(-1, Side.LEFT, w.left[0], float(w.left_yaw[0]), w.t[0], w.t[0]),
            Foothold(-1, Side.RIGHT, w.right[0], float(w.right_yaw[0]), w.t[0], w.t[0]))


def foothold_rows(bag: WalkBag) -> np.ndarray:
    """(K, 4) rows (x, y, yaw, side): the feet at the start, then every foothold."""
    feet = [*(start_feet(bag) or ()), *bag.footholds]
    return np.array([(*f.position[:2], f.yaw, f.side) for f in feet]).reshape(-1, 4)


def drawn_plans(bag: WalkBag) -> list[np.ndarray]:
    """The footholds of each footstep plan that has some (an empty plan is a stop, nothing to
    draw)."""
    return [plan.footholds for plan in bag.plans if len(plan.footholds)]


def planned_rows(bag: WalkBag) -> np.ndarray | None:
    """(K, 4) rows (x, y, yaw, side) of every footstep plan's footholds; None without any."""
    plans = drawn_plans(bag)
    return np.concatenate(plans) if plans else None


def snapshot_samples(support: np.ndarray, phase: np.ndarray, step_index: np.ndarray,
                     count: int) -> list[int]:
    """Sample indices to draw: mid single support of ``count`` steps spread over the walk
    (the first and last samples when no step was taken)."""
    single = np.flatnonzero(support != Support.DOUBLE)
    if not single.size:
        return sorted({0, len(support) - 1})
    mids = []
    for step in np.unique(step_index[single]):
        of_step = single[step_index[single] == step]
        mids.append(of_step[np.argmin(np.abs(phase[of_step] - 0.5))])
    picks = np.unique(np.round(np.linspace(0, len(mids) - 1, min(count, len(mids)))).astype(int))
    return [int(mids[k]) for k in picks]


def _trace(points: Points | None) -> Trace | None:
    """A recorded point series from the first Joy message on (by stamp), for the plots."""
    if points is None:
        return None
    keep = points.timing.stamp >= 0.0
    return Trace(points.timing.stamp[keep], points.position[keep])


def _robot_picture(bag: WalkBag, replay: RobotReplay, params: WalkParams, label: str, path: Path
                   ) -> None:
    assert bag.walk is not None and bag.joints is not None
    w = bag.walk
    stamps, qs, from_sole = replay_configurations(bag, replay, bag.joints, bag.robot_base)
    rows, chosen = matching_stamps(stamps, w.t)
    picks = snapshot_samples(w.support[chosen], w.phase[chosen], w.step_index[chosen], SNAPSHOTS)
    snapshots = [replay.kinematics(qs[rows[p]]) for p in picks]
    samples = [chosen[p] for p in picks]
    captions = [f"t = {w.t[k]:.1f} s, step {w.step_index[k] + 1}\n"
                f"{SUPPORT_NAMES[Support(int(w.support[k]))]}" for k in samples]
    if bag.true_base is not None:
        what = ("the simulated robot from the measured joint_states (Pinocchio FK, "
                "ground-truth base)")
    else:
        base = "base from the support sole" if from_sole else "base from base_pose"
        what = f"the robot from joint_states (Pinocchio FK, {base})"
    fig = plot_robot_snapshots(
        snapshots, captions, foothold_rows(bag), params.foot_length, params.foot_width,
        f"{label}: {what} on its footholds",
    )
    fig.savefig(path, dpi=DPI)


def write_outputs(
    bag_path: Path,
    output: Path,
    label: str | None = None,
    robot: str = "talos",
    urdf: str = "",
    srdf: str = "",
    params: WalkParams | None = None,
) -> list[Path]:
    """Write the pictures and summary.txt of ``bag_path`` into ``output``; return the paths.
    ``params``: the walk generator's of the run (sole size, rate; default: its defaults)."""
    bag = read_bag(bag_path)
    label = label or bag_path.name
    params = params or WalkParams.defaults()
    output.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []

    def note(text: str) -> None:
        print(f"plot_walk: {text}", file=sys.stderr)

    if bag.walk is not None:
        steps = int(bag.walk.step_index.max())
        walk = walk_since(bag.walk, 0.0)  # from the first Joy message on
        measured = {"measured_zmp": _trace(bag.measured_zmp), "true_com": _trace(bag.true_com)}
        extra = " measured ZMP, ground-truth CoM," if bag.true_com is not None else ""
        planned = planned_rows(bag)
        drawn = len(drawn_plans(bag))
        plans = (f"; dashed: the {len(planned)} footholds of {drawn} footstep plan"
                 f"{'s' if drawn > 1 else ''}" if planned is not None else "")
        top = plot_top_view(
            walk, foothold_rows(bag), params.foot_length, params.foot_width,
            f"{label}: CoM, ZMP reference,{extra} footholds from above (like Fig. 12), {steps} "
            f"steps\nsoles numbered 0-1 at the start, then in step order{plans}", **measured,
            planned=planned,
        )
        top.savefig(output / "walk_topview.png", dpi=DPI)
        series = plot_time_series(
            walk, f"{label}: CoM and ZMP in odom (like Fig. 5), time from the first Joy message",
            **measured,
        )
        series.savefig(output / "walk_timeseries.png", dpi=DPI)
        written += [output / "walk_topview.png", output / "walk_timeseries.png"]
    else:
        note("no walk_target in the bag: no top view, time series or robot picture")
    residuals: Residuals | None = None
    commanded = bag.stabilizer_joints
    if bag.walk is not None and bag.joints is not None and commanded is not None:
        model = load(robot, urdf, srdf)
        residuals = ik_residuals(bag, RobotReplay(model, commanded.names))
        _robot_picture(bag, RobotReplay(model, bag.joints.names), params, label,
                       output / "walk_robot.png")
        written.append(output / "walk_robot.png")
    elif bag.walk is not None:
        note("no joint_states in the bag: no robot picture, no IK residuals")
    summary = output / "summary.txt"
    summary.write_text(format_summary(bag, params.rate, residuals, start_feet(bag)))
    written.append(summary)
    return written


def check(bag_path: Path, params: WalkParams) -> list[str]:
    """The physical invariants (``walk_checks``) the bag's walk_target samples break."""
    walk = read_bag(bag_path).walk
    if walk is None:
        return ["no walk_target in the bag"]
    return violations(walk, params)


def _walk_params(path: Path | None) -> WalkParams:
    """The walk generator's parameters: its defaults, or those of a ROS 2 parameters file on top
    of them: its ``/**``, then ``walk_generator`` or ``/walk_generator`` sections (as
    ``--params-file`` reads them, or ``ros2 param dump`` writes them); names that are not the
    walk generator's own (``use_sim_time``) are left out, as the node leaves them to rclpy."""
    if path is None:
        return WalkParams.defaults()
    doc = yaml.safe_load(path.read_text())
    if not isinstance(doc, dict):
        raise ValueError("not a ROS 2 parameters file (a YAML mapping)")
    sections = [doc[key] for key in ("/**", "walk_generator", "/walk_generator")
                if isinstance(doc.get(key), dict)]
    if not sections:
        raise ValueError("no walk_generator (or /**) section")
    ours = {spec.name for spec in SPECS}
    values = {name: value for section in sections
              for name, value in (section.get("ros__parameters") or {}).items() if name in ours}
    return WalkParams.from_values(values)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="plot_walk", description=__doc__.split("\n\n")[0])
    parser.add_argument("bag", type=Path, help="rosbag2 directory (MCAP or sqlite3)")
    parser.add_argument("--output", type=Path, default=None,
                        help="where to write (default: the bag's parent directory)")
    parser.add_argument("--title", default=None, help="label of the plots (default: bag name)")
    parser.add_argument("--robot", default="talos", help="robot model (default: %(default)s)")
    parser.add_argument("--urdf", default="", help="URDF of another robot (overrides --robot)")
    parser.add_argument("--srdf", default="", help="its SRDF (half_sitting posture)")
    parser.add_argument("--check", action="store_true",
                        help="instead of drawing, check the walk's physical invariants at every "
                        "walk_target sample (exit 1 if one does not hold)")
    parser.add_argument("--params", type=Path, default=None,
                        help="the walk generator's parameters file of the run, for the checks "
                        "and the soles drawn (default: its shipped defaults)")
    args = parser.parse_args(argv)
    if not args.bag.exists():
        parser.error(f"no such bag: {args.bag}")
    try:
        params = _walk_params(args.params)
    except (OSError, ValueError, AttributeError) as err:
        parser.error(f"--params {args.params}: {err}")
    if args.check:
        found = check(args.bag, params)
        for violation in found:
            print(f"plot_walk: {violation}")
        if not found:
            print(f"{args.bag}: every physical check of the walk holds")
        return 1 if found else 0
    written = write_outputs(args.bag, args.output or args.bag.resolve().parent, args.title,
                            args.robot, args.urdf, args.srdf, params)
    for path in written:
        print(path)
    return 0
