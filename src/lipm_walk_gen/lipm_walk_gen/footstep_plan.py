"""Footstep plans: footholds given from outside (a planner), checked before the walk takes them.

A plan is walked exactly: each foothold lands where the plan puts it. The CoM still follows the
paper. Eq. 17 says where the ankle would go for the gait of the plan's own steps (the periodic
gait alternating this step and the next, ``periodic_end_states``); during the single support on
the planned foothold the ZMP is held at that point, inside the sole, so the CoM moves exactly as
eq. 16 moves it about the eq. 17 foothold (``zmp_offset``). Where that point lies beyond the
sole, the ZMP stops at the sole's edge, less a margin, and the next steps' eq. 17 absorbs the
rest, as it absorbs any disturbance. The last two footholds are the capture and closing steps
of ``start_stop``: the walk comes to rest between them.

Reach, per foothold, from the one before it (the support foot), in the frame of the step's
mid-heading, as ``step_geometry`` lays out a commanded step: the stride along it at most
``max_stride_x``, the sideways motion beyond the nominal width at most twice ``max_stride_y``
(the outward foot takes a two-step lateral stride), the turn at most ``max_turn``, and the
landing sole at least ``lateral_clearance`` to its own side of the support sole (no crossing,
``min_foot_separation`` kept).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from lipm_common.sides import Side
from lipm_walk_gen.foot_placement import State, StepTiming, periodic_end_states
from lipm_walk_gen.footprint import lateral_clearance
from lipm_walk_gen.params import MIN_STEP_PERIOD, SPECS, WalkParams
from lipm_walk_gen.rotation import wrap_angle
from lipm_walk_gen.start_stop import clip_to_sole
from lipm_walk_gen.swing import Pose2

TOLERANCE = 1e-9
"""Slack [m, rad] on the reach limits, for footholds computed at the limit."""
SINGLE_SUPPORT_RANGE: tuple[float, float] = next(
    (float(spec.low or 0.0), float(spec.high or math.inf)) for spec in SPECS
    if spec.name == "single_support_time")
"""[s] The single support a planned step period may leave: that of single_support_time."""


class PlannedStep(NamedTuple):
    """One foothold of a plan: the foot that lands, where (x, y, yaw on the ground), and the
    step period ending with its touch-down (None: the walk's single_support_time +
    double_support_time). The double support keeps its time, the swing takes the rest."""

    side: Side
    pose: Pose2
    period: float | None = None


def single_support_of(step: PlannedStep, params: WalkParams) -> float:
    """T_s of the single support in which ``step``'s foot swings."""
    if step.period is None:
        return params.single_support_time
    return step.period - params.double_support_time


class PlanError(ValueError):
    """A plan that cannot be walked: ``index`` is its first bad foothold (None: the plan as a
    whole, e.g. its frame)."""

    def __init__(self, index: int | None, reason: str) -> None:
        super().__init__(f"the plan: {reason}" if index is None else f"foothold {index}: {reason}")
        self.index = index
        self.reason = reason


def relative(support: Pose2, landing: Pose2) -> tuple[float, float, float]:
    """(dx, dy, dyaw) of ``landing`` in the frame of ``support`` (``step_map``'s step)."""
    c, s = math.cos(support[2]), math.sin(support[2])
    rx, ry = landing[0] - support[0], landing[1] - support[1]
    return c * rx + s * ry, -s * rx + c * ry, wrap_angle(landing[2] - support[2])


