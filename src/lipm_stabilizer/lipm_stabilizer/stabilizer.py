"""Per-tick stabilizer pipeline (paper 4.2): feedback -> corrected targets -> IK -> torques.

``Stabilizer.update`` takes one walk-target sample and returns the whole-body joint command.
Sensor data (``set_imu``, ``set_wrench``) is optional: without it, or when it is older than
``sensor_timeout`` at the target's stamp, the feedback states relax to zero and the output is
the pure feed-forward IK (bit-for-bit when no sensor data ever arrived).
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from .feedback import InclinationControl, WorldWrench, ZmpFeedback, tilt_of, zmp_from_wrenches
from .feedforward import SUPPORT_LEFT, SUPPORT_RIGHT, FeedForward, FeedForwardResult, load_shares
from .ik import IKSettings, WholeBodyIK
from .params import StabilizerParams
from .robot_model import RobotModel, load_robot, resolve_robot_files
from .stepping import StepAdjustment
from .vec3 import cross, finite

SIDES = ("left", "right")
_SUPPORTS = (0, SUPPORT_LEFT, SUPPORT_RIGHT)


def _vector(value: Any, size: int, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size != size or not finite(arr.tolist()):
        raise ValueError(f"{name} must be {size} finite numbers (got {value!r})")
    return arr


def _unit_quaternion(value: Any, name: str) -> np.ndarray:
    quat = _vector(value, 4, name)
    size = math.sqrt(float(quat @ quat))  # as np.linalg.norm: bit-identical normalisation
    if abs(size - 1.0) > 0.1:
        raise ValueError(f"{name} must be a unit quaternion x, y, z, w (norm {size:.3g})")
    return quat / size


def _rotation(quat_xyzw: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion x, y, z, w: Eigen's formula, on floats."""
    x, y, z, w = quat_xyzw.tolist()
    tx, ty, tz = 2.0 * x, 2.0 * y, 2.0 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return np.array(
        (
            (1.0 - (tyy + tzz), txy - twz, txz + twy),
            (txy + twz, 1.0 - (txx + tzz), tyz - twx),
            (txz - twy, tyz + twx, 1.0 - (txx + tyy)),
        )
    )


def _yaw(quat_xyzw: np.ndarray) -> float:
    """Heading of a unit quaternion: atan2(R[1, 0], R[0, 0]) with ``_rotation``'s terms."""
    x, y, z, w = quat_xyzw.tolist()
    ty, tz = 2.0 * y, 2.0 * z
    return math.atan2(ty * x + tz * w, 1.0 - (ty * y + tz * z))


# Target's vector fields in order: (field, part, size). Their 30 numbers in this order are
# ``Target.of_values``'s input, and the layout of lipm_msgs/WalkTarget from com on.
_LAYOUT = (
    ("com", None, 3),
    ("com_velocity", None, 3),
    ("com_acceleration", None, 3),
    ("zmp", None, 3),
    ("left_foot", "position", 3),
    ("left_foot", "orientation", 4),
    ("right_foot", "position", 3),
    ("right_foot", "orientation", 4),
    ("base_orientation", None, 4),
)
_STOPS = list(itertools.accumulate(size for _, _, size in _LAYOUT))
_SPANS = [  # (field, start, stop) in those numbers
    (field, stop - size, stop) for (field, _, size), stop in zip(_LAYOUT, _STOPS, strict=True)
]
_QUATERNIONS = [span for span in _SPANS if span[2] - span[1] == 4]


def _places() -> tuple[tuple[str, slice | tuple[slice, slice]], ...]:
    """Each Target field's place in those numbers: a slice, or (position, orientation)."""
    places: dict[str, list[slice]] = {}
    for field, a, b in _SPANS:
        places.setdefault(field, []).append(slice(a, b))
    return tuple((f, s[0] if len(s) == 1 else (s[0], s[1])) for f, s in places.items())


_PLACES = _places()
_COM_Z, _ZMP_Z = (next(a for f, a, _ in _SPANS if f == name) + 2 for name in ("com", "zmp"))


