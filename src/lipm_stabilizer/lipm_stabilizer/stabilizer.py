"""Per-tick stabilizer pipeline (paper 4.2): feedback -> corrected targets -> IK -> torques.

``Stabilizer.update`` takes one walk-target sample and returns the whole-body joint command, in
stages: what the sensors say (``_sense``); the two feedback laws (body inclination, ZMP);
push recovery by stepping, which moves the plan under the robot (``_adjusted_plan``); each
sole's share of the inclination correction (``_ramp_contacts``) and the CoM target shifted by
the ZMP feedback; then the whole-body part in one compiled call (``_whole_body_plain`` defines
it: the sole targets tilted by the correction where they are in contact, the IK, the joint
rates, the feed-forward torques); what the node reports (``Diagnostics``, put into words when
read).

Sensor data (``set_imu``, ``set_wrench``) is optional: without it, or when it is older than
``sensor_timeout`` at the target's stamp, the feedback states relax to zero and the output is
the pure feed-forward IK (exactly so when no sensor data ever arrived). A sample must pass the
plausibility checks of ``sensor_checks`` to be used at all.

Continuity: targets at most ``max_target_gap`` apart are joined over their stamps' interval
(the per-tick motion bound, the finite differences). After a longer gap or a stamp going back
the output carries on from the last posture at rest by the blend of ``resume``. A tick that
raises or whose output is not finite changes nothing the next tick uses (``_hold``): its output
coasts on from the last good one, then holds still; ``Output.fault`` says why.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from lipm_common.sides import SIDES, Side, Support

from . import _native
from .feedback import InclinationControl, WorldWrench, ZmpFeedback, tilt_of, zmp_from_wrenches
from .feedforward import FeedForward, load_shares
from .frames import heading
from .ik import IKSettings, WholeBodyIK
from .params import StabilizerParams
from .resume import Blend, Tasks
from .robot_model import RobotModel, load_robot, resolve_robot_files
from .sensor_checks import (
    ImplausibleError,
    Rejections,
    SensorLimits,
    after,
    orientation_follows,
    unit_quaternion,
    vector,
)
from .sensor_checks import stamp as checked_stamp
from .stepping import StepAdjustment
from .vec3 import cross
from .walk_target import Target


def _rotation(quat_xyzw: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion x, y, z, w."""
    return pin.Quaternion(quat_xyzw).matrix()