def reach_error(support: Pose2, landing: Pose2, side: Side, params: WalkParams) -> str | None:
    """Why ``side``'s foot cannot step from ``support`` (the other foot) to ``landing``; None
    when it can (see the module docstring)."""
    dx, dy, turn = relative(support, landing)
    if abs(turn) > params.max_turn + TOLERANCE:
        return f"turns {turn:+.4f} rad from the other foot, beyond max_turn {params.max_turn:g}"
    half = 0.5 * turn
    c, s = math.cos(half), math.sin(half)
    stride = c * dx + s * dy
    outward = side.sign * (-s * dx + c * dy) - params.step_width * c
    if abs(stride) > params.max_stride_x + TOLERANCE:
        return f"a stride of {stride:+.4f} m, beyond max_stride_x {params.max_stride_x:g}"
    clearance = lateral_clearance(
        turn, params.foot_length, params.foot_width, params.min_foot_separation
    )
    if side.sign * dy < 0.0:
        return f"the {side.label} leg would cross the other ({dy:+.4f} m to the side)"
    if side.sign * dy < clearance - TOLERANCE:
        return (f"the soles would come closer than min_foot_separation "
                f"{params.min_foot_separation:g} m")
    if outward > 2.0 * params.max_stride_y + TOLERANCE:
        return (f"{outward:.4f} m sideways beyond the step width, more than twice max_stride_y "
                f"{params.max_stride_y:g}")
    return None


def check_plan(
    steps: Sequence[PlannedStep],
    feet: dict[Side, Pose2],
    first_side: Side | None,
    params: WalkParams,
) -> None:
    """Raise ``PlanError`` at the first foothold the walk cannot take.

    ``feet``: where each foot stands once the footholds already fixed have landed;
    ``first_side``: the foot that must land first (the walk in progress alternates), None when
    either may (a walk that starts from rest).
    """
    low, high = SINGLE_SUPPORT_RANGE
    for i, step in enumerate(steps):
        if not all(math.isfinite(v) for v in (*step.pose, step.period or 0.0)):
            raise PlanError(i, "not finite")
        if step.period is not None and not (
            low <= single_support_of(step, params) <= high
            and step.period >= MIN_STEP_PERIOD - TOLERANCE
        ):
            raise PlanError(i, f"a step period of {step.period:g} s: it must be at least "
                               f"{MIN_STEP_PERIOD:g} s and leave a single support in "
                               f"[{low:g}, {high:g}] s after the double support")
        expected = first_side if i == 0 else steps[i - 1].side.other
        if expected is not None and step.side is not expected:
            raise PlanError(i, f"the {expected.label} foot lands next, not the {step.side.label}")
        support = feet[step.side.other] if i == 0 else steps[i - 1].pose
        if (reason := reach_error(support, step.pose, step.side, params)) is not None:
            raise PlanError(i, reason)


def unwrapped(steps: Sequence[PlannedStep], feet: dict[Side, Pose2]) -> list[PlannedStep]:
    """``steps`` with each heading within half a turn of the foothold's before it (the support
    foot's for the first): the walk's headings count on past +-pi, a plan's may wrap."""
    out, previous = [], feet[steps[0].side.other][2] if steps else 0.0
    for step in steps:
        previous += wrap_angle(step.pose[2] - previous)
        out.append(step._replace(pose=(step.pose[0], step.pose[1], previous)))
    return out


def plan_end_state(
    support: Pose2, landing: Pose2, after: Pose2, timing: StepTiming,
    timing_after: StepTiming | None = None,
) -> State:
    """Eq. 17's desired end state on ``landing``: that of the periodic gait alternating the step
    support -> landing and the step landing -> after. ``timing``: of the single support on
    ``landing`` (the swing to ``after``), ``timing_after`` of the one on ``after`` (in that gait,
    the swing to ``landing``; default: the same)."""
    return periodic_end_states(
        relative(support, landing), relative(landing, after), timing, timing_after)[0]


def zmp_offset(
    eq17: tuple[float, float], foot: Pose2, params: WalkParams
) -> tuple[tuple[float, float], float]:
    """Where the ZMP stays, from the planned ankle ``foot``, to stand in for the eq. 17 foothold
    ``eq17``: the difference, kept inside the sole (world frame); and how far [m] the sole
    fell short of it."""
    return clip_to_sole(eq17[0] - foot[0], eq17[1] - foot[1], foot[2], params)
