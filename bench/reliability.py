"""Reliability suite: the walk graph under hostile input, crashes, gaps, floods and a long run.

Run: python bench/reliability.py [--seconds S] [--runs N] [--joiners-shm | --shm]
         [--domain N] [scenario ...]

Scenarios (default: all, in this order): garbage-sensors, restart-walk-generator,
restart-stabilizer, target-gap, floods, param-fuzz, soak, join-stall. ``--seconds`` (default
60) is the length of garbage-sensors, floods, param-fuzz and soak; the restarts and the gaps
have their own short timelines; join-stall is ``--runs`` (default 10) runs of half a minute.
Named ``reliability.py``, not ``bench_*.py``: it runs for minutes, so ``make bench`` leaves it
out.

join-stall is the 333 ms stall of Fast DDS's shared-memory transport (``lipm_bringup.dds``):
a new walk graph per run, a plain sleeper process as the machine-freeze reference, and a new
ROS process joining the domain every 3 s. The joiners get the graph's environment;
``--joiners-shm`` gives them LOCALHOST without the profile (a tool started from a default
shell), ``--shm`` gives that to every process, this one too (the configuration before the UDP
profile, where the stall shows).

Each scenario starts its own processes (the installed walk_generator and stabilizer with their
installed config files; teleop for the floods) in one ROS domain (the benchmarks' 200..229
from the PID, or ``--domain``), with this machine's discovery only. This process is the driver
(lipm_msgs/StepCommand walk, stride_x 0.1 m at 20 Hz, as teleop sends while a stick is held)
and the receiver (joint_states and base_pose, best effort, as a 200 Hz consumer reads them).
What it checks is what a consumer of joint_states relies on, against the Talos URDF: every
value finite, every joint inside its position limits, no joint moving further between two
messages than its velocity limit allows over their stamps, efforts below the effort limits (the
stabilizer clips to them, so a value at a limit is a clipped one), and messages flowing.

Figures are reported, never asserted; ``tests/ros/test_reliability.py`` asserts the invariants
on short runs of the same scenario code, imported from here.
"""

from __future__ import annotations

import argparse
import gc
import math
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Twist, WrenchStamped
from lipm_msgs.msg import StepCommand, WalkTarget
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState, Joy
from std_msgs.msg import Header

from lipm_bringup.dds import PROFILE_VARIABLE

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bench_common import REPO, emit_summary, isolated_ros_env, machine_note

sys.path.insert(0, str(REPO / "tests"))
from ros_harness import INSTALL, NodeProcess, NodeProcesses, Received, RosProbe, probe

RATE = 200.0  # [Hz] the pattern clock
PERIOD_NS = round(1e9 / RATE)
WALK_CONFIG = INSTALL / "lipm_walk_gen" / "share" / "lipm_walk_gen" / "config"
STABILIZER_CONFIG = INSTALL / "lipm_stabilizer" / "share" / "lipm_stabilizer" / "config"
STRIDE_X = 0.1  # [m] per step, the driver's walk
PROBE_FRAME = "reliability_probe"  # header.frame_id of this process's commands (teleop's: '')
POSITION_TOLERANCE = 1e-9  # [rad] the IK clamps to the limits; rounding only beyond
FUTURE_NS = 11 * 86_400 * 1_000_000_000  # a stamp 11 days ahead
DBL_MAX = sys.float_info.max
FLT_MAX = 3.4028234663852886e38
HOSTILE: tuple[float, ...] = (
    math.nan, math.inf, -math.inf, DBL_MAX, -DBL_MAX, 1e300, -1e300, 5e-324,
)
HOSTILE_F32: tuple[float, ...] = (  # the same kinds where the field is float32 (Joy axes)
    math.nan, math.inf, -math.inf, FLT_MAX, -FLT_MAX, 1e38, -1e38, 1e-45,
)
INT32 = (2**31 - 1, -(2**31))
CATCH_UP = 20  # periods a late stream timer makes up for at most; older ones are skipped


# ---- limits and checks of the outputs --------------------------------------------------------
@dataclass(frozen=True)
class JointLimits:
    """URDF limits of the joints, in the order of a JointState's names."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


@lru_cache
def joint_limits(names: tuple[str, ...]) -> JointLimits:
    """The Talos URDF's limits of ``names`` (the stabilizer's ``robot: talos``)."""
    import pinocchio as pin

    from lipm_stabilizer.robot_model import resolve_robot_files

    urdf, _ = resolve_robot_files("talos", "", "")
    model = pin.buildModelFromUrdf(str(urdf))  # fixed base: each joint's q and v index
    ids = [model.getJointId(n) for n in names]
    iq = [model.idx_qs[j] for j in ids]
    iv = [model.idx_vs[j] for j in ids]
    return JointLimits(
        model.lowerPositionLimit[iq].copy(), model.upperPositionLimit[iq].copy(),
        model.velocityLimit[iv].copy(), model.effortLimit[iv].copy(),
    )


@lru_cache
def talos() -> Any:
    """The stabilizer's robot model (``lipm_stabilizer.robot_model.RobotModel``)."""
    from lipm_stabilizer.robot_model import load_robot, resolve_robot_files

    urdf, srdf = resolve_robot_files("talos", "", "")
    return load_robot(urdf, srdf, "half_sitting", "left_sole_link", "right_sole_link")


@lru_cache
def imu_in_base() -> np.ndarray:
    """Rotation of ``imu_link`` in the base frame at the reference posture."""
    import pinocchio as pin

    robot = talos()
    data = robot.full.createData()
    pin.framesForwardKinematics(robot.full, data, robot.q_ref_full)
    return data.oMi[1].rotation.T @ data.oMf[robot.frame_id("imu_link")].rotation


