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
support foot's ZMP drifts off and the robot leans a little more at every step). The wrenches are
therefore corrected to cancel it exactly: in single support the support foot's wrench is the
one the base rows determine; in double support the correction is shared by load (the
least-norm correction weighted by each foot's share), so the torques realise the planned
motion of every body.

The share and split of the wrench are defined here, the Pinocchio part (RNEA, the Jacobians,
the base-row correction) runs compiled (``cpp/feed_forward.hpp``); a tick does all of it in
the stabilizer's compiled ``WholeBodyTick`` (``cpp/whole_body_tick.cpp``), ``compute`` is the
plain definition it replaces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from lipm_common.sides import Support

from . import _native
from .robot_model import RobotModel
from .vec3 import cross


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
    support: Support, zmp: np.ndarray, left: np.ndarray, right: np.ndarray
) -> tuple[float, float]:
    """Fraction of the load on the left and on the right foot."""
    if support == Support.LEFT:
        return 1.0, 0.0
    if support == Support.RIGHT:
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
        self._kernel = _native.FeedForward(
            self._m, self._d, robot.left_frame_full, robot.right_frame_full,
            self._m.effortLimit[6:],
        )
        self._gravity = self._m.gravity.linear.copy()

    @property
    def kernel(self) -> _native.FeedForward:
        """The compiled Pinocchio part (which ``_native.WholeBodyTick`` calls)."""
        return self._kernel

    def placement(self, frame_id: int) -> pin.SE3:
        """World placement of a whole-body frame at the configuration of the last ``compute``."""
        return pin.updateFramePlacement(self._m, self._d, frame_id)

    def place(self, q: np.ndarray) -> None:
        """Put ``placement``'s kinematics at q (after a failed tick left them elsewhere)."""
        self._kernel.kinematics(q)

    def compute(
        self,
        q: np.ndarray,
        v: np.ndarray,
        a: np.ndarray,
        support: Support,
        zmp: np.ndarray,
        com_acceleration: np.ndarray,
    ) -> FeedForwardResult:
        """Torques for the whole-body state (q, v, a) with the plan's contact wrenches."""
        force = self._robot.mass * (com_acceleration - self._gravity)
        left, right = self._kernel.kinematics(q)
        shares = load_shares(support, zmp, left, right)
        wrenches = split_contact_wrench(shares, zmp, force, left, right)
        return FeedForwardResult(*self._kernel.torques(v, a, *shares, *wrenches))
