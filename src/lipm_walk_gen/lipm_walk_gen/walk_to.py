"""Footholds that take the walking frame to a goal pose: the plan behind the WalkTo action.

The walking frame W is the pose midway between the ankles with the feet's heading; a foot lands
at W + R(yaw)(0, +-step_width / 2). A segment moves W from its start to its end in n steps of
equal turn dyaw = (end yaw - start yaw) / n and a constant stride (e_x, e_y) along each step's
mid-heading (the frame path of ``step_geometry``'s commanded gait): the lateral stride is taken
only by the foot moving outward, 2 e_y at a time, so a sideways walk never brings the feet
closer than the step width. The end of the path is linear in (e_x, e_y), which are solved
for exactly.

Two ways to the goal are planned and the one with fewer steps is kept: a single segment that
turns, walks and sidesteps at once (near goals, sideways goals), or turn toward the goal, walk
straight, turn to the goal's heading (far goals, goals behind). Each segment takes the fewest
steps, from the number each limit needs on its own, that ``footstep_plan.check_plan``
accepts. The closing step brings the other foot alongside: the walk comes to rest with W on
the goal.
"""

from __future__ import annotations

import math

import numpy as np

from lipm_common.sides import Side
from lipm_walk_gen.footstep_plan import PlanError, PlannedStep, check_plan
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.rotation import wrap_angle
from lipm_walk_gen.swing import Pose2

MAX_SEGMENT_STEPS = 200
"""Most steps one segment may take before the goal is called out of reach."""
STRAIGHT = 1e-6
"""[m] A goal this close needs no walk toward it (turn in place only)."""


def walking_frame(feet: dict[Side, Pose2]) -> Pose2:
    """W: midway between the ankles, the mean of the two headings."""
    (lx, ly, lyaw), (rx, ry, ryaw) = feet[Side.LEFT], feet[Side.RIGHT]
    return 0.5 * (lx + rx), 0.5 * (ly + ry), lyaw + 0.5 * wrap_angle(ryaw - lyaw)


def compose(frame: Pose2, local: Pose2) -> Pose2:
    """``local`` (x, y, yaw in ``frame``) in the frame ``frame`` is expressed in."""
    c, s = math.cos(frame[2]), math.sin(frame[2])
    return (frame[0] + c * local[0] - s * local[1], frame[1] + s * local[0] + c * local[1],
            wrap_angle(frame[2] + local[2]))


def pose_error(frame: Pose2, goal: Pose2) -> tuple[float, float]:
    """(distance, goal heading - frame heading in [-pi, pi)) from ``frame`` to ``goal``."""
    return math.hypot(goal[0] - frame[0], goal[1] - frame[1]), wrap_angle(goal[2] - frame[2])


def foot_at(frame: Pose2, side: Side, width: float) -> Pose2:
    """Where ``side``'s foot stands in walking frame ``frame``."""
    x, y, yaw = frame
    half = 0.5 * width * side.sign
    return x - math.sin(yaw) * half, y + math.cos(yaw) * half, yaw


def _segment(start: Pose2, end: Pose2, n: int, first: Side, width: float) -> list[PlannedStep]:
    """n footholds moving W from ``start`` to ``end`` (see the module docstring), ``first``
    landing first; the last lands on ``end``."""
    turn = wrap_angle(end[2] - start[2]) / n
    sides = [first if k % 2 == 0 else first.other for k in range(n)]
    mids = start[2] + turn * (np.arange(n) + 0.5)
    along = np.column_stack([np.cos(mids), np.sin(mids)])
    across = np.column_stack([-np.sin(mids), np.cos(mids)])
    goal = np.array([end[0] - start[0], end[1] - start[1]])

    def solve(shares: np.ndarray) -> np.ndarray:
        system = np.column_stack([along.sum(axis=0), (shares[:, None] * across).sum(axis=0)])
        return np.linalg.lstsq(system, goal, rcond=None)[0]

    shares = np.ones(n)
    e_x, e_y = solve(shares)
    if abs(e_y) > STRAIGHT:  # the foot on the side of the motion takes it
        outward = np.array([side.sign * e_y > 0.0 for side in sides])
        if outward.any():
            shares = 2.0 * outward
            e_x, e_y = solve(shares)
    steps, x, y = [], start[0], start[1]
    for k in range(n):
        x += e_x * along[k, 0] + e_y * shares[k] * across[k, 0]
        y += e_x * along[k, 1] + e_y * shares[k] * across[k, 1]
        frame = (x, y, start[2] + turn * (k + 1))
        steps.append(PlannedStep(sides[k], foot_at(frame, sides[k], width)))
    return steps


