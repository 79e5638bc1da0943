"""Footstep plans and walk-to goals in the generator core: footholds landed exactly, every
physical check at every sample, bad plans refused at their first bad foothold, and the
priority between a plan and velocity commands."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lipm_analysis.recording import WalkRecording
from lipm_analysis.walk_checks import violations
from lipm_common.sides import Side
from lipm_common.step_command import STOP, StepCommand
from lipm_walk_gen import scenarios
from lipm_walk_gen.footstep_plan import PlanError, PlannedStep, check_plan
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import Footstep
from lipm_walk_gen.rotation import heading, wrap_angle
from lipm_walk_gen.sources import CommandFilter
from lipm_walk_gen.walk_to import (
    compose,
    foot_at,
    frame_of,
    plan_to,
    pose_error,
    walking_frame,
)

pytestmark = pytest.mark.unit

TALOS = WalkParams.defaults()
PLAN = list(scenarios.TWELVE_FOOTHOLD_PLAN)


def _pose(f: Footstep) -> tuple[float, float, float]:
    return float(f.pose.position[0]), float(f.pose.position[1]), float(heading(f.pose.quaternion))


def _landing_errors(placed: list[Footstep], plan: list[PlannedStep]) -> tuple[float, float]:
    """Largest position and heading error of ``placed`` (the last len(plan)) against ``plan``."""
    placed = placed[-len(plan):]
    assert [f.side for f in placed] == [s.side for s in plan]
    position = max(math.dist(_pose(f)[:2], s.pose[:2]) for f, s in zip(placed, plan, strict=True))
    yaw = max(abs(_pose(f)[2] - s.pose[2]) for f, s in zip(placed, plan, strict=True))
    return position, yaw


def _walk_until_rest(gen: WalkGenerator, t: float, limit: float = 60.0) -> list:
    samples = []
    while not gen.is_at_rest and t < limit:
        samples.append(gen.sample(t))
        t += 1.0 / TALOS.rate
    return samples


def test_a_twelve_foothold_plan_lands_exactly_with_every_check_holding() -> None:
    gen = WalkGenerator(TALOS)
    samples = scenarios.run_plan(gen, PLAN)
    assert gen.is_at_rest and not gen.following_plan and gen.plan_shortfalls == 0
    placed, planned = gen.footsteps()
    assert len(placed) == 12 and planned == []
    position, yaw = _landing_errors(placed, PLAN)
    assert position < 1e-9 and yaw < 1e-9
    rec = WalkRecording.from_samples(samples)
    assert violations(rec, TALOS) == []
    # the plan turns and sidesteps: the walk does
    assert np.ptp(rec.left_yaw) > 0.5 and np.ptp(rec.com[:, 1]) > 0.4
    # at rest midway between the last two footholds
    final = samples[-1].com[:2]
    assert np.allclose(final, np.mean([PLAN[-1].pose[:2], PLAN[-2].pose[:2]], axis=0), atol=1e-6)


def test_the_zmp_stands_in_for_eq17_inside_the_planned_sole() -> None:
    """A plan whose first stride is long: eq. 17 wants the ankle elsewhere, the ZMP moves off
    the planned ankle (inside the sole) instead of the foot."""
    steps = plan_to((1.0, 0.0, 0.0), WalkGenerator(TALOS).feet, None, TALOS)
    gen = WalkGenerator(TALOS)
    rec = WalkRecording.from_samples(scenarios.run_plan(gen, steps))
    assert violations(rec, TALOS) == []
    single = rec.support != 0
    foot = np.where((rec.support == 1)[:, None], rec.left[:, :2], rec.right[:, :2])
    offsets = np.linalg.norm(rec.zmp[single, :2] - foot[single], axis=1)
    assert offsets.max() > 1e-3  # the ZMP did leave the ankle
    assert _landing_errors(gen.footsteps()[0], steps)[0] < 1e-9


def _refused(steps: list[PlannedStep], first_side: Side | None = None) -> PlanError:
    with pytest.raises(PlanError) as info:
        check_plan(steps, WalkGenerator(TALOS).feet, first_side, TALOS)
    return info.value


def _moved(index: int, dx: float = 0.0, dy: float = 0.0, dyaw: float = 0.0) -> list[PlannedStep]:
    steps = list(PLAN)
    side, (x, y, yaw) = steps[index].side, steps[index].pose
    steps[index] = PlannedStep(side, (x + dx, y + dy, yaw + dyaw))
    return steps


@pytest.mark.parametrize(("steps", "index", "words"), [
    (_moved(5, dx=0.3), 5, "beyond max_stride_x"),
    (_moved(3, dyaw=0.6), 3, "beyond max_turn"),
    (_moved(6, dy=-0.5), 6, "cross"),
    (_moved(7, dy=0.08), 7, "closer than min_foot_separation"),
    (_moved(4, dy=0.25), 4, "twice max_stride_y"),
    (_moved(2, dx=math.nan), 2, "not finite"),
    (PLAN[:3] + PLAN[4:], 3, "the right foot lands next"),
])
def test_a_bad_foothold_refuses_the_plan_at_its_index(steps, index: int, words: str) -> None:
    check_plan(PLAN, WalkGenerator(TALOS).feet, None, TALOS)  # the plan itself is good
    err = _refused(steps)
    assert err.index == index and words in err.reason, str(err)


def test_the_walk_in_progress_alternates_the_first_foothold_of_a_new_plan() -> None:
    err = _refused(PLAN, first_side=Side.RIGHT)
    assert err.index == 0 and "the right foot lands next" in err.reason


def test_a_refused_plan_leaves_the_walk_unchanged() -> None:
    gen, reference = WalkGenerator(TALOS), WalkGenerator(TALOS)
    for g in (gen, reference):
        g.set_plan(PLAN)
    ours, theirs, refused = [], [], 0
    for k in range(int(30.0 * TALOS.rate)):
        if k == 400:  # 2 s in, mid-walk
            feet, first = gen.stance_after_fixed()
            bad = plan_to((2.0, 0.0, 0.0), feet, first, TALOS)
            bad[3] = PlannedStep(bad[3].side, (9.0, 9.0, 0.0))
            with pytest.raises(PlanError) as info:
                gen.set_plan(bad)
            refused = info.value.index
        ours.append(gen.sample(k / TALOS.rate).com)
        theirs.append(reference.sample(k / TALOS.rate).com)
    assert refused == 3 and reference.is_at_rest
    assert np.array_equal(ours, theirs) and gen.is_at_rest


def test_a_plan_takes_over_a_walking_command_at_the_next_unfixed_foothold() -> None:
    gen = WalkGenerator(TALOS)
    gen.set_command(StepCommand(True, 0.2, 0.0, 0.1))
    samples = [gen.sample(k / TALOS.rate) for k in range(int(3.0 * TALOS.rate))]
    fixed = [(f.index, f.side, _pose(f)) for f in gen.footsteps()[1]]
    feet, first = gen.stance_after_fixed()
    assert first is not None and fixed[-1][1] is first.other
    goal = compose(walking_frame(feet), (1.2, 0.1, 0.3))  # on along the way it walks
    steps = plan_to(goal, feet, first, TALOS)
    gen.set_plan(steps)
    now = [(f.index, f.side, _pose(f)) for f in gen.footsteps()[1]]
    assert now[: len(fixed)] == fixed  # what was fixed stays
    samples += _walk_until_rest(gen, samples[-1].t + 1.0 / TALOS.rate)
    assert _landing_errors(gen.footsteps()[0], steps) < (1e-9, 1e-9)
    assert violations(WalkRecording.from_samples(samples), TALOS) == []
    distance, yaw = pose_error(walking_frame(gen.feet), goal)
    assert distance < 1e-9 and abs(yaw) < 1e-9 and gen.plan_shortfalls == 0


@pytest.mark.parametrize("stop", ["empty plan", "command"])
def test_an_empty_plan_or_a_command_stops_within_the_stop_of_today(stop: str) -> None:
    gen = WalkGenerator(TALOS)
    steps = plan_to((3.0, 0.0, 0.0), gen.feet, None, TALOS)
    gen.set_plan(steps)
    samples = [gen.sample(k / TALOS.rate) for k in range(int(3.0 * TALOS.rate))]
    landed = gen.footsteps_landed
    if stop == "empty plan":
        gen.set_plan([])
    else:
        gen.set_command(STOP)
    assert not gen.following_plan
    samples += _walk_until_rest(gen, samples[-1].t + 1.0 / TALOS.rate)
    assert gen.is_at_rest and gen.footsteps_landed - landed <= 3 < len(steps) - landed
    assert violations(WalkRecording.from_samples(samples), TALOS) == []


def test_a_new_plan_replaces_the_rest_of_the_old_one() -> None:
    gen = WalkGenerator(TALOS)
    gen.set_plan(plan_to((3.0, 0.0, 0.0), gen.feet, None, TALOS))
    samples = [gen.sample(k / TALOS.rate) for k in range(int(3.0 * TALOS.rate))]
    feet, first = gen.stance_after_fixed()
    steps = plan_to(compose(walking_frame(feet), (0.8, -0.1, -0.3)), feet, first, TALOS)
    gen.set_plan(steps)
    samples += _walk_until_rest(gen, samples[-1].t + 1.0 / TALOS.rate)
    assert _landing_errors(gen.footsteps()[0], steps) < (1e-9, 1e-9)
    assert violations(WalkRecording.from_samples(samples), TALOS) == []


@pytest.mark.parametrize(("goal", "most"), [
    ((1.0, 0.0, 0.0), 5),  # four strides of 0.25 m and the closing step
    ((0.0, 0.5, 0.0), 8),  # sidestepping, 0.16 m for the outward foot
    ((-1.0, 0.0, math.pi), 21),  # behind, turned: turn, walk, no last turn
])
def test_walk_to_reaches_the_goals_of_the_action(goal, most: int) -> None:
    gen = WalkGenerator(TALOS)
    steps = plan_to(goal, gen.feet, None, TALOS)
    assert len(steps) <= most
    samples = scenarios.run_plan(gen, steps)
    assert violations(WalkRecording.from_samples(samples), TALOS) == []
    distance, yaw = pose_error(walking_frame(gen.feet), goal)
    assert distance < 1e-9 and abs(yaw) < 1e-9 and gen.plan_shortfalls == 0


@settings(max_examples=25, deadline=None)
@given(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0), st.floats(-math.pi, math.pi),
       st.sampled_from([None, Side.LEFT, Side.RIGHT]))
def test_every_goal_plan_is_one_the_walk_accepts_and_ends_on_the_goal(x, y, yaw, first) -> None:
    feet = WalkGenerator(TALOS).feet
    steps = plan_to((x, y, yaw), feet, first, TALOS)
    check_plan(steps, feet, first, TALOS)
    end = dict(feet)
    for step in steps:
        end[step.side] = step.pose
    distance, error = pose_error(walking_frame(end), (x, y, yaw))
    assert distance < 1e-6 and abs(error) < 1e-6  # walk_to.STRAIGHT: a goal that near is there


def test_only_a_new_command_takes_the_walk_from_a_plan() -> None:
    commands = CommandFilter()
    idle, walking = STOP, StepCommand(True, 0.1)
    assert commands.admits(walking)  # nothing took the walk: every command counts
    assert commands.admits(walking)
    commands.hold()  # a plan took it
    assert not commands.admits(walking)  # a gamepad holding walk
    assert commands.admits(StepCommand(True, math.nan))  # for the generator to refuse...
    assert not commands.admits(walking)  # ...not remembered: walking is still not new
    assert commands.admits(idle)  # stop pressed after walking
    assert commands.admits(idle)  # released: every command counts again
    commands.hold()
    assert not commands.admits(idle)  # idle, repeating itself
    assert commands.admits(StepCommand(True, 0.2))  # walk pressed, a stick moved


def test_a_plan_that_turns_a_moving_com_too_sharply_is_counted() -> None:
    """Footholds are the planner's to choose; where the ZMP cannot make up for them inside the
    sole, the generator says so (the node warns on /diagnostics)."""
    gen = WalkGenerator(TALOS)
    gen.set_command(StepCommand(True, 0.25))
    for k in range(int(3.0 * TALOS.rate)):
        gen.sample(k / TALOS.rate)
    feet, first = gen.stance_after_fixed()
    gen.set_plan(plan_to(compose(walking_frame(feet), (0.0, 0.6, 0.0)), feet, first, TALOS))
    _walk_until_rest(gen, 3.0)
    assert gen.plan_shortfalls > 0


@pytest.mark.parametrize("count", [1, 2])
def test_a_plan_too_short_to_stop_a_fast_walk_on_is_counted(count: int) -> None:
    """Mid-walk at full stride, a plan that stops at once (the next foot beside the support
    foot) or one step later: the CoM cannot stop there, and the generator says so."""
    gen = WalkGenerator(TALOS)
    gen.set_command(StepCommand(True, 0.25))
    for k in range(int(3.0 * TALOS.rate)):
        gen.sample(k / TALOS.rate)
    feet, first = gen.stance_after_fixed()
    assert first is not None
    width = TALOS.step_width
    here = frame_of(feet[first.other], first.other, width)
    ahead = compose(here, (0.1, 0.0, 0.0))
    plans = {1: [PlannedStep(first, foot_at(here, first, width))],
             2: [PlannedStep(first, foot_at(ahead, first, width)),
                 PlannedStep(first.other, foot_at(ahead, first.other, width))]}
    gen.set_plan(plans[count])
    _walk_until_rest(gen, 3.0)
    assert gen.plan_shortfalls > 0


@settings(max_examples=12, deadline=None)
@given(st.floats(-math.pi, math.pi), st.floats(-1.5, 1.5), st.floats(-1.5, 1.5),
       st.floats(-math.pi, math.pi), st.integers(-1, 1))
def test_goals_across_pi_turn_the_body_the_short_way(start, x, y, yaw, turns) -> None:
    """Headings of the walk count on past +-pi, a plan's come wrapped (from a message's
    quaternions): the body turns by the plan's heading change, smoothly."""
    base = start + 2.0 * math.pi * turns
    stance = {side: foot_at((0.0, 0.0, base), side, TALOS.step_width) for side in Side}
    gen = WalkGenerator(TALOS, stance)
    goal = compose((0.0, 0.0, base), (x, y, yaw))
    steps = [PlannedStep(s.side, (*s.pose[:2], wrap_angle(s.pose[2])))
             for s in plan_to(goal, gen.feet, None, TALOS)]
    samples = scenarios.run_plan(gen, steps)
    body = np.unwrap([heading(s.base_orientation) for s in samples])
    turned = body[-1] - body[0]
    assert abs(wrap_angle(turned - yaw)) < 1e-6 and abs(turned) < math.pi + 1e-6  # the short way
    assert np.abs(np.diff(body)).max() < 0.01  # [rad] per 5 ms sample
    assert violations(WalkRecording.from_samples(samples), TALOS) == []


