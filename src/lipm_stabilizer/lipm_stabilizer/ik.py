"""Whole-body inverse kinematics per tick: floating base + 12 leg joints, 18 task rows.

Tasks (all in one weighted Levenberg-Marquardt step, Sugihara's damping
``lambda = e' W e + damping``): each sole's 6-D pose (LOCAL frame, error ``log6(M^-1 M*)``),
the whole-body CoM (world), the base orientation (LOCAL, error ``log3(R' R*)``). 18 unknowns
and 18 rows: a reachable target is solved exactly; an unreachable one ends at the weighted
closest posture (feet first), flagged. Each step is box-constrained (clamp and re-solve) by the
URDF position limits and by the per-tick motion bound (URDF velocity limit x dt for joints,
configured limits for the base) around the previous tick's output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.linalg import lapack

from .robot_model import RobotModel

_LOCAL = pin.ReferenceFrame.LOCAL
_POSITION = pin.KinematicLevel.POSITION
_AT_LIMIT = 1e-9  # a joint this close to a URDF limit counts as a limit hit
# task rows: left position, left rotation, right position, right rotation, CoM, base rotation
_TASK_STARTS = np.arange(0, 18, 3)
# ufunc reductions called directly: the ndarray methods add a Python-level wrapper per call
_any = np.logical_or.reduce
_max = np.maximum.reduce


def _spd_solve(H: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Solve H x = g for symmetric positive definite H (Cholesky); zero step if it is not."""
    _, x, info = lapack.dposv(H, g)
    return x if info == 0 else np.zeros_like(g)


@dataclass(frozen=True)
class IKSettings:
    damping: float  # LM damping floor (w_bar)
    com_weight: float  # relative to the feet (1)
    base_orientation_weight: float
    tolerance: float  # convergence: max |error| [m, rad]
    unreachable_threshold: float  # residual above this flags the target unreachable
    max_iterations: int  # Newton steps per tick once warm
    initial_iterations: int  # Newton steps on the first tick (from the reference posture)
    base_linear_velocity_limit: float  # [m/s] per axis, base frame
    base_angular_velocity_limit: float  # [rad/s] per axis, base frame


@dataclass(frozen=True)
class IKResult:
    q: np.ndarray  # reduced-model configuration (base + legs)
    foot_position_error: float  # [m]   worst of the two soles
    foot_orientation_error: float  # [rad] worst of the two soles
    com_error: float  # [m]
    base_orientation_error: float  # [rad]
    iterations: int
    limit_hits: int  # leg joints at a URDF position limit
    velocity_limited: bool  # the per-tick motion bound was active
    unreachable: bool


