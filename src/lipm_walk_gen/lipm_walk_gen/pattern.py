"""What the generator gives: foot poses, footsteps, 200 Hz samples.

Plain data, no ROS types: the node converts them to lipm_msgs (Footstep, Footsteps,
WalkTarget). The commands it takes are ``lipm_common.step_command.StepCommand``.

Immutable records; the two that every 200 Hz sample builds are NamedTuples (made in a fraction
of a frozen dataclass's time). Their arrays are shared between samples where the numbers do not
change (a foot standing, the ZMP held at an ankle, the body's heading between turns): read
them, never write into them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from lipm_common.sides import Side, Support


class FootPose(NamedTuple):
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


class PatternSample(NamedTuple):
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