def _yaw(q: Any) -> float:
    return math.atan2(2.0 * (q.x * q.y + q.z * q.w), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


@dataclass(frozen=True)
class IdealSensors:
    """What ideal sensors read at one walk target, the plausible samples of the streams: the
    weight on the soles in the plan's shares with the centre of pressure at the planned ZMP
    (force x, y, z and torque x, y, z in each sole's frame, level soles), and the IMU's
    orientation (x, y, z, w) with the base as planned. Consistent with the walk, so the
    feedback they drive stays small."""

    left: tuple[float, ...]
    right: tuple[float, ...]
    imu: tuple[float, ...]

    @classmethod
    def of(cls, target: WalkTarget | None) -> IdealSensors:
        """At ``target``; None: standing, half the weight on each foot."""
        import pinocchio as pin

        from lipm_common.sides import Support
        from lipm_stabilizer.feedforward import load_shares

        robot = talos()
        weight = robot.mass * robot.gravity
        if target is None:
            half = (0.0, 0.0, 0.5 * weight, 0.0, 0.0, 0.0)
            imu = pin.Quaternion(imu_in_base()).coeffs()
            return cls(half, half, tuple(imu.tolist()))
        soles = target.left_foot, target.right_foot
        zmp = np.array((target.zmp.x, target.zmp.y))
        left, right = (np.array((f.position.x, f.position.y)) for f in soles)
        shares = load_shares(Support(target.support), zmp, left, right)
        wrenches = []
        for sole, share, at in zip(soles, shares, (left, right), strict=True):
            yaw = _yaw(sole.orientation)
            dx, dy = zmp - at
            lx = math.cos(yaw) * dx + math.sin(yaw) * dy  # the ZMP in the sole's axes
            ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
            fz = share * weight
            wrenches.append((0.0, 0.0, fz, ly * fz, -lx * fz, 0.0))
        o = target.base_orientation
        base = pin.Quaternion(np.array((o.x, o.y, o.z, o.w))).matrix()
        imu = pin.Quaternion(base @ imu_in_base()).coeffs()
        return cls(wrenches[0], wrenches[1], tuple(imu.tolist()))


def stamp_ns(header: Header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def time_msg(ns: int) -> TimeMsg:
    return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


@dataclass(frozen=True)
class JointSeries:
    """Received JointStates as arrays, one row per message, in arrival order."""

    names: tuple[str, ...]
    stamp_ns: np.ndarray
    arrival: np.ndarray  # [s] CLOCK_MONOTONIC
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray

    @classmethod
    def of(cls, received: Received) -> JointSeries:
        msgs = received.messages
        names = tuple(msgs[0].name) if msgs else ()
        n = len(names)
        rows = [
            (m, t) for m, t in zip(msgs, received.arrivals, strict=True)
            if len(m.position) == len(m.velocity) == len(m.effort) == n
        ]

        def values(field: str) -> np.ndarray:
            return np.array([getattr(m, field) for m, _ in rows], dtype=float).reshape(-1, n)

        return cls(
            names, np.array([stamp_ns(m.header) for m, _ in rows], dtype=np.int64),
            np.array([t for _, t in rows]), values("position"), values("velocity"),
            values("effort"),
        )

    def where(self, mask: np.ndarray) -> JointSeries:
        return JointSeries(self.names, self.stamp_ns[mask], self.arrival[mask], self.q[mask],
                           self.v[mask], self.tau[mask])

    def arrived(self, start: float, end: float = math.inf) -> JointSeries:
        return self.where((self.arrival >= start) & (self.arrival <= end))


@dataclass(frozen=True)
class JointCheck:
    """The joint_states invariants over some messages (counts of values, largest ratios)."""

    messages: int
    non_finite: int  # values among positions, velocities, efforts
    outside_limits: int  # positions outside the URDF limits
    step_ratio: float  # largest |dq| / (velocity limit x d stamp) between consecutive messages
    step_joint: str
    stamps_not_increasing: int
    largest_stamp_gap: float  # [s] between consecutive messages: targets lost on the way
    velocity_ratio: float  # largest |published velocity| / velocity limit
    effort_ratio: float  # largest |effort| / effort limit
    efforts_at_limit: int  # values at (clipped to) or over the limit
    longest_silence: float  # [s] between two arrivals

    def line(self) -> str:
        return (
            f"{self.messages} msgs; non-finite {self.non_finite}, outside limits "
            f"{self.outside_limits}; step/limit {self.step_ratio:.5f} ({self.step_joint or '-'})"
            f"; stamps not increasing {self.stamps_not_increasing}, largest stamp gap "
            f"{self.largest_stamp_gap * 1e3:.0f} ms; |v|/limit "
            f"{self.velocity_ratio:.2f}; |effort|/limit {self.effort_ratio:.3f}, at limit "
            f"{self.efforts_at_limit}; longest silence {self.longest_silence:.3f} s"
        )


def _max(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else 0.0


def check_joints(series: JointSeries, carried: int = 0) -> JointCheck:
    """The invariants of ``series``; its first ``carried`` rows (already checked) only count
    in the steps and the arrival gaps to the rows after them."""
    if not series.names:
        return JointCheck(0, 0, 0, 0.0, "", 0, 0.0, 0.0, 0.0, 0, 0.0)
    lim = joint_limits(series.names)
    q, v, tau = series.q[carried:], series.v[carried:], series.tau[carried:]
    values = np.concatenate((q, v, tau), axis=1)
    dt = np.diff(series.stamp_ns) * 1e-9
    dq = np.abs(np.diff(series.q, axis=0))
    forward = dt > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        outside = (q < lim.lower - POSITION_TOLERANCE) | (q > lim.upper + POSITION_TOLERANCE)
        steps = dq[forward] / (lim.velocity * dt[forward, None])
        efforts = np.abs(tau) / lim.effort
        velocities = np.abs(v) / lim.velocity
    worst = np.unravel_index(np.nanargmax(steps), steps.shape)[1] if np.isfinite(
        steps).any() else None
    backwards = ~forward & (dq.max(axis=1, initial=0.0) > 0)
    return JointCheck(
        messages=len(q),
        non_finite=int(values.size - np.count_nonzero(np.isfinite(values))),
        outside_limits=int(np.count_nonzero(outside)),
        step_ratio=_max(steps),
        step_joint=series.names[worst] if worst is not None else "",
        stamps_not_increasing=int(np.count_nonzero(backwards)),
        largest_stamp_gap=_max(dt),
        velocity_ratio=_max(velocities),
        effort_ratio=_max(efforts),
        efforts_at_limit=int(np.count_nonzero(efforts >= 1.0 - 1e-9)),
        longest_silence=_max(np.diff(series.arrival)),
    )


def merge(a: JointCheck, b: JointCheck) -> JointCheck:
    """One check of two consecutive stretches (``b`` checked with the last row of ``a``
    carried)."""
    step = a if a.step_ratio >= b.step_ratio else b
    return JointCheck(
        a.messages + b.messages, a.non_finite + b.non_finite, a.outside_limits + b.outside_limits,
        step.step_ratio, step.step_joint, a.stamps_not_increasing + b.stamps_not_increasing,
        max(a.largest_stamp_gap, b.largest_stamp_gap),
        max(a.velocity_ratio, b.velocity_ratio), max(a.effort_ratio, b.effort_ratio),
        a.efforts_at_limit + b.efforts_at_limit, max(a.longest_silence, b.longest_silence),
    )


@dataclass(frozen=True)
class BaseCheck:
    """base_pose over some messages: the floating base of the stabilizer's IK solution."""

    messages: int
    non_finite: int
    largest_jump: float  # [m] between consecutive messages
    largest_speed: float  # [m/s] that jump over the stamps

    def line(self) -> str:
        return (f"{self.messages} msgs; non-finite {self.non_finite}; largest jump "
                f"{self.largest_jump * 100:.2f} cm, {self.largest_speed:.2f} m/s")


def base_positions(received: Received, start: float = -math.inf,
                   end: float = math.inf) -> tuple[np.ndarray, np.ndarray]:
    """Positions (x, y, z, with the orientation's x, y, z, w after them) and stamps [ns] of
    the base_pose messages that arrived in [start, end]."""
    rows = [m for m, t in zip(received.messages, received.arrivals, strict=True)
            if start <= t <= end]
    pose = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z,
                      m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z,
                      m.pose.orientation.w] for m in rows], dtype=float).reshape(-1, 7)
    return pose, np.array([stamp_ns(m.header) for m in rows], dtype=np.int64)


def check_base(received: Received, start: float = -math.inf, end: float = math.inf) -> BaseCheck:
    pose, stamps = base_positions(received, start, end)
    jumps = np.linalg.norm(np.diff(pose[:, :3], axis=0), axis=1)
    dt = np.diff(stamps) * 1e-9
    with np.errstate(invalid="ignore", divide="ignore"):
        speed = np.where(dt > 0, jumps / dt, np.inf * (jumps > 0))
    return BaseCheck(len(pose), int(pose.size - np.count_nonzero(np.isfinite(pose))),
                     _max(jumps), float(np.nan_to_num(speed, nan=0.0).max(initial=0.0)))


