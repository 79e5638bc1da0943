"""What to do with the steps not yet fixed: lipm_msgs/StepCommand without its header.

Teleop produces it, the walk generator takes it; both cores use this type and their nodes
convert it from and to the message.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class StepCommand:
    """``walk`` false: finish and come to rest. Strides [m] and turn [rad, counter-clockwise]
    are per step, in the walking frame (paper 3.3)."""

    walk: bool
    stride_x: float = 0.0
    stride_y: float = 0.0
    turn: float = 0.0


STOP = StepCommand(walk=False)