def _quaternion(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion x, y, z, w of a rotation matrix."""
    return pin.Quaternion(rotation).coeffs()


_CONTACT = {s: tuple(float(s.carries(side)) for side in SIDES) for s in Support}
"""Whether each foot (left, right) is on the ground in each support phase."""


class Output(NamedTuple):
    """The joint command of one tick (a NamedTuple: a fifth of a frozen dataclass's cost)."""

    joint_names: list[str]  # every actuated joint, URDF names
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray  # feed-forward effort, clipped to the URDF limits
    base_position: np.ndarray
    base_orientation: np.ndarray  # x, y, z, w
    base_velocity: np.ndarray  # linear, angular [m/s, rad/s], base frame: since the last output
    floor: float  # [m] height of the lower sole target: where the robot stands (REP-120)
    measured_zmp: np.ndarray | None
    diagnostics: Mapping[str, Any]
    fault: str = ""  # why this tick failed and coasted or held the posture ("" when it did not)


class Diagnostics(Mapping[str, Any]):
    """What one tick reports on ``/diagnostics``, put into words when first read: most ticks'
    never are (the node reports once a second). Made of what the tick saw (``_tick``'s
    ``report``: the state it leaves has moved on by then)."""

    __slots__ = ("_report", "_values")

    def __init__(self, report: tuple[Any, ...]) -> None:
        self._report: tuple[Any, ...] | None = report
        self._values: dict[str, Any] | None = None

    def _dict(self) -> dict[str, Any]:
        if self._values is None:
            assert self._report is not None
            self._values, self._report = _diagnostics(*self._report), None
        return self._values

    def __getitem__(self, key: str) -> Any:
        return self._dict()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._dict())

    def __len__(self) -> int:
        return len(self._dict())


def _diagnostics(
    body: WholeBody, theta: np.ndarray, offset: np.ndarray, counters: tuple[int, int, int, bool],
    rejections: Mapping[str, int], step_offset: dict[Side, np.ndarray],
    capture_point_error: np.ndarray, compute_time: float,
) -> dict[str, Any]:
    unreachable_ticks, faults, resumes, resuming = counters
    return {
        "foot_position_error": body.foot_position_error,
        "foot_orientation_error": body.foot_orientation_error,
        "com_error": body.com_error,
        "base_orientation_error": body.base_orientation_error,
        "ik_iterations": body.ik_iterations,
        "limit_hits": body.limit_hits,
        "velocity_limited": body.velocity_limited,
        "unreachable": body.unreachable,
        "unreachable_ticks": unreachable_ticks,
        **rejections,
        "fault": "",
        "faults": faults,
        "resumes": resumes,
        "resuming": resuming,
        "inclination_correction": theta.copy(),
        "com_offset": offset.copy(),
        "step_offset_left": step_offset[Side.LEFT].copy(),
        "step_offset_right": step_offset[Side.RIGHT].copy(),
        "capture_point_error": capture_point_error.copy(),
        "worst_effort_ratio": body.worst_effort_ratio,
        "effort_clipped": body.effort_clipped,
        "dynamics_residual": body.dynamics_residual,
        "ik_time": body.ik_time,
        "compute_time": compute_time,
    }


STAMP_RESOLUTION = 1e-6
"""[s] Stamps this close are the same instant (ROS stamps are integer nanoseconds; their sum
as float seconds is not exact)."""


class StabilizerFaultError(RuntimeError):
    """The first tick failed: there is no posture to hold yet."""


@dataclass(frozen=True)
class _Imu:
    stamp: float
    rotation: np.ndarray  # measured orientation of imu_frame
    base_rotation: np.ndarray  # measured orientation of the floating base
    angular_velocity: np.ndarray  # world axes


@dataclass(frozen=True)
class _Wrench:
    side: Side
    stamp: float
    frame_id: int
    force: np.ndarray  # sensor frame
    torque: np.ndarray


class _Sensed(NamedTuple):
    """What the fresh sensor data says at one target's stamp (None: not measured)."""

    tilt: np.ndarray | None  # body tilt against the plan (``tilt_of``), world x, y
    tilt_rate: np.ndarray | None  # IMU angular velocity, world x, y
    zmp: np.ndarray | None  # measured ZMP from the foot wrenches
    zmp_error: np.ndarray | None  # measured - feed-forward ZMP, x, y
    loaded: dict[Side, bool]  # per foot with a fresh wrench: at least min_contact_force


class _Plan(NamedTuple):
    """The walk target moved under the robot by push recovery (the plan itself without it)."""

    feet: tuple[np.ndarray, np.ndarray]  # sole positions, left and right
    zmp: np.ndarray
    com: np.ndarray


class WholeBody(NamedTuple):
    """The whole-body part of one tick (``Stabilizer._whole_body_plain`` defines it)."""

    q: np.ndarray  # reduced configuration (floating base and legs): the IK's solution
    v: np.ndarray  # reduced velocity: since the last output
    joint_positions: np.ndarray  # every actuated joint
    joint_velocities: np.ndarray
    tau: np.ndarray  # feed-forward effort, clipped to the URDF limits
    base_position: np.ndarray
    base_orientation: np.ndarray  # x, y, z, w
    base_velocity: np.ndarray  # linear, angular, base frame
    floor: float  # height of the lower sole target
    finite: bool  # the configuration, both rates and the torques
    foot_position_error: float  # the IK's (``IKResult``)
    foot_orientation_error: float
    com_error: float
    base_orientation_error: float
    ik_iterations: int
    limit_hits: int
    velocity_limited: bool
    unreachable: bool
    left_wrench: np.ndarray  # the feed-forward's contact wrenches (``FeedForwardResult``)
    right_wrench: np.ndarray
    worst_effort_ratio: float
    effort_clipped: int
    dynamics_residual: float
    ik_time: float  # [s] the IK solve alone


NO_TILT = np.zeros(2)
"""An inclination correction of zero."""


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
        self._whole_body_kernel = _native.WholeBodyTick(
            self._ik.kernel, self._ff.kernel, r.reduced, r.full, r.reduced_to_full_q.tolist(),
            r.reduced_to_full_v.tolist(), r.q_ref_full, r.mass,
        )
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
            r.gravity,
        )
        self._limits = SensorLimits(
            p.max_foot_force,
            p.max_foot_torque,
            p.max_angular_velocity,
            p.max_linear_acceleration,
            p.quaternion_tolerance,
            p.max_sensor_lead,
        )
        self._blend = Blend(p.resume_speed, p.resume_angular_speed, p.resume_min_duration)
        self._posture_data = r.reduced.createData()
        data = r.full.createData()
        pin.framesForwardKinematics(r.full, data, r.q_ref_full)
        imu_id = r.frame_id(p.imu_frame)
        # imu -> base rotation at the reference posture (the IK keeps the torso there)
        self._imu_to_base = data.oMf[imu_id].rotation.T @ data.oMi[1].rotation
        self._sole_frame = {Side.LEFT: r.left_frame_full, Side.RIGHT: r.right_frame_full}
        self._foot_joint = {s: r.full.frames[f].parentJoint for s, f in self._sole_frame.items()}
        self._imu: _Imu | None = None
        self._wrench: dict[Side, _Wrench] = {}
        # ramped contact weight of each foot for inclination control
        self._contact: tuple[float, ...] = (1.0, 1.0)
        self._q_prev: np.ndarray | None = None  # reduced
        self._v_prev: np.ndarray | None = None  # None: not known yet (first output)
        self._planned_wrenches: tuple[np.ndarray, np.ndarray] | None = None  # last output's
        self._dt_prev = p.dt  # the interval of _v_prev
        self._stamp_prev: float | None = None
        self._last: Output | None = None  # the last good output
        self._coasted: np.ndarray | None = None  # where failed ticks coasted the output to
        self._held = False  # failed ticks hold the output still: the next good one resumes
        self.rejections = Rejections()
        self.unreachable_ticks = 0
        self.faults = 0
        self.last_fault = ""
        self.resumes = 0

    # ---- sensor input -------------------------------------------------------------------------
    def set_imu(
        self,
        stamp: float,
        frame: str,
        orientation_xyzw: Any,
        angular_velocity: Any,
        linear_acceleration: Any,
    ) -> bool:
        """IMU sample in ``frame``, which must be ``imu_frame``: its orientation in the world,
        angular velocity and linear acceleration in its axes. False (and counted with the
        reason, ``rejections``) if implausible (``sensor_checks``)."""
        limits = self._limits
        try:
            last = self._imu if self._usable(self._imu) else None
            at = after(checked_stamp(stamp, self._stamp_prev, limits.lead),
                       None if last is None else last.stamp)
            expected = self.params.imu_frame
            if frame != expected:
                raise ImplausibleError("frame", f"{frame!r} is not imu_frame {expected!r}")
            rot = _rotation(unit_quaternion(orientation_xyzw, limits.quaternion_tolerance))
            omega = rot @ vector(angular_velocity, 3, limits.angular_velocity, "angular_velocity")
            vector(linear_acceleration, 3, limits.linear_acceleration, "linear_acceleration")
            if last is not None:
                orientation_follows(rot, at, last.rotation, last.stamp, limits.angular_velocity,
                                    self.params.sensor_timeout)
        except ImplausibleError as err:
            self.rejections.count("imu", err)
            return False
        self._imu = _Imu(at, rot, rot @ self._imu_to_base, omega)
        return True

    def set_wrench(self, side: Side, stamp: float, frame: str, force: Any, torque: Any) -> bool:
        """Foot force/torque sample of ``side`` in model frame ``frame`` (a frame fixed to that
        foot), the ground's wrench on the robot about the frame origin. False (and counted with
        the reason, ``rejections``) if implausible (``sensor_checks``), of an unknown side, or
        in a frame not attached to that foot."""
        limits = self._limits
        try:
            if side not in SIDES:
                raise ImplausibleError("frame", f"no foot {side!r}")
            last = self._wrench.get(side)
            last = last if self._usable(last) else None
            at = after(checked_stamp(stamp, self._stamp_prev, limits.lead),
                       None if last is None else last.stamp)
            try:
                fid = self.robot.frame_id(frame)
            except ValueError as err:
                raise ImplausibleError("frame", str(err)) from None
            if self.robot.full.frames[fid].parentJoint != self._foot_joint[side]:
                raise ImplausibleError(
                    "frame", f"{frame!r} is not attached to the {side.label} foot"
                )
            sample = _Wrench(
                side,
                at,
                fid,
                vector(force, 3, limits.force, "force"),
                vector(torque, 3, limits.torque, "torque"),
            )
        except ImplausibleError as err:
            self.rejections.count("wrench", err)
            return False
        self._wrench[side] = sample
        return True

    def _usable(self, sample: _Imu | _Wrench | None) -> bool:
        """Whether the stored ``sample`` is one a new one must follow on from: not ahead of
        the newest target (one taken before any target may be)."""
        newest = self._stamp_prev
        return sample is not None and (
            newest is None or sample.stamp - newest <= self._limits.lead
        )

    def _fresh(self, stamp: float, sample_stamp: float) -> bool:
        return -self._limits.lead <= stamp - sample_stamp <= self.params.sensor_timeout

    def _zmps(
        self, stamp: float
    ) -> tuple[np.ndarray | None, np.ndarray | None, dict[Side, bool]]:
        """Measured ZMP (from the fresh foot wrenches) and the ZMP of the contact wrenches the
        previous output's feed-forward assumed, both placed with that output's FK; None
        without fresh wrenches. Third: per foot with a fresh wrench, whether its vertical
        force is at least ``min_contact_force``."""
        fresh = [w for w in self._wrench.values() if self._fresh(stamp, w.stamp)]
        planned_wrenches = self._planned_wrenches
        if not fresh or planned_wrenches is None:
            return None, None, {}
        soles = {s: self._ff.placement(f).translation.tolist() for s, f in self._sole_frame.items()}
        world = []
        loaded: dict[Side, bool] = {}
        for w in fresh:
            oMs = self._ff.placement(w.frame_id)
            rot = oMs.rotation
            force = (rot @ w.force).tolist()
            moment = rot @ w.torque + cross(oMs.translation.tolist(), force)
            world.append(WorldWrench(force, moment.tolist(), soles[w.side][2]))
            loaded[w.side] = force[2] >= self.params.min_contact_force
        planned = []
        for side, wrench in zip(SIDES, planned_wrenches, strict=True):
            force = wrench[:3].tolist()
            moment = wrench[3:] + cross(soles[side], force)
            planned.append(WorldWrench(force, moment.tolist(), soles[side][2]))
        limit = self.params.min_contact_force
        return zmp_from_wrenches(world, limit), zmp_from_wrenches(planned, limit), loaded

    # ---- the stages of a tick -----------------------------------------------------------------
    def _sense(self, target: Target) -> _Sensed:
        """The fresh IMU's tilt against the planned base orientation, the fresh wrenches' ZMP."""
        imu = self._imu
        tilt = tilt_rate = None
        if imu is not None and self._fresh(target.stamp, imu.stamp):
            orientation = _rotation(target.base_orientation)
            tilt, tilt_rate = tilt_of(imu.base_rotation, orientation), imu.angular_velocity[:2]
        zmp, planned, loaded = self._zmps(target.stamp)
        error = None if zmp is None or planned is None else (zmp - planned)[:2]
        return _Sensed(tilt, tilt_rate, zmp, error, loaded)

    def _adjusted_plan(self, target: Target, sensed: _Sensed, height: float, dt: float) -> _Plan:
        """The plan with push recovery's landing offsets (``stepping``): the feet moved by
        them, the reference ZMP and the CoM by the shares the feet carry."""
        stepping = self._stepping
        support = target.support
        yaw = 0.0  # the support sole's heading: used only with a tilt to step against
        if sensed.tilt is not None:
            yaw = heading(target.right_foot[1] if support == Support.RIGHT else (
                target.left_foot[1]))
        steps = stepping.update(support, sensed.tilt, sensed.tilt_rate, height, yaw,
                                sensed.loaded, dt)
        left, right = target.left_foot[0], target.right_foot[0]
        if not stepping.active():
            return _Plan((left, right), target.zmp, target.com)
        shares = load_shares(support, target.zmp, left, right)
        zmp_shift, com_shift = stepping.shifts(shares, target.com, left, right)
        dl, dr = steps[Side.LEFT], steps[Side.RIGHT]
        return _Plan(
            (left + np.array((dl[0], dl[1], 0.0)), right + np.array((dr[0], dr[1], 0.0))),
            target.zmp + np.array((zmp_shift[0], zmp_shift[1], 0.0)),
            target.com + np.array((com_shift[0], com_shift[1], 0.0)),
        )

    def _ramp_contacts(self, support: Support, dt: float) -> tuple[float, ...]:
        """Each sole's share of the inclination correction: 1 in contact, 0 in the air, ramped
        over the correction's time constant so that a contact change does not jerk the foot."""
        target = _CONTACT[support]
        if self._contact == target:  # settled (most ticks)
            return target
        ramp = dt / self.params.inclination_time_constant
        self._contact = tuple(
            w + min(max(contact - w, -ramp), ramp)
            for w, contact in zip(self._contact, target, strict=True)
        )
        return self._contact

    @staticmethod
    def _foot_targets(
        left_quaternion: np.ndarray, right_quaternion: np.ndarray,
        positions: tuple[np.ndarray, np.ndarray], zmp: np.ndarray, theta: np.ndarray,
        weights: tuple[float, ...],
    ) -> list[pin.SE3]:
        """Sole targets at ``positions``, each rotated about the ZMP by its ``weights`` share
        of the inclination correction theta."""
        feet = []
        tilted = bool(theta.any())
        for pos, quat, weight in zip(positions, (left_quaternion, right_quaternion), weights,
                                     strict=True):
            foot = pin.XYZQUATToSE3(np.concatenate((pos, quat)))
            if weight > 0.0 and tilted:
                tilt = pin.exp3(np.array([theta[0], theta[1], 0.0]) * weight)
                foot = pin.SE3(tilt, zmp) * pin.SE3(foot.rotation, pos - zmp)  # about the ZMP
            feet.append(foot)
        return feet

    def _rates(
        self, q: np.ndarray, q_prev: np.ndarray | None, v_prev: np.ndarray | None, dt: float,
        dt_prev: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Joint velocity and acceleration: backward differences of the published postures
        (the acceleration zero while the previous velocity is not known). Each velocity is
        the mean over its interval, so two of them lie half of each interval apart: after a
        gap that spacing, not the tick, divides their difference."""
        nv = self.robot.reduced.nv
        if q_prev is None:
            return np.zeros(nv), np.zeros(nv)
        v = pin.difference(self.robot.reduced, q_prev, q) / dt
        if v_prev is None:
            return v, np.zeros(nv)
        return v, (v - v_prev) / (0.5 * (dt + dt_prev))

    def _posture(self, q: np.ndarray) -> Tasks:
        """The IK targets that the reduced configuration q meets exactly."""
        r, data = self.robot, self._posture_data
        pin.framesForwardKinematics(r.reduced, data, q)
        com = pin.centerOfMass(r.reduced, data, q)
        return Tasks(
            data.oMf[r.left_frame_reduced].copy(),
            data.oMf[r.right_frame_reduced].copy(),
            com.copy(),
            data.oMi[1].rotation.copy(),
        )

    def stance(self) -> tuple[pin.SE3, pin.SE3] | None:
        """The soles (left, right) of the last good output; None before the first."""
        if self._q_prev is None:
            return None
        posture = self._posture(self._q_prev)
        return posture.left, posture.right

    def update(self, target: Target) -> Output:
        """One tick: the joint command for ``target`` (a failed tick: see the module
        docstring; ``StabilizerFaultError`` if the very first one fails)."""
        start = time.perf_counter()
        prev = self._stamp_prev
        gap = math.inf if prev is None else target.stamp - prev
        joined = 0.0 <= gap <= self.params.max_target_gap + STAMP_RESOLUTION and not self._held
        dt = gap if joined and gap > 0.0 else self.params.dt  # a repeated stamp: one tick
        state = self._feedback_state()
        try:
            return self._tick(target, dt, not joined, start)
        except Exception as err:  # whatever failed, the robot must not follow it
            return self._hold(target, state, f"{type(err).__name__}: {err}")

    def _feedback_state(self) -> tuple[Any, ...]:
        """What the feedback carries from tick to tick (the laws rebind their states, never
        change them in place, so copies of their attributes keep them)."""
        laws = (vars(self._inclination).copy(), vars(self._zmp).copy(),
                vars(self._stepping).copy())
        return laws, self._contact, self._blend.state()

    def _tick(self, target: Target, dt: float, resume: bool, start: float) -> Output:
        sensed = self._sense(target)
        height = target.com[2] - target.zmp[2]
        theta = self._inclination.update(sensed.tilt, sensed.tilt_rate, dt)
        offset = self._zmp.update(sensed.zmp_error, sensed.tilt, height, dt)
        plan = self._adjusted_plan(target, sensed, height, dt)
        weights = self._ramp_contacts(target.support, dt)
        com, com_acc = plan.com, target.com_acceleration
        if not self._zmp.idle and offset.any():
            com = com + np.array([offset[0], offset[1], 0.0])
            acc = self._zmp.acceleration
            com_acc = com_acc + np.array([acc[0], acc[1], 0.0])
        live = None
        if resume and self._q_prev is not None:  # the robot stood at its last posture since
            self._ik.hold(self._q_prev)
            self._v_prev = np.zeros(self.robot.reduced.nv)
            live = self._tasks(target, plan, theta, weights, com)
            self._blend.start(target.stamp, self._posture(self._q_prev), live)
        if self._blend.active:  # the blended targets, tilted already
            if live is None:
                live = self._tasks(target, plan, theta, weights, com)
            tasks = self._blend.apply(target.stamp, live)
            left, right = tasks.left, tasks.right
            soles = (left.translation, _quaternion(left.rotation), right.translation,
                     _quaternion(right.rotation), plan.zmp, NO_TILT, 0.0, 0.0, tasks.com,
                     _quaternion(tasks.base_rotation))
        else:
            soles = (plan.feet[0], target.left_foot[1], plan.feet[1], target.right_foot[1],
                     plan.zmp, theta, weights[0], weights[1], com, target.base_orientation)
        body = WholeBody(*self._whole_body_kernel.tick(
            *soles, com_acc, int(target.support), dt, self._q_prev, self._v_prev, self._dt_prev))
        if not body.finite:
            raise FloatingPointError("the output is not finite")
        # the first output's velocity is not a difference: the next acceleration is not known
        self._v_prev = body.v if self._q_prev is not None else None
        self._q_prev, self._dt_prev = body.q, dt
        self._planned_wrenches = body.left_wrench, body.right_wrench
        self._stamp_prev = target.stamp
        self.resumes += resume and self._last is not None
        self.unreachable_ticks += body.unreachable
        stepping = self._stepping
        report = (body, theta, offset,
                  (self.unreachable_ticks, self.faults, self.resumes, self._blend.active),
                  self.rejections.diagnostics(), stepping.offset, stepping.error,
                  time.perf_counter() - start)
        out = Output(
            joint_names=list(self.robot.joint_names),
            q=body.joint_positions,
            v=body.joint_velocities,
            tau=body.tau,
            base_position=body.base_position,
            base_orientation=body.base_orientation,
            base_velocity=body.base_velocity,
            floor=body.floor,
            measured_zmp=sensed.zmp,
            diagnostics=Diagnostics(report),
        )
        self._last, self._held, self._coasted = out, False, None
        return out

    def _tasks(
        self, target: Target, plan: _Plan, theta: np.ndarray, weights: tuple[float, ...],
        com: np.ndarray,
    ) -> Tasks:
        """The IK's targets of a tick (what ``_whole_body_plain`` makes of its arguments)."""
        left, right = self._foot_targets(target.left_foot[1], target.right_foot[1], plan.feet,
                                         plan.zmp, theta, weights)
        return Tasks(left, right, com, _rotation(target.base_orientation))

    def _whole_body_plain(
        self,
        left_position: np.ndarray,
        left_quaternion: np.ndarray,
        right_position: np.ndarray,
        right_quaternion: np.ndarray,
        zmp: np.ndarray,
        theta: np.ndarray,
        weight_left: float,
        weight_right: float,
        com: np.ndarray,
        base_quaternion: np.ndarray,
        com_acceleration: np.ndarray,
        support: int,
        dt: float,
        q_prev: np.ndarray | None,
        v_prev: np.ndarray | None,
        dt_prev: float,
    ) -> WholeBody:
        """The whole-body part of a tick, step by step: the sole targets (quaternions x, y, z,
        w) tilted about the ZMP by their weight's share of theta, the IK, the joint rates
        since the previous output (q_prev, v_prev over dt_prev; None: none yet), the
        feed-forward torques. The compiled ``_native.WholeBodyTick`` is its exact replacement
        (tests/stabilizer/test_whole_body_kernel.py) that every tick runs."""
        r = self.robot
        left, right = self._foot_targets(left_quaternion, right_quaternion,
                                         (left_position, right_position), zmp, theta,
                                         (weight_left, weight_right))
        ik_start = time.perf_counter()
        res = self._ik.solve(left, right, com, _rotation(base_quaternion), dt)
        ik_time = time.perf_counter() - ik_start
        v, a = self._rates(res.q, q_prev, v_prev, dt, dt_prev)
        q_full, v_full = r.full_q(res.q), r.full_v(v)
        ff = self._ff.compute(q_full, v_full, r.full_v(a), Support(support), zmp,
                              com_acceleration)
        finite = bool(np.isfinite(q_full).all() and np.isfinite(v).all()
                      and np.isfinite(a).all() and np.isfinite(ff.tau).all())
        return WholeBody(
            res.q, v, q_full[7:], v_full[6:], ff.tau, q_full[0:3], q_full[3:7], v_full[:6],
            min(float(left.translation[2]), float(right.translation[2])), finite,
            res.foot_position_error, res.foot_orientation_error, res.com_error,
            res.base_orientation_error, res.iterations, res.limit_hits, res.velocity_limited,
            res.unreachable, ff.left_wrench, ff.right_wrench, ff.worst_effort_ratio,
            ff.effort_clipped, ff.base_residual, ik_time,
        )

    def _hold(self, target: Target, state: tuple[Any, ...], reason: str) -> Output:
        """The output of a failed tick, and what the failure may have poisoned put back as it
        was after the last good tick (``state``: the feedback; the IK's warm start; the
        feed-forward's kinematics), the sensor samples dropped.

        Within ``max_target_gap`` of the last good tick the output coasts on from it at its
        velocity (clamped to the position limits) and the next good tick follows on from the
        last good one as after missing targets. Beyond, or without a velocity, the output
        holds still where it came to, and the next good tick resumes from there by the blend.
        """
        self.faults += 1
        self.last_fault = reason
        laws, self._contact, blend = state
        for law, saved in zip((self._inclination, self._zmp, self._stepping), laws, strict=True):
            vars(law).update(saved)
        self._blend.restore(blend)
        self._imu = None
        self._wrench.clear()
        last, q, v, t0 = self._last, self._q_prev, self._v_prev, self._stamp_prev
        if last is None or q is None or t0 is None:
            raise StabilizerFaultError(f"the first tick failed: {reason}")
        r, m, p = self.robot, self.robot.reduced, self.params
        dt = target.stamp - t0
        if not self._held and v is not None and 0.0 < dt <= p.max_target_gap + STAMP_RESOLUTION:
            q = np.clip(pin.integrate(m, q, v * dt), m.lowerPositionLimit, m.upperPositionLimit)
            self._coasted = q
        else:  # still, where the coast (if any) left the output
            q, v = self._coasted if self._coasted is not None else q, np.zeros(m.nv)
            self._q_prev, self._v_prev, self._dt_prev = q, v, p.dt
            self._stamp_prev, self._held = target.stamp, True
        good = self._q_prev  # the warm start and kinematics of the next tick
        assert good is not None
        self._ik.hold(good)
        q_full, v_full = r.full_q(q), r.full_v(v)
        self._ff.place(r.full_q(good))
        diagnostics = {**last.diagnostics, "fault": reason, "faults": self.faults}
        return last._replace(
            q=q_full[7:].copy(), v=v_full[6:], base_position=q_full[0:3].copy(),
            base_orientation=q_full[3:7].copy(), base_velocity=v_full[:6].copy(),
            measured_zmp=None, diagnostics=diagnostics, fault=reason,
        )