def status_values(diagnostics: Received, node: str, since: float = -math.inf) -> dict[str, str]:
    """The key/values of the last /diagnostics status of ``node`` that arrived after
    ``since`` (empty if none did)."""
    for msg, t in zip(reversed(diagnostics.messages), reversed(diagnostics.arrivals),
                      strict=True):
        if t < since:
            break
        for status in msg.status:
            if status.name.startswith(f"{node}:"):
                return {kv.key: kv.value for kv in status.values}
    return {}


def vector_norm(text: str | None) -> float:
    """Largest |component| of a vector the nodes print with numpy ('[0.01 -0.2]'); NaN if
    missing or unreadable, inf if a component is not finite."""
    try:
        values = [float(x) for x in (text or "").strip("[]").split()]
    except ValueError:
        return math.nan
    if not values:
        return math.nan
    return max(abs(x) if math.isfinite(x) else math.inf for x in values)


# ---- processes and the probe's streams ------------------------------------------------------
def start_walk_generator(nodes: NodeProcesses) -> NodeProcess:
    return nodes.start("lipm_walk_gen", "walk_generator",
                       ros_args=("--params-file", str(WALK_CONFIG / "walk_generator.yaml")))


def start_stabilizer(nodes: NodeProcesses) -> NodeProcess:
    return nodes.start("lipm_stabilizer", "stabilizer",
                       ros_args=("--params-file", str(STABILIZER_CONFIG / "stabilizer.yaml")))


def require(ok: bool, what: str, *procs: NodeProcess) -> None:
    """RuntimeError with the end of each process's log unless ``ok``."""
    if not ok:
        logs = "".join(f"\n--- {Path(p.argv[0]).name}:\n{p.output()[-3000:]}" for p in procs)
        raise RuntimeError(what + logs)


def subscribe_best_effort(ros: RosProbe, msg_type: Any, topic: str) -> Received:
    """Like ``RosProbe.subscribe``, best effort: a reliable reader that has just matched can
    hold a 200 Hz stream back (the stabilizer README's "Reading joint_states")."""
    received = Received()

    def on_message(msg: Any) -> None:
        received.messages.append(msg)
        received.arrivals.append(time.monotonic())

    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)
    ros.node.create_subscription(msg_type, topic, on_message, qos)
    return received


class Stream:
    """Something published at ``rate`` on an absolute schedule, from a timer of the probe: a
    late callback publishes the rounds it missed (up to ``CATCH_UP``; older ones are
    skipped and counted). ``rounds`` counts the published ones."""

    def __init__(self, ros: RosProbe, rate: float, publish: Callable[[int, int], None]) -> None:
        self.rounds = 0
        self.skipped = 0
        self._ros = ros
        self._rate = rate
        self._publish = publish
        self._t0 = time.monotonic()
        self._timer = ros.node.create_timer(1.0 / rate, self._on_timer)

    def _on_timer(self) -> None:
        due = math.floor((time.monotonic() - self._t0) * self._rate) + 1
        behind = due - self.rounds - self.skipped
        if behind > CATCH_UP:
            self.skipped += behind - CATCH_UP
        now_ns = time.time_ns()
        while self.rounds + self.skipped < due:
            self._publish(self.rounds, now_ns)
            self.rounds += 1

    def stop(self) -> None:
        self._ros.node.destroy_timer(self._timer)


class Driver:
    """StepCommand walk, stride_x 0.1 m at 20 Hz (``walk`` false: stop), as teleop sends."""

    def __init__(self, ros: RosProbe) -> None:
        self.walk = True
        self._pub = ros.publisher(StepCommand, "step_command")
        self.stream = Stream(ros, 20.0, self._send)

    def _send(self, _k: int, now_ns: int) -> None:
        self._pub.publish(StepCommand(
            header=Header(stamp=time_msg(now_ns), frame_id=PROBE_FRAME), walk=self.walk,
            stride_x=STRIDE_X if self.walk else 0.0,
        ))


@dataclass
class Walk:
    """The walking graph of a scenario and what the probe receives from it."""

    joints: Received
    base: Received
    diagnostics: Received
    stabilizer: NodeProcess
    walk_generator: NodeProcess
    driver: Driver

    def processes(self) -> tuple[NodeProcess, ...]:
        return self.stabilizer, self.walk_generator

    def base_x(self) -> float:
        return float(self.base.messages[-1].pose.position.x) if self.base.messages else math.nan


def receive(ros: RosProbe) -> tuple[Received, Received, Received]:
    """joint_states, base_pose (best effort) and /diagnostics, subscribed before the nodes
    start."""
    return (subscribe_best_effort(ros, JointState, "joint_states"),
            subscribe_best_effort(ros, PoseStamped, "base_pose"),
            ros.subscribe(DiagnosticArray, "/diagnostics", depth=100))


def start_walk(ros: RosProbe, nodes: NodeProcesses, *, walked: float = 0.05) -> Walk:
    """Stabilizer and walk generator up, the driver sending, the base ``walked`` m forward."""
    joints, base, diagnostics = receive(ros)
    stabilizer = start_stabilizer(nodes)
    walk_generator = start_walk_generator(nodes)
    require(ros.wait_for(lambda: len(joints) > 20 and len(base) > 0, timeout=90.0),
            "no joint_states / base_pose from the walk graph", stabilizer, walk_generator)
    driver = Driver(ros)
    x0 = float(base.messages[-1].pose.position.x)
    walk = Walk(joints, base, diagnostics, stabilizer, walk_generator, driver)
    require(ros.wait_for(lambda: walk.base_x() > x0 + walked, timeout=30.0),
            f"the base did not walk {walked} m forward", stabilizer, walk_generator)
    return walk


def alive(*procs: NodeProcess) -> bool:
    return all(p.popen.poll() is None for p in procs)


