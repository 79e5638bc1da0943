"""What the generator gives: foot poses, footsteps, 200 Hz samples.

Plain data, no ROS types: the node converts them to lipm_msgs (Footstep, Footsteps,
WalkTarget). The commands it takes are ``lipm_common.step_command.StepCommand``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lipm_common.sides import Side, Support


@dataclass(frozen=True, slots=True)
class FootPose:
    """Sole frame: position (3,) of the ankle projection, quaternion (4,) as (x, y, z, w)."""

    position: np.ndarray
    quaternion: np.ndarray


@dataclass(frozen=True, slots=True)
class Footstep:
    """One foothold: step number since start (0 = first step), LEFT/RIGHT, pose, landing time."""

    index: int
    side: Side
    pose: FootPose
    touchdown: float


@dataclass(frozen=True, slots=True)
class PatternSample:
    """One instant of the pattern (lipm_msgs/WalkTarget without the header)."""

    t: float
    step_index: int
    support: Support
    phase: float
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    zmp: np.ndarray
    left_foot: FootPose
    right_foot: FootPose
    base_orientation: np.ndarray
    next_footstep: Footstep