@dataclass(frozen=True)
class Target:
    """One walk-target sample (the core's view of lipm_msgs/WalkTarget).

    Construction validates and normalizes; ``ValueError`` on bad input.
    """

    stamp: float
    support: int  # 0 double, 1 left, 2 right
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    zmp: np.ndarray
    left_foot: tuple[np.ndarray, np.ndarray]  # position, quaternion x, y, z, w
    right_foot: tuple[np.ndarray, np.ndarray]
    base_orientation: np.ndarray  # quaternion x, y, z, w

    @classmethod
    def of_sample(cls, sample: Any) -> Target:
        """The target of one walk-generator sample (``lipm_walk_gen.pattern.PatternSample``,
        read by attribute so that this package does not depend on the generator)."""
        return cls(
            stamp=sample.t,
            support=sample.support,
            com=sample.com,
            com_velocity=sample.com_velocity,
            com_acceleration=sample.com_acceleration,
            zmp=sample.zmp,
            left_foot=(sample.left_foot.position, sample.left_foot.quaternion),
            right_foot=(sample.right_foot.position, sample.right_foot.quaternion),
            base_orientation=sample.base_orientation,
        )

    @classmethod
    def of_values(cls, stamp: float, support: int, values: Sequence[float]) -> Target:
        """The target of the 30 numbers of its vector fields in ``_LAYOUT`` order (a raw
        WalkTarget's own): validated as a whole, without the per-field
        conversions (a fifth of their cost)."""
        target = object.__new__(cls)
        target._settle(stamp, support, list(values))
        return target

    def __post_init__(self) -> None:
        parts = []
        for field, part, size in _LAYOUT:
            value = getattr(self, field)
            name = field
            if part == "position":
                value, name = value[0], f"{field} position"
            elif part == "orientation":
                value = value[1]
            arr = np.asarray(value, dtype=float).reshape(-1)
            if arr.size != size:
                raise ValueError(f"{name} must be {size} finite numbers (got {value!r})")
            parts.append(arr)
        self._settle(self.stamp, self.support, np.concatenate(parts).tolist())

    def _settle(self, stamp: float, support: int, values: list[float]) -> None:
        """Check ``values`` (``_LAYOUT``), normalize the quaternions (in place) and set every
        field."""
        if not math.isfinite(stamp):
            raise ValueError(f"stamp must be finite (got {stamp})")
        if support not in _SUPPORTS:
            raise ValueError(f"support must be 0, 1 or 2 (got {support!r})")
        if not finite(values):
            bad = next(field for field, a, b in _SPANS if not finite(values[a:b]))
            raise ValueError(f"{bad} must be finite (got {values!r})")
        for field, a, b in _QUATERNIONS:
            qx, qy, qz, qw = values[a:b]
            size = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
            if abs(size - 1.0) > 0.1:
                raise ValueError(f"{field} must be a unit quaternion x, y, z, w (norm {size:.3g})")
            values[a:b] = qx / size, qy / size, qz / size, qw / size
        if values[_COM_Z] - values[_ZMP_Z] < 0.05:
            raise ValueError("com must be at least 5 cm above the zmp")
        x = np.array(values)
        put = object.__setattr__
        put(self, "stamp", stamp)
        put(self, "support", support)
        for field, place in _PLACES:
            put(self, field, x[place] if type(place) is slice else (x[place[0]], x[place[1]]))


@dataclass(frozen=True)
class Output:
    joint_names: list[str]  # every actuated joint, URDF names
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray  # feed-forward effort, clipped to the URDF limits
    base_position: np.ndarray
    base_orientation: np.ndarray  # x, y, z, w
    measured_zmp: np.ndarray | None
    diagnostics: dict[str, Any]


@dataclass(frozen=True)
class _Imu:
    stamp: float
    base_rotation: np.ndarray  # measured orientation of the floating base
    angular_velocity: np.ndarray  # world axes


