"""Feed-forward joint torques of the planned motion: tau = RNEA(q, v, a) - sum_i J_i' w_i.

First guess of the contact wrenches: the total force of the centroidal dynamics of the plan,
F = m (c_ddot - g), acting at the reference ZMP (no moment about it), split between the feet by
the ZMP: all on the support foot in single support; in double support in the ratio of the ZMP's
position along the segment between the two soles, each foot's centre of pressure shifted by
the ZMP's offset from that segment, so that the two wrenches together have no moment about the
ZMP. Wrenches are expressed at each sole frame's origin in world axes, the dual of Pinocchio's
LOCAL_WORLD_ALIGNED frame Jacobian.

The LIPM is a point mass: the whole body's motion (swing leg, angular momentum) needs a
somewhat different contact wrench, which shows as a residual in the six floating-base rows of
RNEA - sum J' w (``base_residual``). No joint torque can supply that residual, so torques
computed with the first guess make the robot accelerate away from the plan (in simulation the
support foot's ZMP drifted 4 cm off and the robot leaned 2 deg per step). The wrenches are
therefore corrected to cancel it exactly: in single support the support foot's wrench is the
one the base rows determine; in double support the correction is shared by load (the
least-norm correction weighted by each foot's share), so the torques realise the planned
motion of every body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.linalg import lapack

from .robot_model import RobotModel
from .vec3 import cross

SUPPORT_DOUBLE, SUPPORT_LEFT, SUPPORT_RIGHT = 0, 1, 2
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A x = b by LU with partial pivoting (LAPACK gesv, as numpy.linalg.solve, without its
    Python-side checks: a third of the cost on a 6 x 6 system)."""
    _, _, x, info = lapack.dgesv(A, b)
    if info != 0:
        raise np.linalg.LinAlgError("singular base Jacobian")
    return x


def left_share(zmp: np.ndarray, left: np.ndarray, right: np.ndarray) -> float:
    """Fraction of the load on the left foot in double support: the ZMP's position along the
    horizontal segment right sole -> left sole, clipped to [0, 1]."""
    rx, ry = float(right[0]), float(right[1])
    ax, ay = float(left[0]) - rx, float(left[1]) - ry
    length2 = ax * ax + ay * ay
    if length2 < 1e-12:
        return 0.5
    return min(max(((float(zmp[0]) - rx) * ax + (float(zmp[1]) - ry) * ay) / length2, 0.0), 1.0)


def load_shares(
    support: int, zmp: np.ndarray, left: np.ndarray, right: np.ndarray
) -> tuple[float, float]:
    """Fraction of the load on the left and on the right foot."""
    if support == SUPPORT_LEFT:
        return 1.0, 0.0
    if support == SUPPORT_RIGHT:
        return 0.0, 1.0
    share = left_share(zmp, left, right)
    return share, 1.0 - share


def split_contact_wrench(
    shares: tuple[float, float], zmp: np.ndarray, force: np.ndarray, left: np.ndarray,
    right: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Wrenches (force, moment about the sole origin; world axes) on the left and right soles
    whose sum is ``force`` acting at ``zmp``, shared by ``shares`` (``load_shares``).
    ``left``/``right`` are the sole origins."""
    offset = (zmp - (shares[0] * left + shares[1] * right)).tolist()  # CoP from the sole origin
    f = force.tolist()
    whole = np.array((*f, *cross(offset, f)))
    return shares[0] * whole, shares[1] * whole


@dataclass(frozen=True)
class FeedForwardResult:
    tau: np.ndarray  # per actuated joint, clipped to the URDF effort limits
    left_wrench: np.ndarray  # 6, at the sole origin, world axes
    right_wrench: np.ndarray
    worst_effort_ratio: float  # max |tau| / effort limit before clipping
    effort_clipped: int  # joints clipped this tick
    base_residual: float  # |free-flyer rows of RNEA - J' w| of the first guess: plan vs LIPM


class FeedForward:
    """Inverse dynamics on the whole-body model (every actuated joint)."""

    def __init__(self, robot: RobotModel) -> None:
        self._robot = robot
        self._m = robot.full
        self._d = self._m.createData()
        self._limits = self._m.effortLimit[6:].copy()
        self._neg_limits = -self._limits
        self._gravity = self._m.gravity.linear.copy()

    def placement(self, frame_id: int) -> pin.SE3:
        """World placement of a whole-body frame at the configuration of the last ``compute``."""
        return pin.updateFramePlacement(self._m, self._d, frame_id)

    def compute(
        self,
        q: np.ndarray,
        v: np.ndarray,
        a: np.ndarray,
        support: int,
        zmp: np.ndarray,
        com_acceleration: np.ndarray,
    ) -> FeedForwardResult:
        """Torques for the whole-body state (q, v, a) with the plan's contact wrenches."""
        m, d, r = self._m, self._d, self._robot
        force = r.mass * (com_acceleration - self._gravity)
        pin.computeJointJacobians(m, d, q)
        frames = (r.left_frame_full, r.right_frame_full)
        origins = [pin.updateFramePlacement(m, d, f).translation for f in frames]
        shares = load_shares(support, zmp, origins[0], origins[1])
        wrenches = list(split_contact_wrench(shares, zmp, force, origins[0], origins[1]))
        tau = pin.rnea(m, d, q, v, a).copy()
        jacobians = [pin.getFrameJacobian(m, d, fid, _LWA) for fid in frames]
        for J, w in zip(jacobians, wrenches, strict=True):
            tau -= J.T @ w
        base = tau[:6]
        residual = math.sqrt(float(base @ base))
        # base rows: sum_i J_i,base' (share_i dw_i) = tau_base, least norm in dw: with
        # B_i = J_i,base (6 x 6, invertible for a free flyer), share_i dw_i = share_i^2 B_i y,
        # (sum_i share_i^2 B_i' B_i) y = tau_base; one loaded foot: B' (dw) = tau_base
        loaded = [i for i in (0, 1) if shares[i] > 0.0]
        if len(loaded) == 1:
            i = loaded[0]
            corrections = [(i, _solve(jacobians[i][:, :6].T, base))]
        else:
            blocks = [jacobians[i][:, :6] for i in loaded]
            normal = sum(shares[i] ** 2 * (B.T @ B) for i, B in zip(loaded, blocks, strict=True))
            y = _solve(normal, base)
            corrections = [
                (i, shares[i] ** 2 * (B @ y)) for i, B in zip(loaded, blocks, strict=True)
            ]
        for i, dw in corrections:
            wrenches[i] = wrenches[i] + dw
            tau -= jacobians[i].T @ dw
        joints = tau[6:]
        ratio = np.abs(joints) / self._limits
        clipped = np.minimum(np.maximum(joints, self._neg_limits), self._limits)  # np.clip
        return FeedForwardResult(
            tau=clipped,
            left_wrench=wrenches[0],
            right_wrench=wrenches[1],
            worst_effort_ratio=float(ratio.max()),
            effort_clipped=int(np.count_nonzero(ratio > 1.0)),
            base_residual=residual,
        )