# ---- hostile samples ------------------------------------------------------------------------
def _stamp_of(k: int, now_ns: int) -> int:
    return (now_ns, 0, now_ns + FUTURE_NS)[(k // 32) % 3]


def wrench_msg(frame: str, stamp: int, values: Sequence[float]) -> WrenchStamped:
    msg = WrenchStamped(header=Header(stamp=time_msg(stamp), frame_id=frame))
    f, t = msg.wrench.force, msg.wrench.torque
    f.x, f.y, f.z, t.x, t.y, t.z = values
    return msg


def imu_msg(frame: str, stamp: int, values: Sequence[float]) -> Imu:
    """Orientation x, y, z, w and angular velocity x, y, z; gravity as acceleration."""
    msg = Imu(header=Header(stamp=time_msg(stamp), frame_id=frame))
    o, w = msg.orientation, msg.angular_velocity
    o.x, o.y, o.z, o.w, w.x, w.y, w.z = values
    msg.linear_acceleration.z = 9.81
    return msg


def garbage_wrench(k: int, own: str, other: str, now_ns: int,
                   ideal: Sequence[float]) -> WrenchStamped:
    """Sample k of one foot's rotating mix: every fifth the ``ideal`` reading; else a hostile
    value in one field or all six, in the foot's frame, '', an unknown one or the other
    foot's, stamped now, at 0 or 11 days ahead (the periods are coprime: every combination
    comes)."""
    if k % 5 == 0:
        return wrench_msg(own, now_ns, ideal)
    frame = (own, "", "nonexistent_link", other)[(k // 8) % 4]
    values = list(ideal)
    where = k % 7
    for i in range(6) if where == 6 else (where,):
        values[i] = HOSTILE[k % len(HOSTILE)]
    return wrench_msg(frame, _stamp_of(k, now_ns), values)


def garbage_imu(k: int, now_ns: int, ideal: Sequence[float]) -> Imu:
    """Sample k of the IMU's rotating mix: every fifth the ``ideal`` orientation, at rest;
    else that one, a zero, non-unit or nearly unit quaternion, with a hostile value in one
    field, in all of them or in none, frames and stamps as for the wrenches."""
    if k % 5 == 0:
        return imu_msg("imu_link", now_ns, (*ideal, 0.0, 0.0, 0.0))
    frame = ("imu_link", "", "nonexistent_link", "left_sole_link")[(k // 8) % 4]
    quaternion = (ideal, (0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 2.0),
                  (0.65, 0.65, 0.65, 0.65), (0.0, 0.0, 0.0, 1.05))[(k // 96) % 5]
    values = [*quaternion, 0.0, 0.0, 0.0]
    where = k % 9  # 0..6 one field, 7 all, 8 none
    for i in range(7) if where == 7 else (where,) if where < 7 else ():
        values[i] = HOSTILE[k % len(HOSTILE)]
    return imu_msg(frame, _stamp_of(k, now_ns), values)


def garbage_step_command(k: int) -> StepCommand:
    """A hostile value in one of stride_x, stride_y, turn or all three; walk mostly on."""
    values = [STRIDE_X, 0.0, 0.0]
    where = k % 4
    for i in range(3) if where == 3 else (where,):
        values[i] = HOSTILE[k % len(HOSTILE)]
    return StepCommand(header=Header(frame_id=PROBE_FRAME), walk=k % 3 != 0,
                       stride_x=values[0], stride_y=values[1], turn=values[2])


def garbage_twist(k: int) -> Twist:
    msg = Twist()
    fields = (msg.linear, "x"), (msg.linear, "y"), (msg.linear, "z"), (msg.angular, "x"), (
        msg.angular, "y"), (msg.angular, "z")
    where = k % 7
    for obj, name in fields if where == 6 else (fields[where],):
        setattr(obj, name, HOSTILE[k % len(HOSTILE)])
    return msg


def garbage_joy(k: int, rng: random.Random) -> Joy:
    """Axes of 0 to 64 entries, hostile or anywhere in [-2, 2]; buttons 0/1 or int32
    extremes (pressing walk and enable now and then)."""
    count = (0, 2, 8, 64)[k % 4]
    axes = [HOSTILE_F32[k % len(HOSTILE_F32)] if rng.random() < 0.3 else rng.uniform(-2, 2)
            for _ in range(count)]
    buttons = [rng.choice((0, 1, 1, *INT32)) for _ in range((0, 4, 12, 64)[(k // 4) % 4])]
    return Joy(header=Header(frame_id=PROBE_FRAME), axes=axes, buttons=buttons)


class SensorStream:
    """imu, left_foot_wrench and right_foot_wrench at ``rate``, one message of each per round:
    the hostile mix while ``hostile``, else plausible samples only (``IdealSensors`` at the
    last walk_target). Reliable, as the stabilizer subscribes them."""

    def __init__(self, ros: RosProbe, rate: float) -> None:
        self.hostile = False
        self._ideal = IdealSensors.of(None)
        ros.node.create_subscription(
            WalkTarget, "walk_target", self._on_target,
            QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
        self._imu = ros.publisher(Imu, "imu")
        self._left = ros.publisher(WrenchStamped, "left_foot_wrench")
        self._right = ros.publisher(WrenchStamped, "right_foot_wrench")
        for pub in (self._imu, self._left, self._right):
            require(ros.wait_for_subscriber(pub), f"no subscriber on {pub.topic_name}")
        self.stream = Stream(ros, rate, self._send)

    def _on_target(self, msg: WalkTarget) -> None:
        self._ideal = IdealSensors.of(msg)

    def _send(self, k: int, now_ns: int) -> None:
        left, right, ideal = "left_sole_link", "right_sole_link", self._ideal
        if self.hostile:
            self._imu.publish(garbage_imu(k, now_ns, ideal.imu))
            self._left.publish(garbage_wrench(k, left, right, now_ns, ideal.left))
            self._right.publish(garbage_wrench(k, right, left, now_ns, ideal.right))
        else:
            self._imu.publish(imu_msg("imu_link", now_ns, (*ideal.imu, 0.0, 0.0, 0.0)))
            self._left.publish(wrench_msg(left, now_ns, ideal.left))
            self._right.publish(wrench_msg(right, now_ns, ideal.right))


# ---- the scenarios --------------------------------------------------------------------------
class Result(Protocol):
    def lines(self) -> list[str]: ...

    def items(self) -> dict[str, str]: ...


@dataclass(frozen=True)
class GarbageResult:
    seconds: float
    rounds: int  # garbage rounds published (one message on each of the three topics)
    skipped: int
    joints_before: JointCheck  # plausible sensor data only, before the garbage
    joints: JointCheck  # from the garbage's start to the end of the recovery
    joints_after: JointCheck  # the recovery alone: plausible data again
    base: BaseCheck
    rejected_imu: str
    rejected_wrench: str
    feedback_before: tuple[float, float]  # inclination_correction, com_offset: largest |.|
    feedback_after: tuple[float, float]  # the same once plausible data came back
    alive: bool

    def lines(self) -> list[str]:
        return [
            f"garbage sensors: {self.seconds:.1f} s, {self.rounds} rounds of imu + 2 wrenches "
            f"({self.rounds / self.seconds:.0f} Hz each; {self.skipped} late rounds skipped)",
            f"  before         {self.joints_before.line()}",
            f"  joint_states   {self.joints.line()}",
            f"  after          {self.joints_after.line()}",
            f"  base_pose      {self.base.line()}",
            f"  rejected       imu {self.rejected_imu}, wrench {self.rejected_wrench}",
            f"  feedback       inclination_correction / com_offset before "
            f"{self.feedback_before[0]:.4g} rad / {self.feedback_before[1]:.4g} m; after, with "
            f"plausible data again {self.feedback_after[0]:.4g} rad / "
            f"{self.feedback_after[1]:.4g} m",
            f"  nodes alive    {self.alive}",
        ]

    def items(self) -> dict[str, str]:
        return {
            "garbage non-finite": str(self.joints.non_finite + self.base.non_finite),
            "garbage outside limits": str(self.joints.outside_limits),
            "garbage step/limit": f"{self.joints.step_ratio:.2f}",
            "garbage efforts clipped": str(self.joints.efforts_at_limit),
            "garbage com_offset after": f"{self.feedback_after[1]:.3g} m",
        }


def _feedback(diagnostics: Received, ros: RosProbe, procs: Sequence[NodeProcess]) -> tuple[
        float, float]:
    """inclination_correction and com_offset of the next stabilizer diagnostics (|.| max)."""
    asked = time.monotonic()
    require(ros.wait_for(lambda: bool(status_values(diagnostics, "stabilizer", asked)), 5.0),
            "no stabilizer diagnostics", *procs)
    values = status_values(diagnostics, "stabilizer", asked)
    return (vector_norm(values.get("inclination_correction")),
            vector_norm(values.get("com_offset")))


def garbage_sensors(ros: RosProbe, nodes: NodeProcesses, seconds: float = 60.0,
                    settle: float = 3.0, rate: float = 1000.0) -> GarbageResult:
    """Plausible sensors for ``settle`` s, the hostile mix for ``seconds``, plausible again."""
    walk = start_walk(ros, nodes)
    sensors = SensorStream(ros, rate)
    plausible = time.monotonic()
    ros.spin_for(settle)
    before = _feedback(walk.diagnostics, ros, walk.processes())
    start, rounds0, skipped0 = time.monotonic(), sensors.stream.rounds, sensors.stream.skipped
    sensors.hostile = True
    ros.spin_for(seconds)
    sensors.hostile = False
    stopped = time.monotonic()
    rounds, skipped = sensors.stream.rounds - rounds0, sensors.stream.skipped - skipped0
    ros.spin_for(settle)
    after = _feedback(walk.diagnostics, ros, walk.processes())
    sensors.stream.stop()
    status = status_values(walk.diagnostics, "stabilizer")
    series = JointSeries.of(walk.joints)
    return GarbageResult(
        seconds, rounds, skipped, check_joints(series.arrived(plausible, start)),
        check_joints(series.arrived(start)), check_joints(series.arrived(stopped)),
        check_base(walk.base, start), status.get("rejected_imu", "?"),
        status.get("rejected_wrench", "?"), before, after, alive(*walk.processes()),
    )


@dataclass(frozen=True)
class RestartResult:
    node: str
    down: float  # [s] from the kill to the new process
    resumed_after: float  # [s] from the new process to the first joint_states (nan: never)
    joints: JointCheck  # from 1 s before the kill to the end
    base: BaseCheck
    x_before: float  # [m] base x of the last base_pose before the kill
    x_first: float  # the first after the restart
    x_min: float  # the least after the restart
    x_end: float
    alive: bool

    def lines(self) -> list[str]:
        return [
            f"kill -9 {self.node}, a new one {self.down:.1f} s later; joint_states again "
            f"{self.resumed_after:.2f} s after that",
            f"  joint_states   {self.joints.line()}",
            f"  base_pose      {self.base.line()}",
            f"  base x         before the kill {self.x_before:.3f} m; after the restart: "
            f"first {self.x_first:.3f}, least {self.x_min:.3f}, last {self.x_end:.3f} m "
            f"(least - before {self.x_min - self.x_before:+.3f} m)",
            f"  nodes alive    {self.alive}",
        ]

    def items(self) -> dict[str, str]:
        name = self.node.replace("_", " ")
        return {
            f"{name} restart step/limit": f"{self.joints.step_ratio:.2f}",
            f"{name} restart effort/limit": f"{self.joints.effort_ratio:.2f}",
            f"{name} restart base x drop": f"{self.x_min - self.x_before:+.3f} m",
        }


def restart(ros: RosProbe, nodes: NodeProcesses, node: str, *, walked: float = 0.25,
            down: float = 1.0, after: float = 3.0) -> RestartResult:
    """Walk ``walked`` m, kill -9 ``node`` (walk_generator or stabilizer), start a new one
    ``down`` s later, then walk on for ``after`` s from the first joint_states."""
    walk = start_walk(ros, nodes, walked=walked)
    starts = {"walk_generator": start_walk_generator, "stabilizer": start_stabilizer}
    victim = walk.walk_generator if node == "walk_generator" else walk.stabilizer
    killed = time.monotonic()
    x_before = walk.base_x()
    victim.signal(signal.SIGKILL)
    victim.wait(5.0)
    ros.spin_for(down)
    restarted = time.monotonic()
    new = starts[node](nodes)
    if node == "walk_generator":
        walk.walk_generator = new
    else:
        walk.stabilizer = new
    resumed = ros.wait_for(lambda: walk.joints.arrivals[-1] > restarted, timeout=90.0)
    resumed_after = walk.joints.arrivals[-1] - restarted if resumed else math.nan
    if resumed:
        ros.spin_for(after)
    pose, _ = base_positions(walk.base, restarted)
    xs = pose[:, 0] if len(pose) else np.array([math.nan])
    return RestartResult(
        node, restarted - killed, resumed_after,
        check_joints(JointSeries.of(walk.joints).arrived(killed - 1.0)),
        check_base(walk.base, killed - 1.0), x_before, float(xs[0]), float(np.min(xs)),
        float(xs[-1]), alive(*walk.processes()),
    )


@dataclass(frozen=True)
class GapResult:
    gaps_ms: tuple[int, ...]
    sent: int
    late: int  # targets the probe's timer was too late to send (unplanned gaps)
    steady: JointCheck  # the second before the first gap
    around: tuple[JointCheck, ...]  # per gap: from the last target before it to 0.3 s after
    alive: bool

    def lines(self) -> list[str]:
        out = [f"target gaps: stabilizer alone, {self.sent} WalkTargets at 200 Hz from the walk "
               f"generator core ({self.late} too late, left out); a gap is the stamp interval "
               "between two targets sent",
               f"  steady         {self.steady.line()}"]
        out += [f"  gap {g:3d} ms     {c.line()}"
                for g, c in zip(self.gaps_ms, self.around, strict=True)]
        return [*out, f"  node alive     {self.alive}"]

    def items(self) -> dict[str, str]:
        return {f"gap {g} ms step/limit, effort/limit": f"{c.step_ratio:.2f}, {c.effort_ratio:.2f}"
                for g, c in zip(self.gaps_ms, self.around, strict=True)}


def _walk_targets(seconds: float) -> list[Any]:
    """Samples of a walk from rest, stride_x 0.1 m, from the walk generator core."""
    from lipm_common.step_command import StepCommand as CoreCommand
    from lipm_walk_gen.generator import WalkGenerator
    from lipm_walk_gen.params import WalkParams

    gen = WalkGenerator(WalkParams.defaults())
    gen.set_command(CoreCommand(walk=True, stride_x=STRIDE_X))
    return [gen.sample(k / RATE) for k in range(int(seconds * RATE) + 1)]


def target_gap(ros: RosProbe, nodes: NodeProcesses, gaps_ms: Sequence[int] = (20, 50, 80, 100),
               *, lead: float = 3.0, spacing: float = 1.5) -> GapResult:
    """A stabilizer fed the walk on the pattern clock, with the targets of each gap left out
    (the first gap ``lead`` s into the walk, then every ``spacing`` s)."""
    from rclpy.serialization import serialize_message

    from lipm_walk_gen.messages import fill_walk_target, pattern_stamp

    joints = subscribe_best_effort(ros, JointState, "joint_states")
    proc = start_stabilizer(nodes)
    pub = ros.publisher(WalkTarget, "walk_target", depth=100)
    require(ros.wait_for_subscriber(pub, timeout=90.0), "no stabilizer on walk_target", proc)
    ros.spin_for(0.5)  # let discovery settle on both sides
    starts = [round((lead + i * spacing) * RATE) for i in range(len(gaps_ms))]
    left_out = {k + j for k, g in zip(starts, gaps_ms, strict=True)
                for j in range(1, round(g * 1e-3 * RATE))}
    samples = _walk_targets(lead + spacing * len(gaps_ms) + 0.5)
    origin = time.time_ns()
    messages = [serialize_message(fill_walk_target(
        WalkTarget(), Header(stamp=pattern_stamp(origin, s.t), frame_id="odom"), s, origin))
        for s in samples]
    sent = []

    def send(k: int, _now_ns: int) -> None:
        if k < len(messages) and k not in left_out:
            pub.publish(messages[k])
            sent.append(k)

    stream = Stream(ros, RATE, send)
    ros.wait_for(lambda: stream.rounds >= len(messages), timeout=len(messages) / RATE + 30.0)
    stream.stop()
    ros.spin_for(1.0)
    series = JointSeries.of(joints)
    k_of = np.rint((series.stamp_ns - origin) / PERIOD_NS)
    steady = series.where((k_of >= starts[0] - RATE) & (k_of <= starts[0]))
    around = tuple(check_joints(series.where((k_of >= k) & (k_of <= k + 0.3 * RATE + g / 5)))
                   for k, g in zip(starts, gaps_ms, strict=True))
    return GapResult(tuple(gaps_ms), len(sent), stream.skipped, check_joints(steady), around,
                     alive(proc))


@dataclass(frozen=True)
class FloodResult:
    seconds: float
    rounds: int  # rounds of step_command + cmd_vel + joy
    joints: JointCheck
    targets: int
    targets_non_finite: int  # WalkTargets with a non-finite number
    teleop_commands: int
    teleop_out_of_range: int  # non-finite or beyond the profile's full-deflection strides
    rejected_commands: str
    alive: bool

    def lines(self) -> list[str]:
        return [
            f"floods: {self.seconds:.1f} s of step_command + cmd_vel + joy, {self.rounds} rounds "
            f"({self.rounds / self.seconds:.0f} Hz each)",
            f"  joint_states   {self.joints.line()}",
            f"  walk_target    {self.targets} msgs, {self.targets_non_finite} with a non-finite "
            f"number; walk_generator rejected_commands {self.rejected_commands}",
            f"  teleop         {self.teleop_commands} step_commands, "
            f"{self.teleop_out_of_range} non-finite or out of range",
            f"  nodes alive    {self.alive}",
        ]

    def items(self) -> dict[str, str]:
        return {"floods non-finite": str(self.joints.non_finite + self.targets_non_finite
                                         + self.teleop_out_of_range),
                "floods step/limit": f"{self.joints.step_ratio:.2f}"}


def _target_finite(m: WalkTarget) -> bool:
    values = [m.com.x, m.com.y, m.com.z, m.com_velocity.x, m.com_velocity.y,
              m.com_acceleration.x, m.com_acceleration.y, m.zmp.x, m.zmp.y, m.zmp.z, m.phase]
    for pose in (m.left_foot, m.right_foot):
        p, o = pose.position, pose.orientation
        values += [p.x, p.y, p.z, o.x, o.y, o.z, o.w]
    o = m.base_orientation
    return all(math.isfinite(v) for v in (*values, o.x, o.y, o.z, o.w))


def floods(ros: RosProbe, nodes: NodeProcesses, seconds: float = 60.0,
           rate: float = 1000.0) -> FloodResult:
    """Garbage StepCommand, cmd_vel and joy (teleop's input) at ``rate`` while walking."""
    from lipm_teleop.params import load_params

    targets = subscribe_best_effort(ros, WalkTarget, "walk_target")
    commands = ros.subscribe(StepCommand, "step_command")
    teleop = nodes.start("lipm_teleop", "teleop")
    walk = start_walk(ros, nodes)
    step_pub = ros.publisher(StepCommand, "step_command")
    twist_pub = ros.publisher(Twist, "cmd_vel")
    joy_pub = ros.publisher(Joy, "joy")
    require(ros.wait_for_subscriber(joy_pub), "teleop does not subscribe joy", teleop)
    rng = random.Random(7)

    def send(k: int, _now_ns: int) -> None:
        step_pub.publish(garbage_step_command(k))
        twist_pub.publish(garbage_twist(k))
        joy_pub.publish(garbage_joy(k, rng))

    start = time.monotonic()
    stream = Stream(ros, rate, send)
    ros.spin_for(seconds)
    stream.stop()
    ros.spin_for(1.0)
    p = load_params({})  # teleop's default profile, as started
    bounds = abs(p.scale_stride_x), abs(p.scale_stride_y), abs(p.scale_turn)
    teleop_cmds = [m for m, t in zip(commands.messages, commands.arrivals, strict=True)
                   if t >= start and m.header.frame_id != PROBE_FRAME]
    bad = sum(not all(math.isfinite(v) and abs(v) <= b + 1e-9 for v, b in zip(
        (m.stride_x, m.stride_y, m.turn), bounds, strict=True)) for m in teleop_cmds)
    floods_targets = [m for m, t in zip(targets.messages, targets.arrivals, strict=True)
                      if t >= start]
    return FloodResult(
        seconds, stream.rounds, check_joints(JointSeries.of(walk.joints).arrived(start)),
        len(floods_targets), sum(not _target_finite(m) for m in floods_targets),
        len(teleop_cmds), bad,
        status_values(walk.diagnostics, "walk_generator").get("rejected_commands", "?"),
        alive(teleop, *walk.processes()),
    )


FUZZ_VALUES: tuple[Any, ...] = (
    math.nan, math.inf, -math.inf, DBL_MAX, -DBL_MAX, 1e300, -1e300, 5e-324, -1.0, 0.0, 1e-9,
    2**63 - 1, -(2**63), 0, -1, 7, True, False, "", "nan", "inf", "abc", "1e308", "talos",
    [math.nan], [1.0, 2.0], ["x", "y"], [True], [1, 2],
)


@dataclass(frozen=True)
class FuzzResult:
    seconds: float
    accepted: dict[str, int]  # by node
    refused: dict[str, int]
    unanswered: dict[str, int]
    accepted_examples: dict[str, list[str]]
    joints: JointCheck
    alive: bool

    def lines(self) -> list[str]:
        out = [f"parameter fuzz: {self.seconds:.1f} s of SetParameters while walking"]
        for node in self.accepted:
            examples = ", ".join(self.accepted_examples[node][:8]) or "-"
            out.append(f"  {node:<15}accepted {self.accepted[node]}, refused "
                       f"{self.refused[node]}, unanswered {self.unanswered[node]}; accepted: "
                       f"{examples}")
        return [*out, f"  joint_states   {self.joints.line()}", f"  nodes alive    {self.alive}"]

    def items(self) -> dict[str, str]:
        return {f"fuzz {n} accepted/refused": f"{self.accepted[n]}/{self.refused[n]}"
                for n in self.accepted}


def param_fuzz(ros: RosProbe, nodes: NodeProcesses, seconds: float = 60.0,
               seed: int = 1) -> FuzzResult:
    """Random SetParameters requests (``ros2 param set``'s service) to both nodes: declared
    and unknown names, values of every parameter type (use_sim_time is left alone: a node set
    to a clock nobody publishes stops, as asked)."""
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    from lipm_stabilizer.params import SPECS as STABILIZER_SPECS
    from lipm_walk_gen.params import SPECS as WALK_SPECS

    walk = start_walk(ros, nodes)
    names = {"walk_generator": [s.name for s in WALK_SPECS] + ["no_such_parameter"],
             "stabilizer": [s.name for s in STABILIZER_SPECS] + ["no_such_parameter"]}
    clients = {n: AsyncParameterClient(ros.node, n) for n in names}
    for n, client in clients.items():
        require(client.wait_for_services(timeout_sec=10.0), f"no parameter services of {n}",
                *walk.processes())
    counts: dict[str, dict[str, int]] = {n: {"ok": 0, "no": 0, "none": 0} for n in names}
    examples: dict[str, list[str]] = {n: [] for n in names}
    rng = random.Random(seed)
    start = time.monotonic()
    while time.monotonic() - start < seconds and alive(*walk.processes()):
        node = rng.choice(list(names))
        name, value = rng.choice(names[node]), rng.choice(FUZZ_VALUES)
        future = clients[node].set_parameters([Parameter(name, value=value)])
        if not ros.wait_for(future.done, timeout=5.0) or future.result() is None:
            counts[node]["none"] += 1
            continue
        if future.result().results[0].successful:
            counts[node]["ok"] += 1
            examples[node].append(f"{name}={value!r}")
        else:
            counts[node]["no"] += 1
    elapsed = time.monotonic() - start
    ros.spin_for(1.0)
    return FuzzResult(
        elapsed, {n: c["ok"] for n, c in counts.items()}, {n: c["no"] for n, c in counts.items()},
        {n: c["none"] for n, c in counts.items()}, examples,
        check_joints(JointSeries.of(walk.joints).arrived(start)), alive(*walk.processes()),
    )


def rss_mb(pid: int) -> float:
    """Resident set size of a process [MB] (NaN once it is gone)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return math.nan
    kb = next((line.split()[1] for line in status.splitlines() if line.startswith("VmRSS:")), "")
    return int(kb) / 1024.0 if kb else math.nan


@dataclass(frozen=True)
class SoakResult:
    seconds: float
    rss: dict[str, tuple[float, float, float]]  # node: MB at start, at end, slope MB/min
    joints: JointCheck
    alive: bool

    def lines(self) -> list[str]:
        out = [f"soak: {self.seconds:.0f} s walking (on 4 s, off 2 s), RSS sampled every second"]
        out += [f"  {n:<15}RSS {a:.1f} MB -> {b:.1f} MB, slope {s:+.3f} MB/min"
                for n, (a, b, s) in self.rss.items()]
        return [*out, f"  joint_states   {self.joints.line()}", f"  nodes alive    {self.alive}"]

    def items(self) -> dict[str, str]:
        return {f"soak {n} RSS slope": f"{s:+.2f} MB/min" for n, (_, _, s) in self.rss.items()}


def soak(ros: RosProbe, nodes: NodeProcesses, seconds: float = 60.0, on: float = 4.0,
         off: float = 2.0) -> SoakResult:
    """Walk and stop in turn; the joint_states are checked each second and let go (a long
    soak would otherwise keep every message)."""
    walk = start_walk(ros, nodes)
    procs = {"walk_generator": walk.walk_generator, "stabilizer": walk.stabilizer}
    minutes: list[float] = []
    rss: dict[str, list[float]] = {n: [] for n in procs}
    check: JointCheck | None = None
    start = time.monotonic()
    while (now := time.monotonic()) - start < seconds:
        walk.driver.walk = (now - start) % (on + off) < on
        minutes.append((now - start) / 60.0)
        for n, p in procs.items():
            rss[n].append(rss_mb(p.popen.pid))
        ros.spin_for(1.0)
        chunk = check_joints(JointSeries.of(walk.joints), carried=0 if check is None else 1)
        check = chunk if check is None else merge(check, chunk)
        del walk.joints.messages[:-1], walk.joints.arrivals[:-1]
    assert check is not None
    t = np.array(minutes)

    def trend(mb: list[float]) -> tuple[float, float, float]:
        y = np.array(mb)
        ok = np.isfinite(y)
        slope = float(np.polyfit(t[ok], y[ok], 1)[0]) if ok.sum() >= 2 else math.nan
        return float(y[0]), float(y[-1]), slope

    return SoakResult(time.monotonic() - start, {n: trend(v) for n, v in rss.items()}, check,
                      alive(*walk.processes()))


# ---- join stall -----------------------------------------------------------------------------
JOIN_STALL = "join-stall"
STALL_GAP = 0.02  # [s] a joint_states gap a 200 Hz consumer notices: four periods missing
JOINER = Path(__file__).with_name("_stall_joiner.py")
SLEEPER = Path(__file__).with_name("_stall_sleeper.py")


def shm_env(env: dict[str, str]) -> dict[str, str]:
    """``env`` as a default shell has it: range LOCALHOST and no profile, under which
    rmw_fastrtps installs Fast DDS's shared-memory transport."""
    shm = {k: v for k, v in env.items() if k != PROFILE_VARIABLE}
    shm["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    return shm


def transport(env: dict[str, str]) -> str:
    """Discovery range and Fast DDS profile of ``env``: which transports its processes get."""
    profile = Path(env[PROFILE_VARIABLE]).name if env.get(PROFILE_VARIABLE) else "no profile"
    return f"{env.get('ROS_AUTOMATIC_DISCOVERY_RANGE', 'no range')} + {profile}"


def spawn(nodes: NodeProcesses, name: str, argv: list[str], env: dict[str, str]) -> NodeProcess:
    """``argv`` in a session of its own, logged and stopped (its group) with the nodes."""
    log_path = nodes.log_dir / f"{name}-{len(nodes.started)}.log"
    with log_path.open("wb") as log:
        popen = subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT,
                                 start_new_session=True)
    proc = NodeProcess(argv, popen, log_path)
    nodes.started.append(proc)
    return proc


def joiner(j: int, env: dict[str, str]) -> tuple[str, list[str]]:
    """Kind and command line of the j-th joining process: an rclpy node subscribing
    joint_states for 2 s, every other one ``ros2 topic list`` (the tool a user starts, if the
    CLI is there)."""
    ros2 = shutil.which("ros2", path=env.get("PATH"))
    if j % 2 and ros2:
        return "ros2 topic list", [ros2, "topic", "list", "--no-daemon"]
    return "rclpy node", [sys.executable, str(JOINER), "2.0"]


@dataclass(frozen=True)
class StallRun:
    """One run's figures over its window, from the first join to the tail after the last."""

    joints: JointCheck  # longest_silence: arrivals here; largest_stamp_gap: the graph's output
    gaps_over: int  # arrival gaps > STALL_GAP
    after_join: float  # [s] from the latest join to the longest arrival gap
    join_kind: str  # of that join
    sleeper: float  # [s] the sleeper's longest wake-up gap
    alive: bool

    def line(self) -> str:
        j = self.joints
        return (f"joint_states longest gap {j.longest_silence * 1e3:6.1f} ms "
                f"({self.after_join:.2f} s after a {self.join_kind} join), stamps "
                f"{j.largest_stamp_gap * 1e3:6.1f} ms, {self.gaps_over} gaps > "
                f"{STALL_GAP * 1e3:.0f} ms, {j.messages} msgs; sleeper "
                f"{self.sleeper * 1e3:6.1f} ms; nodes alive {self.alive}")


def join_stall_run(ros: RosProbe, nodes: NodeProcesses, joiners_env: dict[str, str], *,
                   joins: int = 8, every: float = 3.0, tail: float = 3.0,
                   lead: float = 1.0) -> StallRun:
    """The walk, then a ROS process joining every ``every`` s from ``lead`` s on (the sleeper
    is up by then); measured until ``tail`` s after the last join, the stall coming 0.3-3 s
    after one."""
    walk = start_walk(ros, nodes)
    start = time.monotonic() + lead
    end = start + (joins - 1) * every + tail
    sleeper = spawn(nodes, "sleeper", [sys.executable, str(SLEEPER), f"{start:.6f}",
                                       f"{end:.6f}"], nodes.env)
    joined: list[tuple[float, str]] = []
    gc.collect()
    gc.disable()  # this receiver's full collections (30-180 ms with the messages it keeps)
    try:  # would be measured as joint_states gaps
        for j in range(joins):
            ros.spin_for(start + j * every - time.monotonic())
            kind, argv = joiner(j, joiners_env)
            joined.append((time.monotonic(), kind))
            spawn(nodes, f"join{j}", argv, joiners_env)
        ros.spin_for(end - time.monotonic())
    finally:
        gc.enable()
    require(sleeper.wait(5.0) == 0, "the sleeper did not finish", sleeper)
    series = JointSeries.of(walk.joints).arrived(joined[0][0], end)
    require(len(series.arrival) > 1, "no joint_states during the joins", *walk.processes())
    gaps = np.diff(series.arrival)
    i = int(np.argmax(gaps))
    at, kind = max((t, k) for t, k in joined if t <= series.arrival[i + 1])  # the gap's end
    return StallRun(check_joints(series), int(np.count_nonzero(gaps > STALL_GAP)),
                    series.arrival[i] - at, kind, float(sleeper.output()),
                    alive(*walk.processes()))


@dataclass(frozen=True)
class JoinStallResult:
    runs: tuple[StallRun, ...]

    def worst(self, figure: Callable[[StallRun], float]) -> float:
        return max(figure(r) for r in self.runs)

    def counts(self) -> tuple[int, int]:
        """Runs with the longest gap under STALL_GAP; runs whose sleeper saw more."""
        return (sum(r.joints.longest_silence < STALL_GAP for r in self.runs),
                sum(r.sleeper > STALL_GAP for r in self.runs))

    def lines(self) -> list[str]:
        n, ms = len(self.runs), f"{STALL_GAP * 1e3:.0f} ms"
        under, frozen = self.counts()
        worst = max(self.runs, key=lambda r: r.joints.longest_silence)
        stamps = self.worst(lambda r: r.joints.largest_stamp_gap)
        return [
            f"join stall, {n} runs; the worst: {worst.line()}",
            f"  worst of the runs  stamp gap {stamps * 1e3:.1f} ms, "
            f"{self.worst(lambda r: r.gaps_over):.0f} gaps > {ms}, sleeper "
            f"{self.worst(lambda r: r.sleeper) * 1e3:.1f} ms",
            f"  runs with the longest gap < {ms}: {under}/{n}; runs where the sleeper saw > {ms}: "
            f"{frozen}/{n}",
        ]

    def items(self) -> dict[str, str]:
        n = len(self.runs)
        under, frozen = self.counts()
        return {
            "join-stall longest gap":
                f"{self.worst(lambda r: r.joints.longest_silence) * 1e3:.0f} ms",
            "join-stall runs under 20 ms": f"{under}/{n}",
            "join-stall runs sleeper over 20 ms": f"{frozen}/{n}",
        }


def join_stall(nodes: NodeProcesses, joiners_env: dict[str, str], runs: int) -> JoinStallResult:
    """``runs`` runs of ``join_stall_run``, each with a probe and a graph of its own (the
    stall comes while participants are new to each other); each run's line printed as it
    ends, the runs taking minutes."""
    print(f"join stall: {runs} runs; graph and this receiver {transport(nodes.env)}, joiners "
          f"{transport(joiners_env)}", flush=True)
    done: list[StallRun] = []
    for i in range(runs):
        try:
            with probe("reliability_probe") as ros:
                done.append(join_stall_run(ros, nodes, joiners_env))
        finally:
            nodes.stop_all()
        print(f"  run {i + 1:2d}  {done[-1].line()}", flush=True)
    return JoinStallResult(tuple(done))


SCENARIOS: dict[str, Callable[[RosProbe, NodeProcesses, float], Result]] = {
    "garbage-sensors": garbage_sensors,
    "restart-walk-generator": lambda ros, nodes, _s: restart(ros, nodes, "walk_generator"),
    "restart-stabilizer": lambda ros, nodes, _s: restart(ros, nodes, "stabilizer"),
    "target-gap": lambda ros, nodes, _s: target_gap(ros, nodes),
    "floods": floods,
    "param-fuzz": param_fuzz,
    "soak": soak,
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    names = (*SCENARIOS, JOIN_STALL)
    parser.add_argument("scenarios", nargs="*", metavar="scenario", help=", ".join(names))
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--runs", type=int, default=10, help="runs of join-stall")
    shm = parser.add_mutually_exclusive_group()
    shm.add_argument("--joiners-shm", action="store_true",
                     help="join-stall's joiners (only) with LOCALHOST and no profile")
    shm.add_argument("--shm", action="store_true",
                     help="every process with LOCALHOST and no profile (shared memory)")
    parser.add_argument("--domain", type=int, help="ROS_DOMAIN_ID (default: from the PID)")
    args = parser.parse_args()
    unknown = sorted(set(args.scenarios) - set(names))
    if unknown:
        parser.error(f"unknown scenario {', '.join(unknown)}; known: {', '.join(names)}")
    env = isolated_ros_env()
    if args.domain is not None:
        env["ROS_DOMAIN_ID"] = str(args.domain)
    if args.shm:
        env = shm_env(env)
        os.environ.pop(PROFILE_VARIABLE, None)
    os.environ.update(env)  # this process's own node joins the same domain, the same way
    joiners_env = shm_env(env) if args.joiners_shm else env
    print(f"reliability suite, ROS domain {env['ROS_DOMAIN_ID']}, {transport(env)}; "
          f"{machine_note()}", flush=True)
    items: dict[str, str] = {}
    failed = 0
    for name in args.scenarios or names:
        log_dir = Path(tempfile.mkdtemp(prefix=f"reliability_{name}_"))
        nodes = NodeProcesses(env=env, log_dir=log_dir)
        began = time.monotonic()
        result: Result
        try:
            if name == JOIN_STALL:
                result = join_stall(nodes, joiners_env, args.runs)
            else:
                with probe("reliability_probe") as ros:
                    result = SCENARIOS[name](ros, nodes, args.seconds)
        except RuntimeError as err:
            failed += 1
            print(f"{name}: FAILED to run: {err}\n  logs in {log_dir}", flush=True)
            items[f"{name}"] = "failed to run"
            continue
        finally:
            nodes.stop_all()
        print("\n".join(result.lines()), flush=True)
        print(f"  ({time.monotonic() - began:.0f} s; logs in {log_dir})\n", flush=True)
        items.update(result.items())
    emit_summary("reliability", items)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