def test_each_planned_step_takes_its_own_period() -> None:
    periods = [0.8, 0.6, 1.0, 0.7, 1.2, 0.6, 0.9, 0.8, 0.6, 1.0, 0.7, 0.8]
    steps = [step._replace(period=period) for step, period in zip(PLAN, periods, strict=True)]
    gen = WalkGenerator(TALOS)
    samples = scenarios.run_plan(gen, steps)
    placed = gen.footsteps()[0]
    assert _landing_errors(placed, steps) < (1e-9, 1e-9)
    touchdowns = np.array([f.touchdown for f in placed])
    assert np.allclose(np.diff(touchdowns), periods[1:], atol=1e-9)
    assert violations(WalkRecording.from_samples(samples), TALOS) == []
    # the swing of each step takes its period less the double support
    rec = WalkRecording.from_samples(samples)
    single = rec.support != 0
    starts = np.flatnonzero(single[1:] & ~single[:-1]) + 1
    ends = np.flatnonzero(~single[1:] & single[:-1]) + 1
    swings = (ends - starts[: len(ends)]) / TALOS.rate
    assert np.allclose(swings, np.array(periods[: len(swings)]) - TALOS.double_support_time,
                       atol=1.5 / TALOS.rate)


@pytest.mark.parametrize("period", [0.3, 2.5, math.nan])
def test_a_step_period_the_walk_cannot_take_refuses_the_plan(period: float) -> None:
    steps = list(PLAN)
    steps[4] = steps[4]._replace(period=period)
    err = _refused(steps)
    assert err.index == 4, str(err)
