"""Whole-body inverse kinematics per tick: floating base + 12 leg joints, 18 task rows.

Tasks (all in one weighted Levenberg-Marquardt step, Sugihara's damping
``lambda = e' W e + damping``): each sole's 6-D pose (LOCAL frame, error ``log6(M^-1 M*)``),
the whole-body CoM (world), the base orientation (LOCAL, error ``log3(R' R*)``). 18 unknowns
and 18 rows: a reachable target is solved exactly; an unreachable one ends at the weighted
closest posture (feet first), flagged. Each step is box-constrained (clamp and re-solve) by the
URDF position limits and by the per-tick motion bound (URDF velocity limit x dt for joints,
configured limits for the base) around the previous tick's output.

The solver runs compiled (``cpp/whole_body_ik.hpp``, on Pinocchio's C++ API): written with
Pinocchio's Python calls, interpreter overhead was most of its cost.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from . import _native
from .robot_model import RobotModel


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
    """Warm-started per-tick solver (the compiled ``_native.WholeBodyIK``, on a Data of its own)."""

    def __init__(self, robot: RobotModel, settings: IKSettings) -> None:
        m = robot.reduced
        velocity_limit = np.concatenate(
            [
                np.full(3, settings.base_linear_velocity_limit),
                np.full(3, settings.base_angular_velocity_limit),
                m.velocityLimit[6:],
            ]
        )
        weights = np.ones(18)
        weights[12:15] = settings.com_weight
        weights[15:18] = settings.base_orientation_weight
        self._kernel = _native.WholeBodyIK(
            m, m.createData(), robot.left_frame_reduced, robot.right_frame_reduced,
            robot.q_ref_reduced,
            velocity_limit, weights, settings.damping, settings.tolerance,
            settings.unreachable_threshold, settings.max_iterations, settings.initial_iterations,
        )

    @property
    def kernel(self) -> _native.WholeBodyIK:
        """The compiled solver (which ``_native.WholeBodyTick`` calls)."""
        return self._kernel

    def solve(
        self,
        left: pin.SE3,
        right: pin.SE3,
        com: np.ndarray,
        base_rotation: np.ndarray,
        dt: float,
    ) -> IKResult:
        """One tick: targets for both soles, the CoM and the base orientation."""
        return IKResult(*self._kernel.solve(left, right, com, base_rotation, dt))

    def hold(self, q: np.ndarray) -> None:
        """Carry on from the reduced configuration q at rest (after a gap or a failed tick)."""
        self._kernel.hold(q)