@dataclass(frozen=True)
class _Wrench:
    side: str
    stamp: float
    frame_id: int
    force: np.ndarray  # sensor frame
    torque: np.ndarray


def load(params: StabilizerParams) -> RobotModel:
    """The robot model the parameters name."""
    urdf, srdf = resolve_robot_files(params.robot, params.urdf_path, params.srdf_path)
    return load_robot(
        urdf, srdf, params.reference_posture, params.left_foot_frame, params.right_foot_frame
    )


class Stabilizer:
    """Feedback + IK + feed-forward torques, one ``update`` per walk target."""

    def __init__(self, params: StabilizerParams) -> None:
        self.params = p = params
        self.robot = r = load(params)
        self._ik = WholeBodyIK(
            r,
            IKSettings(
                damping=p.ik_damping,
                com_weight=p.ik_com_weight,
                base_orientation_weight=p.ik_base_orientation_weight,
                tolerance=p.ik_tolerance,
                unreachable_threshold=p.ik_unreachable_threshold,
                max_iterations=p.ik_max_iterations,
                initial_iterations=p.ik_initial_iterations,
                base_linear_velocity_limit=p.base_linear_velocity_limit,
                base_angular_velocity_limit=p.base_angular_velocity_limit,
            ),
        )
        self._ff = FeedForward(r)
        self._inclination = InclinationControl(
            p.inclination_gain,
            p.inclination_rate_gain,
            p.inclination_time_constant,
            p.inclination_limit,
        )
        self._zmp = ZmpFeedback(
            p.zmp_feedback_frequency,
            p.zmp_feedback_damping,
            p.zmp_feedback_leak,
            p.zmp_feedback_limit,
            p.zmp_feedback_time_constant,
        )
        self._stepping = StepAdjustment(
            p.step_adjust_gain,
            p.step_adjust_deadband,
            p.step_adjust_limit,
            p.step_adjust_frequency,
            float(np.linalg.norm(r.full.gravity.linear)),
        )
        data = r.full.createData()
        pin.framesForwardKinematics(r.full, data, r.q_ref_full)
        imu_id = r.frame_id(p.imu_frame)
        # imu -> base rotation at the reference posture (the IK keeps the torso there)
        self._imu_to_base = data.oMf[imu_id].rotation.T @ data.oMi[1].rotation
        self._sole_frame = {"left": r.left_frame_full, "right": r.right_frame_full}
        self._foot_joint = {s: r.full.frames[f].parentJoint for s, f in self._sole_frame.items()}
        self._imu: _Imu | None = None
        self._wrench: dict[str, _Wrench] = {}
        self._contact = [1.0, 1.0]  # ramped contact weight of each foot for inclination control
        self._q_prev: np.ndarray | None = None  # reduced
        self._v_prev: np.ndarray | None = None
        self._ff_prev: FeedForwardResult | None = None
        self._stamp_prev: float | None = None
        self.rejected_imu = 0
        self.rejected_wrench = 0
        self.unreachable_ticks = 0

    # ---- sensor input -------------------------------------------------------------------------
    def set_imu(self, stamp: float, orientation_xyzw: Any, angular_velocity: Any) -> bool:
        """IMU sample (orientation of ``imu_frame`` in the world, angular velocity in that
        frame). False (and counted) if it is not finite or not a unit quaternion."""
        try:
            if not math.isfinite(stamp):
                raise ValueError("stamp")
            rot = _rotation(_unit_quaternion(orientation_xyzw, "orientation"))
            omega = rot @ _vector(angular_velocity, 3, "angular_velocity")
        except (ValueError, TypeError):
            self.rejected_imu += 1
            return False
        self._imu = _Imu(float(stamp), rot @ self._imu_to_base, omega)
        return True

    def set_wrench(self, side: str, stamp: float, frame: str, force: Any, torque: Any) -> bool:
        """Foot force/torque sample of ``side`` in model frame ``frame`` (a frame fixed to that
        foot), the ground's wrench on the robot about the frame origin. False (and counted) if
        not finite, of an unknown side, or in a frame not attached to that foot."""
        try:
            if side not in SIDES or not math.isfinite(stamp):
                raise ValueError("side/stamp")
            fid = self.robot.frame_id(frame)
            if self.robot.full.frames[fid].parentJoint != self._foot_joint[side]:
                raise ValueError(f"frame {frame!r} is not attached to the {side} foot")
            sample = _Wrench(
                side, float(stamp), fid, _vector(force, 3, "force"), _vector(torque, 3, "torque")
            )
        except (ValueError, TypeError):
            self.rejected_wrench += 1
            return False
        self._wrench[side] = sample
        return True

    def _fresh(self, stamp: float, sample_stamp: float) -> bool:
        return stamp - sample_stamp <= self.params.sensor_timeout

    def _zmps(
        self, stamp: float
    ) -> tuple[np.ndarray | None, np.ndarray | None, dict[str, bool]]:
        """Measured ZMP (from the fresh foot wrenches) and the ZMP of the contact wrenches the
        previous output's feed-forward assumed, both placed with that output's FK; None
        without fresh wrenches. Third: per foot with a fresh wrench, whether its vertical
        force is at least ``min_contact_force``."""
        fresh = [w for w in self._wrench.values() if self._fresh(stamp, w.stamp)]
        ff = self._ff_prev
        if not fresh or ff is None:
            return None, None, {}
        soles = {s: self._ff.placement(f).translation.tolist() for s, f in self._sole_frame.items()}
        world = []
        loaded: dict[str, bool] = {}
        for w in fresh:
            oMs = self._ff.placement(w.frame_id)
            rot = oMs.rotation
            force = (rot @ w.force).tolist()
            moment = rot @ w.torque + cross(oMs.translation.tolist(), force)
            world.append(WorldWrench(force, moment.tolist(), soles[w.side][2]))
            loaded[w.side] = force[2] >= self.params.min_contact_force
        planned = []
        for side, w in zip(SIDES, (ff.left_wrench, ff.right_wrench), strict=True):
            force = w[:3].tolist()
            moment = w[3:] + cross(soles[side], force)
            planned.append(WorldWrench(force, moment.tolist(), soles[side][2]))
        limit = self.params.min_contact_force
        return zmp_from_wrenches(world, limit), zmp_from_wrenches(planned, limit), loaded

    # ---- per tick -----------------------------------------------------------------------------
    def _dt(self, stamp: float) -> float:
        prev = self._stamp_prev
        step = stamp - prev if prev is not None else 0.0
        return step if 0.0 < step <= 10.0 * self.params.dt else self.params.dt

    def _foot_targets(
        self,
        target: Target,
        positions: tuple[np.ndarray, np.ndarray],
        zmp: np.ndarray,
        theta: np.ndarray,
        dt: float,
    ) -> list[pin.SE3]:
        """Sole targets at ``positions`` (the plan's, shifted by the landing offsets), the
        contacting ones rotated about ``zmp`` (the shifted reference ZMP) by theta."""
        ramp = dt / self.params.inclination_time_constant
        weights = self._contact
        for i, contact in enumerate(
            (target.support != SUPPORT_RIGHT, target.support != SUPPORT_LEFT)
        ):
            weights[i] += min(max(float(contact) - weights[i], -ramp), ramp)
        feet = []
        quats = (target.left_foot[1], target.right_foot[1])
        tilted = bool(theta.any())
        for pos, quat, weight in zip(positions, quats, weights, strict=True):
            foot = pin.XYZQUATToSE3(np.concatenate((pos, quat)))  # Eigen's rotation, as _rotation
            if weight > 0.0 and tilted:
                tilt = pin.exp3(np.array([theta[0], theta[1], 0.0]) * weight)
                foot = pin.SE3(tilt @ foot.rotation, zmp + tilt @ (pos - zmp))
            feet.append(foot)
        return feet

    def update(self, target: Target) -> Output:
        """One tick: the joint command for ``target``."""
        start = time.perf_counter()
        r = self.robot
        dt = self._dt(target.stamp)
        base_rot = _rotation(target.base_orientation)

        imu = self._imu
        tilt = tilt_rate = None
        if imu is not None and self._fresh(target.stamp, imu.stamp):
            tilt, tilt_rate = tilt_of(imu.base_rotation, base_rot), imu.angular_velocity[:2]
        theta = self._inclination.update(tilt, tilt_rate, dt)
        zmp, planned, loaded = self._zmps(target.stamp)
        error = None if zmp is None or planned is None else (zmp - planned)[:2]
        height = target.com[2] - target.zmp[2]
        offset = self._zmp.update(error, tilt, height, dt)

        feet = (target.left_foot[0], target.right_foot[0])
        ref_zmp, com = target.zmp, target.com
        stepping = self._stepping
        on_right = target.support == SUPPORT_RIGHT
        steps = stepping.update(
            target.support,
            tilt,
            tilt_rate,
            height,
            _yaw(target.right_foot[1] if on_right else target.left_foot[1]),
            loaded,
            dt,
        )
        if stepping.active():
            shares = load_shares(target.support, target.zmp, feet[0], feet[1])
            zmp_shift, com_shift = stepping.shifts(shares, target.com, feet[0], feet[1])
            feet = tuple(
                pos + np.array((o[0], o[1], 0.0))
                for pos, o in zip(feet, (steps["left"], steps["right"]), strict=True)
            )
            ref_zmp = ref_zmp + np.array((zmp_shift[0], zmp_shift[1], 0.0))
            com = com + np.array((com_shift[0], com_shift[1], 0.0))
        left, right = self._foot_targets(target, feet, ref_zmp, theta, dt)
        com_acc = target.com_acceleration
        if offset.any():
            com = com + np.array([offset[0], offset[1], 0.0])
            acc = self._zmp.acceleration
            com_acc = com_acc + np.array([acc[0], acc[1], 0.0])
        ik_start = time.perf_counter()
        res = self._ik.solve(left, right, com, base_rot, dt)
        ik_time = time.perf_counter() - ik_start

        q = res.q
        if self._q_prev is None or self._v_prev is None:
            v = np.zeros(r.reduced.nv)
            a = np.zeros(r.reduced.nv)
        else:
            v = pin.difference(r.reduced, self._q_prev, q) / dt
            a = (v - self._v_prev) / dt
        q_full, v_full = r.full_q(q), r.full_v(v)
        ff = self._ff.compute(q_full, v_full, r.full_v(a), target.support, ref_zmp, com_acc)
        self._q_prev, self._v_prev, self._ff_prev = q, v, ff
        self._stamp_prev = target.stamp
        self.unreachable_ticks += res.unreachable

        diagnostics = {
            "foot_position_error": res.foot_position_error,
            "foot_orientation_error": res.foot_orientation_error,
            "com_error": res.com_error,
            "base_orientation_error": res.base_orientation_error,
            "ik_iterations": res.iterations,
            "limit_hits": res.limit_hits,
            "velocity_limited": res.velocity_limited,
            "unreachable": res.unreachable,
            "unreachable_ticks": self.unreachable_ticks,
            "rejected_imu": self.rejected_imu,
            "rejected_wrench": self.rejected_wrench,
            "inclination_correction": theta.copy(),
            "com_offset": offset.copy(),
            "step_offset_left": steps["left"].copy(),
            "step_offset_right": steps["right"].copy(),
            "capture_point_error": stepping.error.copy(),
            "worst_effort_ratio": ff.worst_effort_ratio,
            "effort_clipped": ff.effort_clipped,
            "dynamics_residual": ff.base_residual,
            "ik_time": ik_time,
            "compute_time": time.perf_counter() - start,
        }
        return Output(
            joint_names=list(r.joint_names),
            q=q_full[7:].copy(),
            v=v_full[6:],
            tau=ff.tau,
            base_position=q_full[0:3].copy(),
            base_orientation=q_full[3:7].copy(),
            measured_zmp=zmp,
            diagnostics=diagnostics,
        )
