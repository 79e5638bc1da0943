"""The stateful real-time pattern generator (paper section 3, Fig. 10 "Walk Generator").

Timeline: rest -> weight shift (double support) -> single support -> double support -> ...
-> capture step -> closing step -> weight shift -> rest. Every phase is a ``PlanarMotion``
(closed form, ``lipm``), so a 200 Hz sample is an evaluation, never an integration, and the
CoM position and velocity are continuous by construction (each phase starts from the end
state of the previous one).

When does a foothold get fixed? At the touch-down of foot n the CoM is known until the start of
the single support on foot n + 1: the double support runs at constant velocity (eq. 18) and the
single support on foot n is zero-input (eq. 16), neither depends on foot n + 1. So foot n + 1 is
chosen then (eq. 17 in its frame, section 3.3) with the newest command; the swing foot leaves
for it at the end of that double support (its detour around the support foot, if any, is
fitted in the touch-down tick too: one tick of a step plans, the lift-off tick only samples). A
command therefore changes the next foothold that is not yet fixed, at most one step period
after it arrives.

Stop (walk = false at a touch-down): the next foothold is the capture step, at the capture
point (from full speed a longer last step), then the other foot closes alongside, then the
final weight shift brings the CoM to rest (``start_stop``): at most three footholds land after
the request (the one already fixed, capture, closing). Only if the separation rule moved the
capture foothold does the ZMP move off that ankle, inside the sole, to make up for it.

Plans (``set_plan``): footholds given from outside take the place of the command's from the
next foothold that is not yet fixed; each lands exactly where planned, the ZMP standing in for
eq. 17's foothold inside the sole (``footstep_plan``); the last two are the capture and closing
steps, and the walk comes to rest between them. A command set afterwards drops the rest of the
plan.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from functools import partial
from typing import NamedTuple

import numpy as np

from lipm_common.sides import Side, Support
from lipm_common.step_command import STOP, StepCommand
from lipm_walk_gen.foot_placement import State, StepTiming, foothold, periodic_end_states
from lipm_walk_gen.footstep_plan import (
    PlannedStep,
    check_plan,
    plan_end_state,
    single_support_of,
    unwrapped,
    zmp_offset,
)
from lipm_walk_gen.lipm import PlanarMotion
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import FootPose, Footstep, PatternSample
from lipm_walk_gen.plane import ConstraintPlane
from lipm_walk_gen.rotation import wrap_angle, yaw_quaternion
from lipm_walk_gen.start_stop import (
    capture_foothold,
    capture_zmp_offset,
    rest_motion,
    start_motion,
)
from lipm_walk_gen.step_geometry import (
    clamp,
    commanded_step,
    first_swing_side,
    is_finite,
    keep_clear,
)
from lipm_walk_gen.swing import Pose2, SwingTrajectory

HISTORY = 64
"""How many placed footholds ``footsteps()`` keeps."""
TIMINGS_KEPT = 64
"""How many planned single-support times keep their StepTiming (C, S, maps) at hand."""
SHORTFALL = 0.02
"""[m] How far beyond the sole eq. 17's foothold may be before a planned step is counted in
``plan_shortfalls``."""


@dataclass(frozen=True, slots=True)
class _Step:
    """A fixed foothold, in the planar form the planner works with."""

    index: int
    side: Side
    pose: Pose2
    touchdown: float
    closing: bool = False
    """The closing step of a stop: the final weight shift follows its touch-down."""
    zmp_offset: tuple[float, float] = (0.0, 0.0)
    """ZMP offset from the ankle during the single support on this foot (capture step, plans)."""
    from_plan: bool = False
    """Given by a plan (``set_plan``), not chosen by the generator."""
    single_support: float | None = None
    """T_s of the swing that lands it, when not the walk's (a plan's step period)."""


class _Phase(NamedTuple):
    motion: PlanarMotion
    support: Support
    swing: SwingTrajectory | None = None
    swing_left: bool = False
    """The swing foot is the left one (single support on the right)."""


_new = tuple.__new__
"""A NamedTuple from the tuple of its fields, without its Python-level ``__new__``."""
_SINGLE_SUPPORT = (Support.DOUBLE, Support.LEFT, Support.RIGHT)
"""``Support.of(side)``, indexed by the side (an enum's call costs a microsecond)."""


class WalkGenerator:
    """Realtime 3D-LIPM walking pattern (see the module docstring for the timeline)."""

    def __init__(self, params: WalkParams, stance: dict[Side, Pose2] | None = None) -> None:
        """At rest at t = 0, the CoM midway between the feet: side by side at step_width about
        the origin, or on the soles of ``stance`` (where a robot stands: a restarted pattern
        carries on from there), the body along their mean heading."""
        self.params = params
        self.timing = StepTiming(
            params.single_support_time, params.double_support_time, params.time_constant
        )
        self.plane = ConstraintPlane(params.plane_slope_x, params.plane_slope_y, params.com_height)
        self.rejected_commands = 0
        self.clamped_commands = 0
        self._command = STOP
        self._desired: tuple[StepCommand, dict[Side, State]] | None = None
        half = 0.5 * params.step_width
        left, right = (0.0, half, 0.0), (0.0, -half, 0.0)
        if stance is not None:  # headings within half a turn of each other, as the feet stand
            left, (x, y, yaw) = stance[Side.LEFT], stance[Side.RIGHT]
            right = (x, y, left[2] + wrap_angle(yaw - left[2]))
        self._feet: dict[Side, Pose2] = {Side.LEFT: left, Side.RIGHT: right}
        self._left_pose, self._right_pose = self._foot_pose(left), self._foot_pose(right)
        # The last arrays of the samples, reused while their numbers do not change.
        self._velocity: tuple[float, float, np.ndarray] = (math.nan, math.nan, np.zeros(3))
        self._acceleration: tuple[float, float, np.ndarray] = self._velocity
        self._zmp: tuple[float, float, np.ndarray] = self._velocity
        self._body: tuple[float, np.ndarray] = (math.nan, np.zeros(4))
        self._swing_sole: tuple[float, np.ndarray] = self._body
        self._placed: deque[_Step] = deque(maxlen=HISTORY)
        self._landed = 0
        self._planned: list[_Step] = []
        self._plan: deque[PlannedStep] = deque()  # given, not yet fixed
        self._following = False  # a plan owns the walk until it comes to rest
        self.plan_version = 0
        """Counts the plans taken (a new plan changes ``footsteps()``)."""
        self._timings: dict[float, StepTiming] = {}
        self.plan_shortfalls = 0
        """Planned footholds whose sole could not hold the ZMP where eq. 17 wanted it (by more
        than ``SHORTFALL``): the plan asks more than the CoM can follow."""
        self._next_footstep: Footstep | None = None
        self._queue: deque[_Phase] = deque()
        self._yaw_knots: deque[tuple[float, float]] = deque([(0.0, 0.5 * (left[2] + right[2]))])
        self._t = 0.0
        self._phase = self._rest_phase(0.0)

    # ----------------------------------------------------------------- public API
    @property
    def is_at_rest(self) -> bool:
        """Standing still in double support, CoM at rest midway between the feet."""
        return self._phase.motion.duration == math.inf

    @property
    def is_walking(self) -> bool:
        """True from the start of the first weight shift until the CoM is back at rest."""
        return not self.is_at_rest

    @property
    def command(self) -> StepCommand:
        """The command in force (clamped)."""
        return self._command

    def set_command(self, command: StepCommand) -> bool:
        """Take a new command for the footholds not yet fixed; False (and counted) if not finite.

        Strides and turn are clamped to max_stride_x, max_stride_y, max_turn (counted in
        ``clamped_commands``); the periodic gait the footholds aim at (eq. 17 targets) is
        computed here, once per command. At rest, walk = true starts the weight shift at the
        time of the last sample, where the pattern is still at rest, so nothing jumps.
        """
        if not is_finite(command):
            self.rejected_commands += 1
            return False
        self._drop_plan()
        clamped = clamp(command, self.params)
        if (clamped.stride_x, clamped.stride_y, clamped.turn) != (
            command.stride_x, command.stride_y, command.turn
        ):
            self.clamped_commands += 1
        self._command = clamped
        if clamped.walk:
            self._desired_states()  # per command, now rather than in the touch-down tick
            if self.is_at_rest:
                self._start(self._t)
        return True

    @property
    def footsteps_landed(self) -> int:
        """Footholds landed since the start (the ``step_index`` of the samples)."""
        return self._landed

    @property
    def feet(self) -> dict[Side, Pose2]:
        """Where each foot stands now (a swinging foot: where it left)."""
        return dict(self._feet)

    @property
    def following_plan(self) -> bool:
        """A plan owns the walk: from ``set_plan`` until the walk is at rest on its last two
        footholds (or a command took over)."""
        return self._following

    @property
    def plan_remaining(self) -> int:
        """Footholds of the plan still to land (those fixed and those not yet fixed)."""
        if not self._following:
            return 0
        return len(self._plan) + sum(step.from_plan for step in self._planned)

    def stance_after_fixed(self) -> tuple[dict[Side, Pose2], Side | None]:
        """Where the feet stand once the footholds already fixed have landed, and the foot that
        must land next (None: the walk will be at rest first, either foot may start)."""
        feet = dict(self._feet)
        for step in self._planned:
            feet[step.side] = step.pose
        last = self._planned[-1] if self._planned else None
        return feet, None if last is None or last.closing else last.side.other

    def set_plan(self, steps: list[PlannedStep]) -> None:
        """Walk ``steps`` from the next foothold not yet fixed and come to rest on the last two;
        an empty plan stops as walk = false does. ``PlanError`` (the walk unchanged) if a
        foothold cannot be walked (``footstep_plan.check_plan``).
        """
        if not steps:
            self.set_command(STOP)
            return
        feet, first_side = self.stance_after_fixed()
        check_plan(steps, feet, first_side, self.params)
        self._command = STOP
        self._plan = deque(unwrapped(steps, feet))
        self._following = True
        self.plan_version += 1
        if self.is_at_rest:
            self._start(self._t)

    def _drop_plan(self) -> None:
        if self._following:
            self._plan.clear()
            self._following = False
            self.plan_version += 1

    def restarted_with(self, params: WalkParams, t: float) -> WalkGenerator:
        """A generator with new ``params``, at rest where this one stands, its clock at t.

        Only at rest (timing and geometry change between walks, never during one); the step
        count, history and counters carry over.
        """
        if not self.is_at_rest:
            raise RuntimeError("restarted_with needs the generator at rest")
        gen = WalkGenerator(params)
        gen.rejected_commands, gen.clamped_commands = self.rejected_commands, self.clamped_commands
        gen.plan_shortfalls = self.plan_shortfalls
        gen._feet = dict(self._feet)
        gen._left_pose = gen._foot_pose(gen._feet[Side.LEFT])
        gen._right_pose = gen._foot_pose(gen._feet[Side.RIGHT])
        gen._placed = deque(self._placed, maxlen=HISTORY)
        gen._landed = self._landed
        gen._t = max(t, self._t)
        gen._yaw_knots = deque([(gen._t, self._base_yaw(self._t))])
        gen._phase = gen._rest_phase(gen._t)
        return gen

    def footsteps(self) -> tuple[list[Footstep], list[Footstep]]:
        """(placed footholds oldest first, at most ``HISTORY``; planned ones, next first)."""
        planned = [self._footstep(s) for s in self._planned]
        index = self._landed + len(self._planned)
        at = self._planned[-1].touchdown if self._planned else self._t
        for k, step in enumerate(self._plan):  # landing times as the plan goes on
            at += self.params.double_support_time + single_support_of(step, self.params)
            planned.append(Footstep(index + k, step.side, self._foot_pose(step.pose), at))
        return [self._footstep(s) for s in self._placed], planned

    def sample(self, t: float) -> PatternSample:
        """The pattern at pattern time t (monotonic non-decreasing; ticks may be skipped).

        The 200 Hz tick: the phase's closed form (``PlanarMotion.state``), the plane's lift
        (``ConstraintPlane``) and the swing foot (``SwingTrajectory.pose``) with their
        arithmetic written out, arrays reused while their numbers repeat. Exact replacement of
        the composition of those definitions, proven by test_sample_is_its_definition.
        """
        if t < self._t:
            t = self._t
        self._t = t
        motion = self._phase.motion
        while t >= motion.end:
            self._next_phase()
            motion = self._phase.motion
        phase = self._phase
        tau = t - motion.t0
        x, vx, ax, px, y, vy, ay, py = motion.state(tau)
        plane = self.plane
        kx, ky = plane.k_x, plane.k_y
        com = np.array((x, y, kx * x + ky * y + plane.z_c))
        cached = self._velocity
        if vx != cached[0] or vy != cached[1]:
            cached = self._velocity = (vx, vy, np.array((vx, vy, kx * vx + ky * vy)))
        velocity = cached[2]
        cached = self._acceleration
        if ax != cached[0] or ay != cached[1]:
            cached = self._acceleration = (ax, ay, np.array((ax, ay, kx * ax + ky * ay)))
        acceleration = cached[2]
        cached = self._zmp
        if px != cached[0] or py != cached[1]:
            cached = self._zmp = (px, py, np.array((px, py, kx * px + ky * py)))
        zmp = cached[2]
        left, right = self._left_pose, self._right_pose
        swing = phase.swing
        if swing is not None:
            sx, sy, yaw, lift = swing.pose(t)
            sole = self._swing_sole
            if yaw != sole[0]:
                sole = self._swing_sole = (yaw, np.array(plane.sole_quaternion(yaw)))
            foot = _new(FootPose, (np.array((sx, sy, kx * sx + ky * sy + lift)), sole[1]))
            if phase.swing_left:
                left = foot
            else:
                right = foot
        yaw = self._base_yaw(t)
        body = self._body
        if yaw != body[0]:
            body = self._body = (yaw, np.array(yaw_quaternion(yaw)))
        duration = motion.duration
        if duration == math.inf:  # at rest
            progress = 0.0
        else:
            progress = tau / duration
            if progress > 1.0:
                progress = 1.0
        footstep = self._next_footstep
        if footstep is None:
            footstep = self._idle_footstep(t)
        return _new(PatternSample, (
            t, self._landed, phase.support, progress, com, velocity, acceleration, zmp, left,
            right, body[1], footstep,
        ))

    # ----------------------------------------------------------------- planning
    def _rest_phase(self, t0: float) -> _Phase:
        (lx, ly, _), (rx, ry, _) = self._feet[Side.LEFT], self._feet[Side.RIGHT]
        mid = (0.5 * (lx + rx), 0.5 * (ly + ry))
        motion = PlanarMotion.from_state(
            t0, math.inf, (mid[0],), (mid[1],), mid, (0.0, 0.0), self.timing.t_c
        )
        return _Phase(motion, Support.DOUBLE)

    def _desired_states(self) -> dict[Side, State]:
        """End-of-single-support state of the periodic gait, per side, for the command."""
        command = self._command
        if self._desired is None or self._desired[0] != command:
            left = commanded_step(command, Side.LEFT, self.params)
            right = commanded_step(command, Side.RIGHT, self.params)
            s_left, s_right = periodic_end_states(left, right, self.timing)
            self._desired = (command, {Side.LEFT: s_left, Side.RIGHT: s_right})
        return self._desired[1]

    def _start(self, t0: float) -> None:
        """Plan the weight shift and the first single support from rest (walk = true, or a
        plan)."""
        timing = self._next_swing_timing()
        if self._plan:
            first = self._plan[0]
            support_side = first.side.other
            support = self._feet[support_side]
            desired = plan_end_state(self._feet[first.side], support, first.pose, timing)
        else:
            support_side = first_swing_side(self._command).other
            support = self._feet[support_side]
            desired = self._desired_states()[support_side]
        rest = self._phase.motion
        mid = (rest.x.zmp[0], rest.y.zmp[0])
        shift = start_motion(
            t0, mid, support[2], support[:2], (desired[2], desired[3]), timing, self.params
        )
        mid_single = t0 + shift.duration + 0.5 * timing.single_support
        self._yaw_knots = deque([(t0, self._base_yaw(t0)), (mid_single, support[2])])
        self._queue.append(_Phase(shift, Support.DOUBLE))
        com, vel = shift.end_state()
        self._plan_single_support(t0 + shift.duration, com, vel, support_side, (0.0, 0.0))
        self._phase = self._queue.popleft()

    def _plan_single_support(
        self,
        t0: float,
        com: tuple[float, float],
        vel: tuple[float, float],
        support_side: Side,
        zmp_offset: tuple[float, float],
    ) -> None:
        """Queue the single support on ``support_side``; fix its target foothold if needed."""
        timing, params = self._next_swing_timing(), self.params
        support = self._feet[support_side]
        swing_side = support_side.other
        zmp = (support[0] + zmp_offset[0], support[1] + zmp_offset[1])
        motion = PlanarMotion.from_state(
            t0, timing.single_support, (zmp[0],), (zmp[1],), com, vel, timing.t_c
        )
        if not self._planned:
            self._fix_next(motion, support, swing_side, t0 + timing.single_support)
        target = self._planned[0]
        swing = SwingTrajectory(
            t0, timing.single_support, self._feet[swing_side], target.pose, support,
            swing_side.sign, params.swing_height,
            (params.foot_length, params.foot_width, params.min_foot_separation),
        )
        swing.fit()  # here, not in the lift-off tick: one tick per step plans
        self._queue.append(_Phase(motion, _SINGLE_SUPPORT[support_side], swing,
                                  swing_side is Side.LEFT))
        self._next_footstep = self._footstep(target)

    def _next_swing_timing(self) -> StepTiming:
        """The timing whose T_s is the next single support's: that of the swing to the next
        foothold, fixed or (a plan's) to be fixed."""
        if self._planned:
            return self._timing_of(self._planned[0].single_support)
        if self._plan:
            return self._timing_of(single_support_of(self._plan[0], self.params))
        return self.timing

    def _timing_of(self, single_support: float | None) -> StepTiming:
        """The walk's timing with T_s = ``single_support`` (None: the walk's own)."""
        if single_support is None or single_support == self.timing.single_support:
            return self.timing
        if single_support not in self._timings:
            if len(self._timings) >= TIMINGS_KEPT:  # plans of ever new periods: start over
                self._timings.clear()
            self._timings[single_support] = StepTiming(
                single_support, self.timing.double_support, self.timing.t_c)
        return self._timings[single_support]

    def _fix_next(self, motion: PlanarMotion, support: Pose2, side: Side, touchdown: float) -> None:
        """Fix the foothold that lands at ``touchdown`` or, on a stop, capture + closing."""
        params, timing = self.params, self.timing
        end_com, vel = motion.end_state()
        com = (end_com[0] + vel[0] * timing.double_support,
               end_com[1] + vel[1] * timing.double_support)
        index = self._landed + len(self._planned)
        if self._plan:
            self._fix_planned(com, vel, support, index, touchdown)
            return
        mid_support = timing.double_support + 0.5 * timing.single_support
        if self._command.walk:
            yaw = support[2] + self._command.turn
            desired = self._desired_states()[side]
            xy = foothold(com, vel, yaw, desired, timing, params.weight_position,
                          params.weight_velocity)
            pose = keep_clear(support, (xy[0], xy[1], yaw), side, params)
            self._planned.append(_Step(index, side, pose, touchdown))
            self._yaw_knots.append((touchdown + mid_support, yaw))
            return
        yaw = support[2]
        closing = side.other
        sign = closing.sign
        xy = capture_foothold(com, vel, yaw, sign, timing, params.step_width)
        capture = keep_clear(support, (xy[0], xy[1], yaw), side, params)
        width = params.step_width * sign
        final = (capture[0] - math.sin(yaw) * width, capture[1] + math.cos(yaw) * width, yaw)
        mid = _midpoint(capture, final)
        offset, _ = capture_zmp_offset(com, vel, capture, mid, timing, params)
        self._planned.append(_Step(index, side, capture, touchdown, zmp_offset=offset))
        self._yaw_knots.append((touchdown + mid_support, yaw))
        self._planned.append(
            _Step(index + 1, closing, final, touchdown + params.step_period, closing=True)
        )

    def _fix_planned(
        self, com: tuple[float, float], vel: tuple[float, float], support: Pose2, index: int,
        touchdown: float,
    ) -> None:
        """Fix the plan's next foothold where it is planned, its ZMP where eq. 17 would put the
        ankle; with two left, the capture and the closing step (see ``footstep_plan``).

        The single support that starts on the new foothold is the next step's swing: its T_s
        (``after``) is the one eq. 17 and the capture use."""
        params = self.params
        step = self._plan.popleft()
        fixed = partial(_Step, side=step.side, pose=step.pose, touchdown=touchdown,
                        from_plan=True, single_support=single_support_of(step, params))
        if not self._plan:  # a last foothold alone closes beside the support foot
            self._close(fixed(index, closing=True), support)
            return
        after = self._timing_of(single_support_of(self._plan[0], params))
        mid_support = after.double_support + 0.5 * after.single_support
        self._yaw_knots.append((touchdown + mid_support, step.pose[2]))
        if len(self._plan) == 1:
            last = self._plan.popleft()
            mid = _midpoint(step.pose, last.pose)
            offset, shortfall = capture_zmp_offset(com, vel, step.pose, mid, after, params)
            self._count_shortfall(shortfall)
            self._planned.append(fixed(index, zmp_offset=offset))
            landing = touchdown + after.double_support + after.single_support
            self._close(_Step(index + 1, last.side, last.pose, landing, closing=True,
                              from_plan=True, single_support=after.single_support), step.pose)
            return
        own = self._timing_of(single_support_of(step, params))
        desired = plan_end_state(support, step.pose, self._plan[0].pose, after, own)
        xy = foothold(com, vel, step.pose[2], desired, after, params.weight_position,
                      params.weight_velocity)
        offset, shortfall = zmp_offset(xy, step.pose, params)
        self._count_shortfall(shortfall)
        self._planned.append(fixed(index, zmp_offset=offset))

    def _close(self, step: _Step, other: Pose2) -> None:
        """Fix a plan's closing step; the body turns to the mean heading of the two feet."""
        self._planned.append(step)
        mean = other[2] + 0.5 * wrap_angle(step.pose[2] - other[2])
        mid_support = self.timing.double_support + 0.5 * self.timing.single_support
        self._yaw_knots.append((step.touchdown + mid_support, mean))

    def _count_shortfall(self, shortfall: float) -> None:
        if shortfall > SHORTFALL:
            self.plan_shortfalls += 1

    def _next_phase(self) -> None:
        """Leave the current phase; on a touch-down, land the foot and plan what follows."""
        ending = self._phase
        if ending.swing is not None:
            self._land(ending)
        if self._queue:
            self._phase = self._queue.popleft()
            return
        end_t = ending.motion.t0 + ending.motion.duration
        self._phase = self._rest_phase(end_t)
        self._next_footstep = None
        if self._plan or self._command.walk:
            self._start(end_t)
        else:
            self._following = False

    def _land(self, ending: _Phase) -> None:
        """Touch-down: record the foothold, queue the double support and what follows it."""
        step = self._planned.pop(0)
        announced = self._next_footstep  # this step, announced when its swing was planned
        assert announced is not None and announced.index == step.index
        self._feet[step.side] = step.pose
        if step.side is Side.LEFT:
            self._left_pose = announced.pose
        else:
            self._right_pose = announced.pose
        self._placed.append(step)
        self._landed += 1
        t0 = step.touchdown
        com, vel = ending.motion.end_state()
        if step.closing:
            mid = _midpoint(step.pose, self._feet[step.side.other])
            motion, excess = rest_motion(t0, com, vel, mid, step.pose[2], self.timing, self.params)
            if step.from_plan:
                self._count_shortfall(excess)
            self._queue.append(_Phase(motion, Support.DOUBLE))
            self._next_footstep = None
            return
        t_dbl = self.timing.double_support
        ds = PlanarMotion.from_state(
            t0, t_dbl, (com[0], vel[0]), (com[1], vel[1]), com, vel, self.timing.t_c
        )
        self._queue.append(_Phase(ds, Support.DOUBLE))
        start = (com[0] + vel[0] * t_dbl, com[1] + vel[1] * t_dbl)
        self._plan_single_support(t0 + t_dbl, start, vel, step.side, step.zmp_offset)

    # ----------------------------------------------------------------- outputs
    def _base_yaw(self, t: float) -> float:
        """Body yaw: the support foot's heading mid single support, blended in between (4.3).

        A knot (mid single support, yaw) is added when a foothold is fixed, i.e. more than half
        a step before the blend towards it begins, so the blend never starts late.
        """
        knots = self._yaw_knots
        while len(knots) > 1 and knots[1][0] <= t:
            knots.popleft()
        if len(knots) == 1 or t <= knots[0][0]:
            return knots[0][1]
        (t0, a), (t1, b) = knots[0], knots[1]
        u = (t - t0) / (t1 - t0)
        return a + (b - a) * u * u * u * (10.0 + u * (-15.0 + 6.0 * u))

    def _foot_pose(self, pose: Pose2, lift: float = 0.0) -> FootPose:
        x, y, yaw = pose
        position = np.array((x, y, self.plane.ground(x, y) + lift))
        return FootPose(position, np.array(self.plane.sole_quaternion(yaw)))

    def _swing_pose(self, swing: SwingTrajectory, t: float) -> FootPose:
        x, y, yaw, lift = swing.pose(t)
        return self._foot_pose((x, y, yaw), lift)

    def _footstep(self, step: _Step) -> Footstep:
        return Footstep(step.index, step.side, self._foot_pose(step.pose), step.touchdown)

    def _idle_footstep(self, t: float) -> Footstep:
        """At rest (or settling) no step is planned: the left foot where it stands, now."""
        return Footstep(self._landed, Side.LEFT, self._left_pose, t)


def _midpoint(a: Pose2, b: Pose2) -> tuple[float, float]:
    return 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])
