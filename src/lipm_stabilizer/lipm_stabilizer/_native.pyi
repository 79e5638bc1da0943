"""Type stub of the compiled kernels (``cpp/``, built by CMakeLists.txt as ``_native``)."""

from typing import Any

import numpy as np
import pinocchio as pin

class WholeBodyIK:
    """Warm-started per-tick whole-body IK on a (reduced) pinocchio Model and its Data."""

    def __init__(
        self, model: pin.Model, data: pin.Data, left_frame: int, right_frame: int,
        q_ref: np.ndarray, velocity_limit: np.ndarray, weights: np.ndarray, damping: float,
        tolerance: float, unreachable_threshold: float, max_iterations: int,
        initial_iterations: int,
    ) -> None: ...
    def solve(
        self, left: pin.SE3, right: pin.SE3, com: np.ndarray, base_rotation: np.ndarray,
        dt: float,
    ) -> tuple[np.ndarray, float, float, float, float, int, int, bool, bool]:
        """(q, foot_position_error, foot_orientation_error, com_error, base_orientation_error,
        iterations, limit_hits, velocity_limited, unreachable)"""
    def hold(self, q: np.ndarray) -> None:
        """Carry on from q at rest: the next solve starts there, without motion of its own."""

class FeedForward:
    """Inverse dynamics with contact wrenches on a pinocchio Model and its Data."""

    def __init__(
        self, model: pin.Model, data: pin.Data, left_frame: int, right_frame: int,
        effort_limit: np.ndarray,
    ) -> None: ...
    def kinematics(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left sole origin, right sole origin) after the joint Jacobians at q"""
    def torques(
        self, v: np.ndarray, a: np.ndarray, share_left: float, share_right: float,
        wrench_left: np.ndarray, wrench_right: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, int, float]:
        """(tau, wrench_left, wrench_right, worst_effort_ratio, effort_clipped, base_residual)"""

class WholeBodyTick:
    """Sole targets, IK, joint rates and feed-forward torques of one tick in one call."""

    def __init__(
        self, ik: WholeBodyIK, feed_forward: FeedForward, reduced: pin.Model, full: pin.Model,
        reduced_to_full_q: list[int], reduced_to_full_v: list[int], q_ref_full: np.ndarray,
        mass: float,
    ) -> None: ...
    def tick(
        self, left_position: np.ndarray, left_quaternion: np.ndarray,
        right_position: np.ndarray, right_quaternion: np.ndarray, zmp: np.ndarray,
        theta: np.ndarray, weight_left: float, weight_right: float, com: np.ndarray,
        base_quaternion: np.ndarray, com_acceleration: np.ndarray, support: int, dt: float,
        q_prev: np.ndarray | None, v_prev: np.ndarray | None, dt_prev: float,
    ) -> tuple[Any, ...]:
        """the fields of lipm_stabilizer.stabilizer.WholeBody, in order"""
