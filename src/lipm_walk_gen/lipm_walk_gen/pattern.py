"""What the generator takes and gives: commands, foot poses, footsteps, 200 Hz samples.

Plain data, no ROS types: the node converts them to lipm_msgs (StepCommand, Footstep,
Footsteps, WalkTarget). Constants match the message constants.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SUPPORT_DOUBLE = 0
SUPPORT_LEFT = 1
SUPPORT_RIGHT = 2
LEFT = 1
RIGHT = 2


def side_sign(side: int) -> float:
    """+1 for LEFT (y left of the walking frame), -1 for RIGHT."""
    return 1.0 if side == LEFT else -1.0


def other_side(side: int) -> int:
    """RIGHT for LEFT and LEFT for RIGHT."""
    return RIGHT if side == LEFT else LEFT


@dataclass(frozen=True, slots=True)
class StepCommand:
    """What to do with the steps not yet fixed (lipm_msgs/StepCommand, header aside).

    stride_x, stride_y [m] and turn [rad, counter-clockwise] are per step, in the walking frame.
    """

    walk: bool
    stride_x: float = 0.0
    stride_y: float = 0.0
    turn: float = 0.0


@dataclass(frozen=True, slots=True)
class FootPose:
    """Sole frame: position (3,) of the ankle projection, quaternion (4,) as (x, y, z, w)."""

    position: np.ndarray
    quaternion: np.ndarray


@dataclass(frozen=True, slots=True)
class Footstep:
    """One foothold: step number since start (0 = first step), LEFT/RIGHT, pose, landing time."""

    index: int
    side: int
    pose: FootPose
    touchdown: float


@dataclass(frozen=True, slots=True)
class PatternSample:
    """One instant of the pattern (lipm_msgs/WalkTarget without the header)."""

    t: float
    step_index: int
    support: int
    phase: float
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    zmp: np.ndarray
    left_foot: FootPose
    right_foot: FootPose
    base_orientation: np.ndarray
    next_footstep: Footstep
