"""Whole walks through the generator: paper figures, experiment, extremes, start/stop, commands.

Every run is checked at every sample with ``lipm_analysis.walk_checks.violations`` (LIPM
residual, ZMP in the support polygon, continuity, swing-foot landing, separation, constraint
plane).
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lipm_analysis.recording import WalkRecording
from lipm_analysis.walk_checks import violations
from lipm_common.sides import Side, Support
from lipm_common.step_command import StepCommand
from lipm_walk_gen import scenarios
from lipm_walk_gen.generator import HISTORY, WalkGenerator
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import Footstep, PatternSample
from lipm_walk_gen.rotation import heading

pytestmark = pytest.mark.unit

TALOS = WalkParams.defaults()
FIG5 = TALOS.replace(single_support_time=0.4, double_support_time=0.1)


def walk(
    params: WalkParams, steps: list[StepCommand]
) -> tuple[WalkGenerator, list[PatternSample], WalkRecording]:
    gen = WalkGenerator(params)
    schedule = scenarios.per_step_commands(params, steps)
    restarts = sum(not s.walk for s in steps)
    duration = scenarios.walk_duration(params, len(steps) + 2) + restarts * (
        2 * params.step_period + 4 * params.weight_shift_time
    )
    samples = scenarios.run(gen, schedule, duration)
    return gen, samples, WalkRecording.from_samples(samples)


def placed(gen: WalkGenerator) -> list[Footstep]:
    return gen.footsteps()[0]


def xy_yaw(steps: list[Footstep]) -> np.ndarray:
    return np.array([[*s.pose.position[:2], heading(s.pose.quaternion)] for s in steps])


def touchdown_states(gen: WalkGenerator, rec: WalkRecording) -> np.ndarray:
    """CoM (x, y, vx, vy) at each touch-down relative to the support foot, in its frame."""
    steps = placed(gen)
    poses = xy_yaw(steps)
    out = []
    for k in range(1, len(steps)):
        i = round(steps[k].touchdown * gen.params.rate)
        x, y, yaw = poses[k - 1]
        c, s = math.cos(yaw), math.sin(yaw)
        r = rec.com[i, :2] - (x, y)
        v = rec.com_velocity[i, :2]
        out.append([c * r[0] + s * r[1], -s * r[0] + c * r[1],
                    c * v[0] + s * v[1], -s * v[0] + c * v[1]])
    return np.array(out)


@cache
def fig5_walk() -> tuple[WalkGenerator, list[PatternSample], WalkRecording]:
    return walk(FIG5, [StepCommand(True, 0.2)] * 24)


@cache
def paper_walk(params: WalkParams = TALOS) -> tuple[WalkGenerator, WalkRecording]:
    gen = WalkGenerator(params)
    samples = scenarios.run(
        gen, scenarios.paper_experiment_commands(params), scenarios.walk_duration(params, 19)
    )
    return gen, WalkRecording.from_samples(samples)


# --------------------------------------------------------------------- paper figures
def test_fig5_footholds_converge_to_the_commanded_stride() -> None:
    gen, _, rec = fig5_walk()
    assert violations(rec, FIG5) == []
    poses = xy_yaw(placed(gen))[:22]
    gaps = np.diff(poses[6:, :2], axis=0)
    assert np.all(np.abs(gaps[:, 0] - 0.2) < 1e-3)
    assert np.all(np.abs(np.abs(gaps[:, 1]) - FIG5.step_width) < 1e-3)


def test_fig5_end_of_step_states_repeat() -> None:
    gen, _, rec = fig5_walk()
    states = touchdown_states(gen, rec)[11:21]
    mirrored = states * np.array([1.0, -1.0, 1.0, -1.0])
    assert np.max(np.abs(states[2:] - states[:-2])) < 1e-6
    assert np.max(np.abs(mirrored[1:] - states[:-1])) < 1e-6


def test_steady_phases_follow_the_paper_model() -> None:
    """Single support: ZMP at the support ankle (zero input); double support between steps:
    constant CoM velocity (eq. 18), hence ZMP = CoM ground projection."""
    _, _, rec = fig5_walk()
    steady = (rec.t > 3.0) & (rec.t < 10.0)
    single = steady & (rec.support != Support.DOUBLE)
    ankle = np.where((rec.support == Support.LEFT)[:, None], rec.left, rec.right)
    assert np.allclose(rec.zmp[single, :2], ankle[single, :2], atol=1e-12)
    double = steady & (rec.support == Support.DOUBLE)
    assert np.allclose(rec.com_acceleration[double, :2], 0.0, atol=1e-9)
    assert np.allclose(rec.zmp[double, :2], rec.com[double, :2], atol=1e-12)


def test_fig8_circle_closes_in_20_steps() -> None:
    gen, _, rec = walk(TALOS, [StepCommand(True, 0.1, 0.0, math.pi / 10)] * 44)
    assert violations(rec, TALOS) == []
    poses = xy_yaw(placed(gen))
    yaws = np.unwrap(poses[:, 2])
    for k in range(10, 22):
        assert np.linalg.norm(poses[k + 20, :2] - poses[k, :2]) < 0.01
        assert yaws[k + 20] - yaws[k] == pytest.approx(2 * math.pi, abs=1e-9)


def test_paper_experiment_walk() -> None:
    """Section 4.3: 19 steps of 0.8 s; forward for 3, turning right 4-11, then backward."""
    gen, rec = paper_walk()
    assert violations(rec, TALOS) == []
    steps = placed(gen)
    assert len(steps) == 19 and gen.is_at_rest
    assert np.allclose(np.diff([s.touchdown for s in steps]), 0.8)
    poses = xy_yaw(steps)
    yaws = np.unwrap(poses[:, 2])
    assert np.all(np.diff(yaws[:3]) == 0.0) and np.all(np.diff(yaws[2:11]) < 0.0)
    assert np.all(np.diff(yaws[10:]) == pytest.approx(0.0))
    forward = np.array([math.cos(yaws[-1]), math.sin(yaws[-1])])
    assert np.all(np.diff(poses[11:17, :2], axis=0) @ forward < 0.0)
    assert np.all(np.diff(poses[:3, 0]) > 0.0)
    strides, turns = zip(*scenarios.PAPER_STEPS, strict=True)
    assert min(strides) == -0.25 and max(strides) == 0.25
    assert max(np.abs(turns)) == pytest.approx(0.34)


# --------------------------------------------------------------------- extremes
@pytest.mark.parametrize("params", [TALOS, FIG5], ids=["0.8s", "0.5s"])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_sustained_sideways_turning_stays_periodic(params: WalkParams, sign: float) -> None:
    cmd = StepCommand(True, 0.0, sign * params.max_stride_y, sign * params.max_turn)
    gen, _, rec = walk(params, [cmd] * 40)
    assert violations(rec, params) == []
    assert gen.is_at_rest
    states = touchdown_states(gen, rec)
    pair_change = np.max(np.abs(states[2:40] - states[:38]), axis=1)
    assert np.all(pair_change[8:] <= pair_change[6:-2] + 1e-9)
    assert np.max(pair_change[10:]) < 1e-6
    assert np.max(np.abs(states[:40, 1])) < params.step_width + 2 * params.max_stride_y


def test_slope_keeps_the_flat_horizontal_motion() -> None:
    sloped = TALOS.replace(plane_slope_x=0.1)
    gen, rec = paper_walk(sloped)
    _, flat = paper_walk()
    assert violations(rec, sloped) == []
    assert np.abs(rec.com[:, :2] - flat.com[:, :2]).max() < 1e-9
    assert np.abs(rec.zmp[:, :2] - flat.zmp[:, :2]).max() < 1e-9
    assert np.allclose(rec.com[:, 2], 0.1 * rec.com[:, 0] + sloped.com_height, atol=1e-12)
    assert np.allclose(rec.zmp[:, 2], 0.1 * rec.zmp[:, 0], atol=1e-12)
    for step in placed(gen):
        assert step.pose.position[2] == pytest.approx(0.1 * step.pose.position[0], abs=1e-12)


# --------------------------------------------------------------------- start and stop
def test_start_from_rest_is_smooth_and_first_samples_are_rest() -> None:
    _, samples, rec = fig5_walk()
    first = samples[0]
    assert np.allclose(first.com[:2], 0.0) and np.allclose(first.com_velocity, 0.0)
    assert first.support == Support.DOUBLE
    assert np.allclose(first.left_foot.position, [0.0, 0.085, 0.0])
    assert np.allclose(first.right_foot.position, [0.0, -0.085, 0.0])
    assert rec.com_velocity[1, 1] != 0.0


@pytest.mark.parametrize("params", [TALOS, FIG5], ids=["0.8s", "0.5s"])
@pytest.mark.parametrize("offset", [0.0, 0.2, 0.45, 0.71])
def test_stop_from_full_speed(params: WalkParams, offset: float) -> None:
    """walk = false at any instant: at most three more footholds, rest side by side."""
    gen = WalkGenerator(params)
    gen.set_command(StepCommand(True, params.max_stride_x))
    stop_at = scenarios.fix_time(params, 8) + offset * params.step_period
    samples = scenarios.run(gen, [(stop_at, StepCommand(False))], stop_at + 8.0)
    rec = WalkRecording.from_samples(samples)
    assert violations(rec, params) == []
    assert gen.is_at_rest
    steps = placed(gen)
    after = [s for s in steps if s.touchdown > stop_at]
    assert 1 <= len(after) <= 3
    last, other = xy_yaw(steps[-1:])[0], xy_yaw(steps[-2:-1])[0]
    assert np.linalg.norm(last[:2] - other[:2]) == pytest.approx(params.step_width, abs=1e-9)
    assert last[2] == pytest.approx(other[2])
    assert np.allclose(rec.com[-1, :2], 0.5 * (last[:2] + other[:2]), atol=1e-9)
    assert np.allclose(rec.com_velocity[-1], 0.0, atol=1e-12)


def test_walk_again_after_a_stop() -> None:
    gen = WalkGenerator(TALOS)
    schedule = {0: StepCommand(True, 0.2), 800: StepCommand(False),
                1800: StepCommand(True, -0.1, 0.0, 0.2), 2600: StepCommand(False)}
    samples, rest_before_restart = [], False
    for k in range(4000):
        if k in schedule:
            rest_before_restart |= k == 1800 and gen.is_at_rest
            gen.set_command(schedule[k])
        samples.append(gen.sample(k / 200))
    assert violations(WalkRecording.from_samples(samples), TALOS) == []
    assert rest_before_restart and gen.is_at_rest
    assert xy_yaw(placed(gen))[-1, 2] > 0.5


# --------------------------------------------------------------------- commands
def test_changed_command_moves_the_next_unfixed_foothold_within_one_period() -> None:
    gen_a = WalkGenerator(TALOS)
    sent = scenarios.fix_time(TALOS, 6) + 0.3
    sched = [(0.0, StepCommand(True, 0.1))]
    scenarios.run(gen_a, sched, 12.0)
    gen_b = WalkGenerator(TALOS)
    scenarios.run(gen_b, [*sched, (sent, StepCommand(True, 0.25, 0.0, 0.2))], 12.0)
    a, b = xy_yaw(placed(gen_a)), xy_yaw(placed(gen_b))
    first_changed = int(np.flatnonzero(np.any(np.abs(a - b) > 1e-12, axis=1))[0])
    assert first_changed == 7
    assert scenarios.fix_time(TALOS, first_changed) - sent <= TALOS.step_period


def test_non_finite_commands_are_rejected_and_counted() -> None:
    gen = WalkGenerator(TALOS)
    assert gen.set_command(StepCommand(True, 0.2))
    for bad in (math.nan, math.inf, -math.inf):
        assert not gen.set_command(StepCommand(True, bad))
        assert not gen.set_command(StepCommand(True, 0.1, 0.0, bad))
    assert gen.rejected_commands == 6
    assert gen.command == StepCommand(True, 0.2)
    samples = [gen.sample(k / 200) for k in range(2000)]
    rec = WalkRecording.from_samples(samples)
    assert violations(rec, TALOS) == []


def test_commands_are_clamped_to_the_limits() -> None:
    gen = WalkGenerator(TALOS)
    assert gen.set_command(StepCommand(True, 3.0, -1.0, 2.0))
    assert gen.command == StepCommand(True, 0.25, -TALOS.max_stride_y, 0.34)
    assert gen.clamped_commands == 1
    ref = WalkGenerator(TALOS)
    ref.set_command(StepCommand(True, 0.25, -TALOS.max_stride_y, 0.34))
    for k in range(1600):
        gen.sample(k / 200)
        ref.sample(k / 200)
    assert np.array_equal(xy_yaw(placed(gen)), xy_yaw(placed(ref)))


def test_skipped_ticks_give_the_same_pattern() -> None:
    dense, sparse = WalkGenerator(TALOS), WalkGenerator(TALOS)
    for g in (dense, sparse):
        g.set_command(StepCommand(True, 0.2, 0.0, 0.1))
    times = np.arange(0, 1600) / 200
    ref = {round(t * 200): dense.sample(t) for t in times}
    for k in range(0, 1600, 7):
        s = sparse.sample(times[k])
        assert np.array_equal(s.com, ref[k].com) and np.array_equal(s.zmp, ref[k].zmp)
        assert np.array_equal(s.left_foot.position, ref[k].left_foot.position)


def test_footsteps_placed_bounded_and_planned_next_first() -> None:
    gen = WalkGenerator(TALOS)
    gen.set_command(StepCommand(True, 0.1))
    for k in range(200 * 60):
        s = gen.sample(k / 200)
    done, planned = gen.footsteps()
    assert len(done) == HISTORY
    assert [f.index for f in done] == list(range(done[0].index, done[0].index + HISTORY))
    assert planned and planned[0].index == done[-1].index + 1
    assert s.next_footstep.index == planned[0].index
    assert planned[0].touchdown > s.t


def test_body_faces_the_support_heading_mid_support() -> None:
    gen, rec = paper_walk()
    steps = placed(gen)
    yaws = xy_yaw(steps)[:, 2]
    for k in range(1, len(steps) - 1):
        mid = steps[k].touchdown + TALOS.double_support_time + 0.5 * TALOS.single_support_time
        i = round(mid * TALOS.rate)
        assert math.cos(rec.base_yaw[i] - yaws[k]) == pytest.approx(1.0, abs=1e-12)
    assert np.max(np.abs(np.diff(np.unwrap(rec.base_yaw)))) < 0.01


commands = st.builds(
    StepCommand,
    walk=st.booleans() | st.just(True),
    stride_x=st.floats(-0.35, 0.35),
    stride_y=st.floats(-0.12, 0.12),
    turn=st.floats(-0.5, 0.5),
)


@settings(max_examples=12, deadline=None)
@given(st.lists(commands, min_size=2, max_size=9), st.sampled_from([TALOS, FIG5]))
def test_random_command_sequences_keep_every_invariant(
    steps: list[StepCommand], params: WalkParams
) -> None:
    gen, _, rec = walk(params, steps)
    assert violations(rec, params) == []
    assert gen.is_at_rest


def test_restart_with_new_timing_keeps_the_stance() -> None:
    gen, _, _ = walk(TALOS, [StepCommand(True, 0.2, 0.0, 0.2)] * 3)
    moving = WalkGenerator(TALOS)
    moving.set_command(StepCommand(True, 0.1))
    moving.sample(1.0)
    with pytest.raises(RuntimeError):
        moving.restarted_with(FIG5, 1.0)
    t = scenarios.walk_duration(TALOS, 5)
    before = gen.sample(t)
    new = gen.restarted_with(FIG5, t)
    after = new.sample(t)
    assert np.array_equal(before.com, after.com)
    assert np.array_equal(before.left_foot.position, after.left_foot.position)
    assert np.allclose(before.base_orientation, after.base_orientation)
    assert new.is_at_rest and after.step_index == before.step_index
    new.set_command(StepCommand(True, 0.2))
    rec = WalkRecording.from_samples([new.sample(t + k / 200) for k in range(1200)])
    assert violations(rec, FIG5) == []
    assert placed(new)[-1].touchdown - placed(new)[-2].touchdown == pytest.approx(0.5)


@pytest.mark.parametrize(
    "stance",
    [
        # mid-stride, one foot ahead (as a walk generator that died mid-walk left them)
        {Side.LEFT: (1.30, 0.55, 0.1), Side.RIGHT: (1.18, 0.37, 0.1)},
        # turned half round, the headings either side of +-pi
        {Side.LEFT: (-2.0, 1.0, math.pi - 0.05), Side.RIGHT: (-2.02, 1.17, -math.pi + 0.05)},
    ],
)
def test_a_pattern_started_on_a_stance_stands_there_and_walks_on(stance) -> None:
    """At rest on the given soles, the CoM midway and the body along their mean heading; then
    a walk from there keeps every invariant, the feet never turning round."""
    gen = WalkGenerator(TALOS, stance)
    first = gen.sample(0.0)
    for side, foot in ((Side.LEFT, first.left_foot), (Side.RIGHT, first.right_foot)):
        x, y, yaw = stance[side]
        assert np.allclose(foot.position, (x, y, 0.0))
        assert math.cos(float(heading(foot.quaternion)) - yaw) == pytest.approx(1.0)
    mid = 0.5 * (np.array(stance[Side.LEFT][:2]) + np.array(stance[Side.RIGHT][:2]))
    assert np.allclose(first.com[:2], mid) and not first.com_velocity.any()
    mean = math.atan2(sum(math.sin(p[2]) for p in stance.values()),
                      sum(math.cos(p[2]) for p in stance.values()))
    assert math.cos(float(heading(first.base_orientation)) - mean) == pytest.approx(1.0)
    gen.set_command(StepCommand(True, 0.15, 0.0, 0.1))
    samples = [gen.sample(k / 200) for k in range(1, 1600)]
    rec = WalkRecording.from_samples([first, *samples])
    assert violations(rec, TALOS) == []
    yaws = np.unwrap([float(heading(s.left_foot.quaternion)) for s in [first, *samples]])
    assert np.abs(np.diff(yaws)).max() < 0.05  # no foot spins round