class WholeBodyIK:
    """Warm-started per-tick solver; ``reset`` forgets the previous solution."""

    def __init__(self, robot: RobotModel, settings: IKSettings) -> None:
        self._m = robot.reduced
        self._d = self._m.createData()
        self._s = settings
        self._lf, self._rf = robot.left.frame_id, robot.right.frame_id
        self._q_ref = robot.q_ref_reduced
        m = self._m
        self._qmin = m.lowerPositionLimit[7:].copy()
        self._qmax = m.upperPositionLimit[7:].copy()
        self._vmax = np.concatenate(
            [
                np.full(3, settings.base_linear_velocity_limit),
                np.full(3, settings.base_angular_velocity_limit),
                m.velocityLimit[6:],
            ]
        )
        w = np.ones(18)
        w[12:15] = settings.com_weight
        w[15:18] = settings.base_orientation_weight
        self._w = w
        self._J = np.zeros((18, m.nv))
        self._J[15:18, 3:6] = np.eye(3)  # base angular velocity is v[3:6], LOCAL
        self._e = np.zeros(18)
        self._q: np.ndarray | None = None
        # tangent-space motion of the last tick; updated in place by the next one
        self._last_step = np.zeros(m.nv)
        # per-call scratch (small arrays: numpy's per-call cost dominates, not the arithmetic)
        nv, nj = m.nv, m.nv - 6
        self._bound, self._neg_bound = np.empty(nv), np.empty(nv)  # per-tick motion bound
        self._lo, self._hi = np.empty(nv), np.empty(nv)  # per-step box
        self._joint_scratch = np.empty(nj)
        self._limit_margins = np.empty(2 * nj)  # q - qmin, then qmax - q
        self._e_scratch = np.empty(18)  # |e|, w * e, e * e
        self._JtW = np.empty((nv, 18), order="F")  # the layout of J.T * w
        self._H = np.empty((nv, nv))
        self._H_diag = self._H.reshape(-1)[:: nv + 1]  # view of H's diagonal
        self._g = np.empty(nv)
        # a view into d.oMi (sized once with d): it follows every forwardKinematics
        self._base_rt = self._d.oMi[1].rotation.T
        self._rot_err = np.empty((3, 3))

    @property
    def previous(self) -> np.ndarray | None:
        """The last solution (reduced configuration), or None before the first tick."""
        return self._q

    def reset(self) -> None:
        self._q = None
        self._last_step.fill(0.0)

    def _errors(
        self, q: np.ndarray, left: pin.SE3, right: pin.SE3, com: np.ndarray, rot: np.ndarray
    ) -> None:
        """Kinematics and task errors at ``q`` into ``self._e``."""
        m, d, e = self._m, self._d, self._e
        pin.forwardKinematics(m, d, q)
        e[0:6] = pin.log6(pin.updateFramePlacement(m, d, self._lf).actInv(left)).vector
        e[6:12] = pin.log6(pin.updateFramePlacement(m, d, self._rf).actInv(right)).vector
        np.subtract(com, pin.centerOfMass(m, d, _POSITION, False), out=e[12:15])
        e[15:18] = pin.log3(np.matmul(self._base_rt, rot, out=self._rot_err))

    def _jacobians(self) -> None:
        """Task Jacobians at the configuration of the last ``_errors`` into ``self._J``."""
        m, d, J = self._m, self._d, self._J
        pin.computeJointJacobians(m, d)
        J[12:15] = pin.jacobianCenterOfMass(m, d, False)
        J[0:6] = pin.getFrameJacobian(m, d, self._lf, _LOCAL)
        J[6:12] = pin.getFrameJacobian(m, d, self._rf, _LOCAL)

    def _step(self, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, bool]:
        """Box-constrained weighted LM step: clamp the violators and re-solve the rest.

        Returns the step and whether any component was clamped.
        """
        J, e, w = self._J, self._e, self._w
        JtW = np.multiply(J.T, w, out=self._JtW)
        H = np.matmul(JtW, J, out=self._H)
        self._H_diag += float(e @ np.multiply(w, e, out=self._e_scratch)) + self._s.damping
        g = np.matmul(JtW, e, out=self._g)
        dq = _spd_solve(H, g)
        if not _any((dq < lo) | (dq > hi)):
            return dq, False
        free = np.ones(dq.size, dtype=bool)
        for _ in range(dq.size):
            out = free & ((dq < lo) | (dq > hi))
            if not out.any():
                break
            free &= ~out
            fixed = ~free
            dq[fixed] = np.minimum(np.maximum(dq[fixed], lo[fixed]), hi[fixed])
            if free.any():
                rhs = g[free] - H[np.ix_(free, fixed)] @ dq[fixed]
                dq[free] = _spd_solve(H[np.ix_(free, free)], rhs)
        return np.minimum(np.maximum(dq, lo, out=dq), hi, out=dq), True

    def solve(
        self,
        left: pin.SE3,
        right: pin.SE3,
        com: np.ndarray,
        base_rotation: np.ndarray,
        dt: float,
    ) -> IKResult:
        """One tick: targets for both soles, the CoM and the base orientation."""
        s, m, e, e_scratch = self._s, self._m, self._e, self._e_scratch
        qmin, qmax, lo, hi = self._qmin, self._qmax, self._lo, self._hi
        start = self._q
        bound, neg_bound = self._bound, self._neg_bound
        # the tick's motion so far, in place of the last tick's (which it starts from)
        moved = self._last_step
        if start is None:  # nothing published yet: start from the reference posture, no bound
            bound.fill(np.inf)
            neg_bound.fill(-np.inf)
            moved.fill(0.0)
            q, iterations = self._q_ref.copy(), s.initial_iterations
        else:  # warm start: the previous solution moved on at its last velocity
            np.multiply(self._vmax, dt, out=bound)
            np.negative(bound, out=neg_bound)
            np.maximum(moved, neg_bound, out=moved)
            np.minimum(moved, bound, out=moved)
            joints, start_joints = moved[6:], start[7:]
            np.add(start_joints, joints, out=joints)
            np.maximum(joints, qmin, out=joints)
            np.minimum(joints, qmax, out=joints)
            np.subtract(joints, start_joints, out=joints)
            q, iterations = pin.integrate(m, start, moved), s.max_iterations
        joint_gap = self._joint_scratch
        lo_joints, hi_joints = lo[6:], hi[6:]
        velocity_limited = False
        done = 0
        for done in range(iterations + 1):
            self._errors(q, left, right, com, base_rotation)
            if done == iterations or _max(np.abs(e, out=e_scratch)) < s.tolerance:
                break
            self._jacobians()
            np.subtract(neg_bound, moved, out=lo)
            np.subtract(bound, moved, out=hi)
            np.maximum(lo_joints, np.subtract(qmin, q[7:], out=joint_gap), out=lo_joints)
            np.minimum(hi_joints, np.subtract(qmax, q[7:], out=joint_gap), out=hi_joints)
            np.maximum(hi, lo, out=hi)  # empty box (float noise): stay put
            dq, clamped = self._step(lo, hi)
            moved += dq
            q = pin.integrate(m, q, dq)
            if clamped:  # land exactly on the limits despite rounding
                q_joints = q[7:]
                np.minimum(np.maximum(q_joints, qmin, out=q_joints), qmax, out=q_joints)
                velocity_limited |= bool(_any(np.abs(moved) >= bound - 1e-12))
        norms = np.sqrt(np.add.reduceat(np.multiply(e, e, out=e_scratch), _TASK_STARTS)).tolist()
        margins, nj = self._limit_margins, qmin.size
        np.subtract(q[7:], qmin, out=margins[:nj])
        np.subtract(qmax, q[7:], out=margins[nj:])
        hits = np.count_nonzero(margins < _AT_LIMIT)
        self._q = q
        return IKResult(
            q=q,
            foot_position_error=max(norms[0], norms[2]),
            foot_orientation_error=max(norms[1], norms[3]),
            com_error=norms[4],
            base_orientation_error=norms[5],
            iterations=done,
            limit_hits=int(hits),
            velocity_limited=velocity_limited,
            unreachable=max(norms) > s.unreachable_threshold,
        )
