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
        self._diag = slice(None, None, m.nv + 1)  # the diagonal of H.flat
        self._q: np.ndarray | None = None
        self._last_step = np.zeros(m.nv)  # tangent-space motion of the last tick

    @property
    def previous(self) -> np.ndarray | None:
        """The last solution (reduced configuration), or None before the first tick."""
        return self._q

    def reset(self) -> None:
        self._q = None
        self._last_step = np.zeros(self._m.nv)

    def _errors(
        self, q: np.ndarray, left: pin.SE3, right: pin.SE3, com: np.ndarray, rot: np.ndarray
    ) -> None:
        """Kinematics and task errors at ``q`` into ``self._e``."""
        m, d, e = self._m, self._d, self._e
        pin.forwardKinematics(m, d, q)
        for row, fid, target in ((0, self._lf, left), (6, self._rf, right)):
            e[row : row + 6] = pin.log6(pin.updateFramePlacement(m, d, fid).actInv(target)).vector
        e[12:15] = com - pin.centerOfMass(m, d, _POSITION, False)
        e[15:18] = pin.log3(d.oMi[1].rotation.T @ rot)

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
        JtW = J.T * w
        H = JtW @ J
        H.flat[self._diag] += float(e @ (w * e)) + self._s.damping
        g = JtW @ e
        dq = _spd_solve(H, g)
        if not ((dq < lo).any() or (dq > hi).any()):
            return dq, False
        free = np.ones(dq.size, dtype=bool)
        for _ in range(dq.size):
            out = free & ((dq < lo) | (dq > hi))
            if not out.any():
                break
            free &= ~out
            fixed = ~free
            dq[fixed] = np.clip(dq[fixed], lo[fixed], hi[fixed])
            if free.any():
                rhs = g[free] - H[np.ix_(free, fixed)] @ dq[fixed]
                dq[free] = _spd_solve(H[np.ix_(free, free)], rhs)
        return np.clip(dq, lo, hi), True

    def solve(
        self,
        left: pin.SE3,
        right: pin.SE3,
        com: np.ndarray,
        base_rotation: np.ndarray,
        dt: float,
    ) -> IKResult:
        """One tick: targets for both soles, the CoM and the base orientation."""
        s = self._s
        start = self._q
        # nothing published yet: start from the reference posture, no motion bound
        bound = np.full(self._m.nv, np.inf) if start is None else self._vmax * dt
        if start is None:
            q, moved, iterations = self._q_ref.copy(), np.zeros(self._m.nv), s.initial_iterations
        else:  # warm start: the previous solution moved on at its last velocity
            moved = np.clip(self._last_step, -bound, bound)
            moved[6:] = np.clip(start[7:] + moved[6:], self._qmin, self._qmax) - start[7:]
            q, iterations = pin.integrate(self._m, start, moved), s.max_iterations
        velocity_limited = False
        done = 0
        for done in range(iterations + 1):
            self._errors(q, left, right, com, base_rotation)
            if done == iterations or np.abs(self._e).max() < s.tolerance:
                break
            self._jacobians()
            lo, hi = -bound - moved, bound - moved
            lo[6:] = np.maximum(lo[6:], self._qmin - q[7:])
            hi[6:] = np.minimum(hi[6:], self._qmax - q[7:])
            hi = np.maximum(hi, lo)  # empty box (float noise): stay put
            dq, clamped = self._step(lo, hi)
            moved += dq
            q = pin.integrate(self._m, q, dq)
            if clamped:  # land exactly on the limits despite rounding
                np.clip(q[7:], self._qmin, self._qmax, out=q[7:])
                velocity_limited |= bool((np.abs(moved) >= bound - 1e-12).any())
        self._last_step = moved
        norms = np.sqrt(np.add.reduceat(self._e * self._e, _TASK_STARTS))
        foot_pos, foot_rot = max(norms[0], norms[2]), max(norms[1], norms[3])
        joints = q[7:]
        hits = np.count_nonzero(joints - self._qmin < _AT_LIMIT)
        hits += np.count_nonzero(self._qmax - joints < _AT_LIMIT)
        self._q = q
        return IKResult(
            q=q,
            foot_position_error=float(foot_pos),
            foot_orientation_error=float(foot_rot),
            com_error=float(norms[4]),
            base_orientation_error=float(norms[5]),
            iterations=done,
            limit_hits=int(hits),
            velocity_limited=velocity_limited,
            unreachable=bool(norms.max() > s.unreachable_threshold),
        )