def _fewest(
    start: Pose2, end: Pose2, first: Side, prior: list[PlannedStep], feet: dict[Side, Pose2],
    first_side: Side | None, params: WalkParams,
) -> list[PlannedStep]:
    """The segment start -> end with the fewest steps the walk can take after ``prior``."""
    c, s = math.cos(start[2]), math.sin(start[2])
    dx, dy = end[0] - start[0], end[1] - start[1]
    along, across = abs(c * dx + s * dy), abs(-s * dx + c * dy)
    turn = abs(wrap_angle(end[2] - start[2]))
    if math.hypot(along, across) <= STRAIGHT and turn <= STRAIGHT:
        return []
    # from the steps each limit needs on its own (sideways: max_stride_y a step on average)
    least = max(1, *(math.ceil(need / max(limit, 1e-9) - 1e-9) for need, limit in (
        (along, params.max_stride_x), (across, params.max_stride_y), (turn, params.max_turn))))
    reason = "no stride can move it"
    for n in range(least, MAX_SEGMENT_STEPS + 1):
        steps = _segment(start, end, n, first, params.step_width)
        try:
            check_plan(prior + steps, feet, first_side, params)
        except PlanError as err:
            reason = err.reason
            continue
        return steps
    raise ValueError(f"out of reach in {MAX_SEGMENT_STEPS} steps: {reason}")


def plan_to(
    goal: Pose2, feet: dict[Side, Pose2], first_side: Side | None, params: WalkParams
) -> list[PlannedStep]:
    """Footholds from ``feet`` (the stance once the fixed footholds have landed) to rest with
    the walking frame on ``goal``; ``first_side``: the foot that must land first (None: either,
    the walk starts from rest). ``ValueError`` if no plan reaches it."""
    candidates = []
    for first in (first_side,) if first_side is not None else (Side.LEFT, Side.RIGHT):
        # the path starts from W as the support foot sees it (a foot at step width)
        origin = frame_of(feet[first.other], first.other, params.step_width)
        heading = math.atan2(goal[1] - origin[1], goal[0] - origin[0])
        far = math.hypot(goal[0] - origin[0], goal[1] - origin[1]) > STRAIGHT
        routes = [[goal]]
        if far:
            routes.append([(*origin[:2], heading), (*goal[:2], heading), goal])
        for route in routes:
            try:
                candidates.append(_route(origin, route, first, feet, first_side, params))
            except ValueError:
                continue
    if not candidates:
        raise ValueError(f"goal ({goal[0]:.3f}, {goal[1]:.3f}, {goal[2]:.3f}) is out of reach")
    return min(candidates, key=len)


def frame_of(foot: Pose2, side: Side, width: float) -> Pose2:
    """The walking frame in which ``side``'s foot stands at ``foot``."""
    x, y, yaw = foot
    half = 0.5 * width * side.sign
    return x + math.sin(yaw) * half, y - math.cos(yaw) * half, yaw


def _route(
    origin: Pose2, waypoints: list[Pose2], first: Side, feet: dict[Side, Pose2],
    first_side: Side | None, params: WalkParams,
) -> list[PlannedStep]:
    """Segments through ``waypoints``, then the closing step at the last one."""
    steps: list[PlannedStep] = []
    start = origin
    for waypoint in waypoints:
        side = steps[-1].side.other if steps else first
        steps += _fewest(start, waypoint, side, steps, feet, first_side, params)
        start = waypoint
    closing = steps[-1].side.other if steps else first
    steps.append(PlannedStep(closing, foot_at(waypoints[-1], closing, params.step_width)))
    check_plan(steps, feet, first_side, params)
    return steps
