"""Where a commanded step puts the next foot relative to the support foot.

Conventions:
- The walking frame turns by ``turn`` at every foot place (paper 3.3, Fig. 8: pi/10 per step
  closes a circle in 20 steps); the landing foot's yaw is the support foot's yaw + turn.
- Stepping while turning: the stride (stride_x, stride_y) is applied along the step's
  mid-heading, half-way between the support foot's yaw and the landing foot's yaw. Backward
  walking while turning then moves the foot straight back along a heading between the two
  feet instead of along the new heading, which would curl it behind the support foot.
- A lateral stride is split across steps so that the feet never come closer: the foot moving
  outward (the left one for stride_y > 0) takes the whole two-step displacement 2 stride_y, the
  other foot just closes back to the nominal width; the average stays stride_y per step.
- Clearance: the landing ankle stays at least ``lateral_clearance`` to the side of the support
  ankle, in the support foot's frame; a turn that would bring the soles closer than
  ``min_foot_separation`` widens the step (the outward-moving foot takes it).
"""

from __future__ import annotations

import math

from lipm_common.sides import Side
from lipm_common.step_command import StepCommand
from lipm_walk_gen.footprint import lateral_clearance
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.swing import Pose2

Step = tuple[float, float, float]
"""(dx, dy, dyaw) of the landing foot in the support foot's frame."""


def is_finite(command: StepCommand) -> bool:
    """False if any of the command's numbers is NaN or infinite."""
    return all(math.isfinite(v) for v in (command.stride_x, command.stride_y, command.turn))


def _limit(value: float, bound: float) -> float:
    return min(max(value, -bound), bound)


def clamp(command: StepCommand, params: WalkParams) -> StepCommand:
    """The command with stride and turn clamped to max_stride_x, max_stride_y, max_turn."""
    return StepCommand(
        walk=bool(command.walk),
        stride_x=_limit(command.stride_x, params.max_stride_x),
        stride_y=_limit(command.stride_y, params.max_stride_y),
        turn=_limit(command.turn, params.max_turn),
    )


def first_swing_side(command: StepCommand) -> Side:
    """The foot that leaves first: the one on the side of the lateral stride, else of the turn."""
    if command.stride_y != 0.0:
        return Side.LEFT if command.stride_y > 0.0 else Side.RIGHT
    return Side.RIGHT if command.turn < 0.0 else Side.LEFT


def commanded_step(command: StepCommand, landing_side: Side, params: WalkParams) -> Step:
    """The periodic gait's step for ``command`` landing foot ``landing_side`` (see module doc).

    With the walking frame W midway between the ankles, W_{k+1} = W_k + R(mid) (s_x, s_y_k) and
    ankles at +-w/2 across their own heading, the landing ankle relative to the support ankle is
    R(turn / 2)(s_x, s_y_k + sign w cos(turn / 2)) in the support frame.
    """
    sign = landing_side.sign
    outward = command.stride_y * sign > 0.0
    s_y = 2.0 * command.stride_y if outward else 0.0
    half = 0.5 * command.turn
    lateral = s_y + sign * params.step_width * math.cos(half)
    c, s = math.cos(half), math.sin(half)
    dx = c * command.stride_x - s * lateral
    dy = s * command.stride_x + c * lateral
    return dx, _clear(dy, command.turn, sign, params), command.turn


def _clear(dy: float, relative_yaw: float, sign: float, params: WalkParams) -> float:
    least = lateral_clearance(
        relative_yaw, params.foot_length, params.foot_width, params.min_foot_separation
    )
    return sign * max(sign * dy, least)


def keep_clear(support: Pose2, landing: Pose2, landing_side: Side, params: WalkParams) -> Pose2:
    """``landing`` moved outward along the support foot's lateral axis if it is too close."""
    c, s = math.cos(support[2]), math.sin(support[2])
    rx, ry = landing[0] - support[0], landing[1] - support[1]
    dx, dy = c * rx + s * ry, -s * rx + c * ry
    dy = _clear(dy, landing[2] - support[2], landing_side.sign, params)
    return support[0] + c * dx - s * dy, support[1] + s * dx + c * dy, landing[2]
