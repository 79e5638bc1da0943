"""Figures of merit of a recorded walk, from the arrays of ``bag_io`` (pure numpy).

- rate and jitter of a periodic topic, from receive times and header stamps;
- the footholds as steps (stride along the previous foot's heading, turn) and the walk's shape
  (runs of forward / backward / turning steps);
- the latency from a Joy change to the changed StepCommand and to the next foothold fixed
  after it (a command applies to the next foothold not yet fixed, so the second one includes
  the wait for the next touch-down: up to one step period);
- a simulated run (``walk_demo --sim``): fell or not (the ground-truth base height), the CoM
  tracking error (ground truth vs walk_target) and the ZMP error (the stabilizer's measured ZMP
  vs the reference), the real-time factor achieved;
- ``format_summary``: all of it as the text of ``summary.txt``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lipm_analysis.bag_io import (
    Commands,
    Foothold,
    JoyInput,
    Points,
    Timing,
    WalkBag,
    matching_stamps,
    walk_since,
)
from lipm_analysis.robot_replay import Residuals
from lipm_common.sides import Side, Support
from lipm_sim.params import FALL_HEIGHT

TURN_EPS = 0.05  # [rad] a step turning less than this is straight
STRIDE_EPS = 0.02  # [m] a straight step advancing less than this is in place


@dataclass(frozen=True)
class RateStats:
    count: int
    receive_rate: float  # [Hz] (n - 1) / receive-time span
    stamp_rate: float  # [Hz] (n - 1) / stamp span
    jitter_ms: float  # std of the receive intervals
    jitter_p99_ms: float  # 99th percentile of |receive interval - nominal period|
    max_gap_ms: float  # longest receive interval
    missing: int  # samples absent from the stamps' 1/nominal grid
    delay_ms_p50: float  # receive - stamp
    delay_ms_p99: float


def rate_stats(timing: Timing, nominal: float) -> RateStats:
    """Statistics of a topic that should arrive at ``nominal`` Hz (needs >= 2 messages)."""
    receive, stamp = timing.receive, timing.stamp
    gaps = np.diff(receive)
    period = 1.0 / nominal
    steps = np.round(np.diff(stamp) / period)
    return RateStats(
        count=len(receive),
        receive_rate=(len(receive) - 1) / (receive[-1] - receive[0]),
        stamp_rate=(len(stamp) - 1) / (stamp[-1] - stamp[0]),
        jitter_ms=float(np.std(gaps) * 1e3),
        jitter_p99_ms=float(np.percentile(np.abs(gaps - period), 99) * 1e3),
        max_gap_ms=float(gaps.max() * 1e3),
        missing=int(np.sum(np.maximum(steps - 1, 0))),
        delay_ms_p50=float(np.median(receive - stamp) * 1e3),
        delay_ms_p99=float(np.percentile(receive - stamp, 99) * 1e3),
    )


@dataclass(frozen=True)
class Step:
    number: int  # 1 = the first step taken (Footstep.index + 1)
    side: Side
    stride: float  # [m] along the previous foothold's heading
    turn: float  # [rad] heading change from the previous foothold, counter-clockwise > 0
    kind: str  # forward / backward / turn left / turn right / in place


def _kind(stride: float, turn: float) -> str:
    if turn <= -TURN_EPS:
        return "turn right"
    if turn >= TURN_EPS:
        return "turn left"
    if abs(stride) < STRIDE_EPS:
        return "in place"
    return "forward" if stride > 0 else "backward"


def steps(footholds: tuple[Foothold, ...], start: tuple[Foothold, Foothold]) -> list[Step]:
    """Each foothold as a step from the one before it (the first from the feet at the start:
    ``start`` is (left, right) there, so step 1 is measured from the foot that stays)."""
    out = []
    previous = start[1] if footholds and footholds[0].side == Side.LEFT else start[0]
    for f in footholds:
        d = f.position[:2] - previous.position[:2]
        c, s = np.cos(previous.yaw), np.sin(previous.yaw)
        stride = float(c * d[0] + s * d[1])
        turn = float(np.angle(np.exp(1j * (f.yaw - previous.yaw))))
        out.append(Step(f.index + 1, f.side, stride, turn, _kind(stride, turn)))
        previous = f
    return out


def shape(walk_steps: list[Step]) -> list[tuple[str, int, int]]:
    """Runs of steps of one kind: (kind, first step number, last step number)."""
    runs: list[tuple[str, int, int]] = []
    for s in walk_steps:
        if runs and runs[-1][0] == s.kind:
            runs[-1] = (s.kind, runs[-1][1], s.number)
        else:
            runs.append((s.kind, s.number, s.number))
    return runs


@dataclass(frozen=True)
class Latency:
    joy_to_command: np.ndarray  # [s] per StepCommand change
    joy_to_foothold: np.ndarray  # [s] per StepCommand change followed by a foothold


def _changes(rows: list[tuple]) -> np.ndarray:
    """Indices of rows that differ from the row before them."""
    return np.array([k for k in range(1, len(rows)) if rows[k] != rows[k - 1]], dtype=int)


def latencies(joy: JoyInput, commands: Commands, footholds: tuple[Foothold, ...]) -> Latency:
    """For each changed StepCommand: since the last Joy change before it, how long until it was
    received and until the next foothold was fixed (all receive times of one recorder)."""
    joy_t = joy.timing.receive[_changes(list(zip(joy.axes, joy.buttons, strict=True)))]
    values = [tuple(v) for v in commands.values]
    command_t = commands.timing.receive[_changes(values)]
    fixed = np.sort([f.fixed_at for f in footholds])
    to_command, to_foothold = [], []
    for t in command_t:
        before = joy_t[joy_t <= t]
        if not before.size:
            continue
        to_command.append(t - before[-1])
        after = fixed[fixed > t]
        if after.size:
            to_foothold.append(after[0] - before[-1])
    return Latency(np.array(to_command), np.array(to_foothold))


def non_finite(bag: WalkBag) -> dict[str, int]:
    """Count of NaN / inf values per recorded array."""
    arrays: dict[str, np.ndarray] = {}
    if bag.walk is not None:
        w = bag.walk
        for name in ("com", "com_velocity", "com_acceleration", "zmp", "left", "right",
                     "phase", "base_yaw"):
            arrays[f"walk_target.{name}"] = getattr(w, name)
    if bag.joints is not None:
        arrays["joint_states.position"] = bag.joints.position
    if bag.commanded is not None:
        arrays["joint_command.position"] = bag.commanded.position
    for name, poses in (("base_pose", bag.base), ("ground_truth/base_pose", bag.true_base)):
        if poses is not None:
            arrays[name] = np.hstack([poses.position, poses.quaternion])
    for name, points in (("measured_zmp", bag.measured_zmp), ("ground_truth/com", bag.true_com),
                         ("ground_truth/zmp", bag.true_zmp)):
        if points is not None:
            arrays[name] = points.position
    if bag.commands is not None:
        arrays["step_command"] = bag.commands.values
    return {name: int(np.size(a) - np.count_nonzero(np.isfinite(a))) for name, a in
            arrays.items()}


def diagnostics_max(bag: WalkBag, keys: tuple[str, ...]) -> dict[str, float]:
    """Largest value of each numeric key over the recorded /diagnostics statuses."""
    found: dict[str, float] = {}
    for d in bag.diagnostics:
        for key in keys:
            try:
                value = float(d.values[key])
            except (KeyError, ValueError):
                continue
            found[key] = max(found.get(key, -np.inf), value)
    return found


def walk_interval(bag: WalkBag) -> tuple[float, float] | None:
    """First and last instant off double support at rest: the walk itself."""
    if bag.walk is None:
        return None
    moving = np.flatnonzero(bag.walk.support != Support.DOUBLE)
    if not moving.size:
        return None
    return float(bag.walk.t[moving[0]]), float(bag.walk.t[moving[-1]])


@dataclass(frozen=True)
class SimFigures:
    """A simulated walk from the first Joy message on; errors horizontal, matched by stamp."""

    min_base_height: float  # [m] ground-truth base z (the demo's floor is z = 0)
    com_error_rms: float  # [m] ground-truth CoM - walk_target CoM
    com_error_max: float  # [m]
    zmp_error_rms: float | None  # [m] measured ZMP (stabilizer) - walk_target ZMP
    zmp_measured_share: float  # share of walk_target samples with a measured ZMP
    contact_zmp_error_rms: float | None  # [m] ground-truth contact ZMP - walk_target ZMP
    real_time_factor: float  # simulated seconds per wall-clock second (joint_states)

    @property
    def fell(self) -> bool:
        return self.min_base_height < FALL_HEIGHT


def _horizontal_errors(points: Points | None, reference: np.ndarray, t: np.ndarray
                       ) -> np.ndarray | None:
    """|points - reference| in x, y at the stamps both have (None without points)."""
    if points is None:
        return None
    ia, ib = matching_stamps(points.timing.stamp, t)
    return np.linalg.norm(points.position[ia, :2] - reference[ib, :2], axis=1)


def _rms(errors: np.ndarray | None) -> float | None:
    return float(np.sqrt(np.mean(errors**2))) if errors is not None and errors.size else None


def sim_figures(bag: WalkBag) -> SimFigures | None:
    """The figures of a simulated run (None for a bag without the simulator's ground truth)."""
    if bag.walk is None or bag.true_base is None or bag.true_com is None:
        return None
    walk = walk_since(bag.walk, 0.0)
    base = bag.true_base.position[bag.true_base.timing.stamp >= 0.0]
    com = _horizontal_errors(bag.true_com, walk.com, walk.t)
    zmp = _horizontal_errors(bag.measured_zmp, walk.zmp, walk.t)
    rtf = float("nan")
    if bag.joints is not None and len(timing := bag.joints.timing.since(0.0)) >= 2:
        span = timing.receive[-1] - timing.receive[0]
        rtf = float((timing.stamp[-1] - timing.stamp[0]) / span)
    assert com is not None
    nan = float("nan")
    com_rms = _rms(com)
    return SimFigures(
        min_base_height=float(base[:, 2].min()) if base.size else nan,
        com_error_rms=com_rms if com_rms is not None else nan,
        com_error_max=float(com.max()) if com.size else nan,
        zmp_error_rms=_rms(zmp),
        zmp_measured_share=(zmp.size / len(walk.t)) if zmp is not None and len(walk.t) else 0.0,
        contact_zmp_error_rms=_rms(_horizontal_errors(bag.true_zmp, walk.zmp, walk.t)),
        real_time_factor=rtf,
    )


def _sim_lines(fig: SimFigures) -> list[str]:
    def mm(value: float | None) -> str:
        return "not recorded" if value is None else f"{1e3 * value:.1f} mm"

    return [
        "simulation (MuJoCo, from the first Joy message on; errors horizontal, by stamp):",
        f"    fell: {'YES' if fig.fell else 'no'} (ground-truth base height min "
        f"{fig.min_base_height:.3f} m; fallen below {FALL_HEIGHT:g} m)",
        f"    CoM tracking error, ground_truth/com vs walk_target: rms {mm(fig.com_error_rms)}, "
        f"max {mm(fig.com_error_max)}",
        f"    ZMP error, measured_zmp (stabilizer, foot wrenches) vs walk_target: rms "
        f"{mm(fig.zmp_error_rms)} ({100 * fig.zmp_measured_share:.0f} % of the samples "
        "measured)",
        f"    ZMP error, ground_truth/zmp (contact) vs walk_target: rms "
        f"{mm(fig.contact_zmp_error_rms)}",
        f"    real-time factor: {fig.real_time_factor:.3f} simulated s per wall-clock s "
        "(joint_states stamps vs receive times)",
    ]


def _stats_lines(name: str, s: RateStats, nominal: float, sim_clock: bool) -> list[str]:
    delay = ("receive - stamp not compared (stamps on the simulated clock)" if sim_clock else
             f"receive - stamp {s.delay_ms_p50:.2f} ms median, {s.delay_ms_p99:.2f} ms p99")
    return [
        f"{name}: {s.count} messages; rate {s.receive_rate:.2f} Hz by receive time "
        f"({round(100 * (s.receive_rate / nominal - 1), 2) + 0.0:+.2f} % of {nominal:g} Hz), "
        f"{s.stamp_rate:.2f} Hz by stamp, {s.missing} samples missing from the stamp grid",
        f"    receive interval jitter {s.jitter_ms:.3f} ms std, p99 |dt - {1e3 / nominal:g} ms| "
        f"{s.jitter_p99_ms:.3f} ms, longest gap {s.max_gap_ms:.1f} ms; {delay}",
    ]


def _ms(values: np.ndarray) -> str:
    if not values.size:
        return "none measured"
    return (f"median {1e3 * np.median(values):.0f} ms, max {1e3 * values.max():.0f} ms "
            f"({values.size} changes)")


def format_summary(
    bag: WalkBag,
    nominal_rate: float,
    residuals: Residuals | None,
    start_feet: tuple[Foothold, Foothold] | None,
) -> str:
    """The text of summary.txt; sections whose topics are missing say so."""
    lines = [f"recording: {bag.path}", "messages: " + ", ".join(
        f"{t} {n}" for t, n in sorted(bag.counts.items()))]
    if bag.walk is None:
        lines.append("walk_target: not recorded (no walk statistics)")
    else:
        interval = walk_interval(bag)
        span = bag.walk.t[-1] - bag.walk.t[0]
        walking = f"walking {interval[1] - interval[0]:.2f} s (from t = {interval[0]:.2f} s)" if (
            interval) else "no step taken"
        lines.append(f"duration: {span:.2f} s recorded, {walking}")
        lines.append(f"steps taken: {int(bag.walk.step_index.max())} (walk_target step_index)")
    if bag.footholds and start_feet is not None:
        walk_steps = steps(bag.footholds, start_feet)
        lines.append("shape: " + ", then ".join(
            f"{kind} (steps {a}-{b})" if a != b else f"{kind} (step {a})"
            for kind, a, b in shape(walk_steps)))
        lines.append("footholds (stride along the previous foothold's heading, turn from it):")
        lines += [f"    step {s.number:2d} {s.side.label:5s}  stride "
                  f"{s.stride:+.3f} m  turn {s.turn:+.3f} rad  {s.kind}" for s in walk_steps]
    window = "from the first Joy message on" if bag.joy is not None else "whole recording"
    lines.append(f"rates and jitter ({window}):")
    timed = [("walk_target", bag.walk_timing),
             ("joint_states", bag.joints.timing if bag.joints else None)]
    if bag.commanded is not None:
        timed.append(("joint_command", bag.commanded.timing))
    for name, timing in timed:
        if timing is not None and len(timing.since(0.0)) >= 2:
            lines += _stats_lines(name, rate_stats(timing.since(0.0), nominal_rate),
                                  nominal_rate, bag.sim_clock)
        else:
            lines.append(f"{name}: not recorded")
    if residuals is not None and residuals.stamp.size:
        base = ("base from the support sole (no base_pose recorded): that sole's residual is 0 "
                "by construction" if residuals.base_from_sole else "base from base_pose")
        lines.append(
            f"IK residuals, FK of {residuals.joints_topic} vs walk_target over "
            f"{residuals.stamp.size} samples ({base}): soles max "
            f"{1e3 * residuals.foot_position.max():.4f} mm, "
            f"{residuals.foot_orientation.max():.2e} rad; CoM max "
            f"{1e3 * residuals.com.max():.4f} mm"
        )
    else:
        lines.append("IK residuals: not computed (needs joint_states and walk_target)")
    reported = diagnostics_max(bag, ("foot_position_error", "foot_orientation_error",
                                     "com_error", "unreachable_ticks"))
    if reported:
        lines.append("IK as the stabilizer reports it on /diagnostics (max over the 1 Hz "
                     "reports): " + ", ".join(f"{k} {v:.3g}" for k, v in reported.items()))
    if bag.joy is not None and bag.commands is not None:
        lat = latencies(bag.joy, bag.commands, bag.footholds)
        lines.append(f"latency Joy change -> StepCommand change: {_ms(lat.joy_to_command)}")
        lines.append("latency Joy change -> next foothold fixed (includes the wait for the next "
                     f"touch-down, up to one step period): {_ms(lat.joy_to_foothold)}")
    else:
        lines.append("latency: needs joy and step_command")
    if (sim := sim_figures(bag)) is not None:
        lines += _sim_lines(sim)
    bad = non_finite(bag)
    lines.append(f"non-finite values: {sum(bad.values())}"
                 + ("" if not any(bad.values()) else " (" + ", ".join(
                     f"{k} {v}" for k, v in bad.items() if v) + ")"))
    return "\n".join(lines) + "\n"
