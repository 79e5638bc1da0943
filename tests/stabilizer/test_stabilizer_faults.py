"""The stabilizer core under hostile input: implausible sensor samples, failing ticks, gaps in
the targets, a walk pattern that restarts, a stabilizer that starts mid-walk.

The physical promises checked on every output: finite; no joint moves faster than its URDF
velocity limit over the interval of the targets' stamps; the published velocity is that motion
over that interval; no feed-forward effort reaches its URDF limit.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Iterable

import numpy as np
import pinocchio as pin
import pytest
from failing_tick import FailingTick
from stabilizer_walks import DT, GRAVITY

from lipm_common.sides import SIDES, Side
from lipm_common.step_command import StepCommand
from lipm_stabilizer.params import StabilizerParams
from lipm_stabilizer.sensor_checks import REASONS
from lipm_stabilizer.stabilizer import Output, Stabilizer, StabilizerFaultError
from lipm_stabilizer.walk_target import Target
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.rotation import heading

pytestmark = pytest.mark.unit

BIG = sys.float_info.max
IMU = "imu_link"
UP = np.array([0.0, 0.0, GRAVITY])
WALK = StepCommand(True, 0.2, 0.0, 0.0)


def make(**values: object) -> Stabilizer:
    return Stabilizer(StabilizerParams.from_values(values))


class Pattern:
    """Walk targets of a walk generator core whose pattern clock starts at ``start`` on the
    stabilizer's clock (a generator restarted then)."""

    def __init__(self, start: float = 0.0, stance: dict[Side, tuple] | None = None) -> None:
        self.gen = WalkGenerator(WalkParams.defaults(), stance)
        self.gen.set_command(WALK)
        self.start = start

    def target(self, t: float) -> Target:
        return Target.of_sample(self.gen.sample(t - self.start))._replace(stamp=t)


def stamps(t0: float, t1: float, skip: Iterable[tuple[float, float]] = ()) -> list[float]:
    """The 200 Hz stamps in [t0, t1) outside the ``skip`` intervals."""
    out = [k * DT for k in range(round(t0 / DT), round(t1 / DT))]
    return [t for t in out if not any(a - 1e-9 <= t < b - 1e-9 for a, b in skip)]


def run(stab: Stabilizer, pattern: Pattern, at: list[float]) -> list[tuple[float, Output]]:
    return [(t, stab.update(pattern.target(t))) for t in at]


def worst(stab: Stabilizer, outputs: list[tuple[float, Output]]) -> dict[str, float]:
    """The physical promises over consecutive outputs, as ratios to their limits."""
    full = stab.robot.full
    v_limit, e_limit = full.velocityLimit[6:], full.effortLimit[6:]
    speed = effort = velocity_mismatch = 0.0
    for (ta, a), (tb, b) in itertools.pairwise(outputs):
        for arr in (b.q, b.v, b.tau, b.base_position, b.base_orientation):
            assert np.isfinite(arr).all()
        moved = (b.q - a.q) / (tb - ta)
        speed = max(speed, float(np.max(np.abs(moved) / v_limit)))
        effort = max(effort, float(np.max(np.abs(b.tau) / e_limit)))
        if not (a.fault or b.fault):  # failed ticks coast on, the next one follows the plan
            velocity_mismatch = max(velocity_mismatch, float(np.max(np.abs(b.v - moved))))
    return {"speed": speed, "effort": effort, "velocity_mismatch": velocity_mismatch}


def assert_physical(stab: Stabilizer, outputs: list[tuple[float, Output]]) -> None:
    w = worst(stab, outputs)
    assert w["speed"] <= 1.0 and w["effort"] < 1.0, w
    assert w["velocity_mismatch"] < 1e-6, w
    assert all(out.diagnostics["effort_clipped"] == 0 for _, out in outputs)


# ---- sensor plausibility ----------------------------------------------------------------------
QUAT = [0.0, 0.0, 0.0, 1.0]
FORCE = [0.0, 0.0, 450.0]
SOLE = "left_sole_link"
NAN = [np.nan, 0.0, 0.0]
BAD_SAMPLES = [
    ("imu", "non_finite", lambda s, t: s.set_imu(t, IMU, QUAT, [np.nan, 0, 0], UP)),
    ("imu", "non_finite", lambda s, t: s.set_imu(np.inf, IMU, QUAT, [0, 0, 0], UP)),
    ("imu", "frame", lambda s, t: s.set_imu(t, "", QUAT, [0, 0, 0], UP)),
    ("imu", "frame", lambda s, t: s.set_imu(t, "base_link", QUAT, [0, 0, 0], UP)),
    ("imu", "quaternion", lambda s, t: s.set_imu(t, IMU, [0, 0, 0, 0], [0, 0, 0], UP)),
    ("imu", "quaternion", lambda s, t: s.set_imu(t, IMU, [0, 0, 0, 1.2], [0, 0, 0], UP)),
    ("imu", "quaternion", lambda s, t: s.set_imu(t, IMU, [BIG, 0, 0, BIG], [0, 0, 0], UP)),
    ("imu", "angular_velocity", lambda s, t: s.set_imu(t, IMU, QUAT, [0, 0, 25.0], UP)),
    ("imu", "angular_velocity", lambda s, t: s.set_imu(t, IMU, QUAT, [BIG, BIG, BIG], UP)),
    ("imu", "linear_acceleration", lambda s, t: s.set_imu(t, IMU, QUAT, [0, 0, 0], [0, 0, BIG])),
    ("imu", "future_stamp", lambda s, t: s.set_imu(t + 11 * 86400.0, IMU, QUAT, [0, 0, 0], UP)),
    ("wrench", "non_finite", lambda s, t: s.set_wrench(Side.LEFT, t, SOLE, NAN, [0] * 3)),
    ("wrench", "frame", lambda s, t: s.set_wrench(Side.LEFT, t, "", FORCE, [0] * 3)),
    ("wrench", "frame", lambda s, t: s.set_wrench(Side.LEFT, t, "right_sole_link", FORCE, [0] * 3)),
    ("wrench", "force", lambda s, t: s.set_wrench(Side.LEFT, t, SOLE, [0, 0, BIG], [0] * 3)),
    ("wrench", "force", lambda s, t: s.set_wrench(Side.LEFT, t, SOLE, [0, 0, 6000.0], [0] * 3)),
    ("wrench", "torque", lambda s, t: s.set_wrench(Side.LEFT, t, SOLE, FORCE, [BIG, -BIG, 0])),
    ("wrench", "future_stamp", lambda s, t: s.set_wrench(Side.LEFT, t + 1.0, SOLE, FORCE, [0] * 3)),
]


@pytest.mark.parametrize(("sensor", "reason", "call"), BAD_SAMPLES)
def test_an_implausible_sample_is_refused_and_counted_by_reason(sensor, reason, call) -> None:
    stab = make()
    pattern = Pattern()
    stab.update(pattern.target(0.0))
    assert call(stab, 0.0) is False
    out = stab.update(pattern.target(DT))
    assert reason in REASONS
    assert out.diagnostics[f"rejected_{sensor}"] == 1
    assert out.diagnostics[f"rejected_{sensor}_{reason}"] == 1
    assert not out.diagnostics["inclination_correction"].any()
    assert out.measured_zmp is None


def test_a_sample_must_follow_on_from_the_one_it_replaces() -> None:
    """Not stamped before it; an orientation turned no further than the largest angular
    velocity allows in between (plus noise)."""
    stab = make()
    pattern = Pattern()
    stab.update(pattern.target(0.0))
    turned = lambda angle: pin.Quaternion(pin.exp3(np.array([angle, 0.0, 0.0]))).coeffs()  # noqa: E731
    assert stab.set_imu(0.0, IMU, QUAT, [0.0, 0.0, 0.0], UP)
    assert not stab.set_imu(0.001, IMU, turned(0.2), [0.0, 0.0, 0.0], UP)  # 200 rad/s
    assert stab.set_imu(0.001, IMU, turned(0.025), [0.0, 0.0, 0.0], UP)  # 20 rad/s + noise
    assert not stab.set_imu(0.0005, IMU, turned(0.025), [0.0, 0.0, 0.0], UP)
    assert stab.set_wrench(Side.LEFT, 0.002, SOLE, FORCE, [0.0] * 3)
    assert not stab.set_wrench(Side.LEFT, 0.001, SOLE, FORCE, [0.0] * 3)
    assert stab.set_wrench(Side.RIGHT, 0.001, "right_sole_link", FORCE, [0.0] * 3)  # its own
    counts = stab.rejections.counts
    assert counts[("imu", "orientation_jump")] == 1 and counts[("imu", "out_of_order")] == 1
    assert counts[("wrench", "out_of_order")] == 1
    # after sensor_timeout without a sample, any orientation starts afresh
    stab.update(pattern.target(0.2))
    assert stab.set_imu(0.2, IMU, turned(0.3), [0.0, 0.0, 0.0], UP)


def test_plausible_samples_of_the_limits_and_subnormals_are_taken() -> None:
    stab = make()
    stab.update(Pattern().target(0.0))
    tiny = 5e-324
    assert stab.set_imu(0.0, IMU, [tiny, 0.0, 0.0, 1.0], [tiny, 0.0, 19.9], [0.0, 0.0, 149.0])
    assert stab.set_wrench(Side.RIGHT, 0.0, "right_sole_link", [tiny, 0.0, 4999.0], [999.0, 0, 0])
    # a frame fixed to the foot's last link is as good as the sole's
    assert stab.set_wrench(Side.LEFT, 0.0, "leg_left_6_link", FORCE, [0.0, tiny, 0.0])
    assert sum(stab.rejections.counts.values()) == 0


def test_the_largest_finite_wrenches_never_reach_the_output() -> None:
    """Two finite wrenches near the largest double used to overflow the ZMP to inf and the
    feedback to NaN, for ever after: now refused, the walk is the sensor-free one."""
    stab, plain = make(), make()
    pattern, twin = Pattern(), Pattern()
    for k, t in enumerate(stamps(0.0, 2.0)):
        if k == 100:
            for side in SIDES:
                stab.set_wrench(side, t, f"{side.label}_sole_link", [0, 0, 0.5 * BIG], [BIG] * 3)
        out, ref = stab.update(pattern.target(t)), plain.update(twin.target(t))
        assert np.array_equal(out.q, ref.q) and np.isfinite(out.tau).all()
    assert stab.rejections.total("wrench") == 2


def test_a_sample_from_the_future_never_holds_the_correction() -> None:
    """An IMU sample stamped 11 days ahead, taken before any target (nothing to compare it
    with yet), is never fresh: the inclination correction stays zero."""
    stab = make()
    lean = pin.Quaternion(pin.exp3(np.array([0.0, 0.08, 0.0])) @ stab._imu_to_base.T).coeffs()
    assert stab.set_imu(11 * 86400.0, IMU, lean, [0.0, 0.0, 0.0], UP)
    pattern = Pattern()
    for t in stamps(0.0, 1.0):
        out = stab.update(pattern.target(t))
        assert not out.diagnostics["inclination_correction"].any()
    # the same lean stamped now is used
    assert stab.set_imu(1.0, IMU, lean, [0.0, 0.0, 0.0], UP)
    out = stab.update(pattern.target(1.0))
    assert out.diagnostics["inclination_correction"][1] > 0.0


# ---- failing ticks --------------------------------------------------------------------------
def test_a_failing_tick_holds_the_last_posture_and_the_walk_recovers() -> None:
    stab = make()
    stab._whole_body_kernel = FailingTick(  # at 1, 1.005 and 2 s
        stab._whole_body_kernel, raise_on={200, 201}, nan_on={400})
    outputs = run(stab, Pattern(), stamps(0.0, 4.0))
    faults = {round(t, 6): out for t, out in outputs if out.fault}
    assert sorted(faults) == [1.0, 1.005, 2.0]
    assert "singular base Jacobian" in faults[1.0].fault
    assert "not finite" in faults[2.0].fault
    before = outputs[199][1]  # t = 0.995: the failed ticks coast on at its velocity
    assert np.allclose(faults[1.0].q, before.q + DT * before.v, atol=1e-9)
    assert np.array_equal(faults[1.0].v, before.v)
    assert np.allclose(faults[1.005].q, before.q + 2 * DT * before.v, atol=1e-9)
    assert faults[1.0].diagnostics["faults"] == 1 and faults[2.0].diagnostics["faults"] == 3
    assert stab.faults == 3 and stab.resumes == 0  # each as short as a missing target
    assert_physical(stab, outputs)
    # the walk goes on: the base travels on after the faults
    assert outputs[-1][1].base_position[0] > outputs[420][1].base_position[0] + 0.2


def test_a_failing_tick_leaves_the_feedback_as_the_last_good_tick_did() -> None:
    """With a leaning IMU the corrections are under way; a failed tick neither resets them
    nor lets its own update through: the next good tick continues them."""
    stab = make()
    stab._whole_body_kernel = FailingTick(stab._whole_body_kernel, raise_on={300})
    lean = pin.Quaternion(pin.exp3(np.array([0.0, 0.05, 0.0])) @ stab._imu_to_base.T).coeffs()
    pattern = Pattern()
    corrections = []
    for t in stamps(0.0, 2.0):
        assert stab.set_imu(t, IMU, lean, [0.0, 0.0, 0.0], UP)
        out = stab.update(pattern.target(t))
        d = out.diagnostics
        corrections.append(np.concatenate([d["inclination_correction"], d["com_offset"]]))
    corrections = np.array(corrections)
    assert np.abs(corrections[299]).max() > 5e-3  # under way before the failure
    step = np.abs(np.diff(corrections, axis=0)).max(axis=1)
    assert step[299:302].max() < 2 * step[295:299].max() + 1e-9, step[295:302]


def test_failing_ticks_longer_than_max_target_gap_resume_by_the_blend() -> None:
    """Failed ticks coast for max_target_gap, then hold still; the next good tick resumes
    from the held posture by the blend."""
    stab = make()
    stab._whole_body_kernel = FailingTick(  # from 1 s to 1.5 s
        stab._whole_body_kernel, raise_on=set(range(200, 300)))
    outputs = run(stab, Pattern(), stamps(0.0, 3.0))
    failed = [out for _, out in outputs if out.fault]
    coasting = round(stab.params.max_target_gap / DT)
    held = failed[coasting:]
    assert len(failed) == 100 and all(out.v.any() for out in failed[:coasting])
    assert all(np.array_equal(out.q, held[0].q) and not out.v.any() for out in held)
    assert stab.resumes == 1
    w = worst(stab, outputs)
    assert w["speed"] <= 1.0 and w["velocity_mismatch"] < 1e-6, w


def test_the_first_tick_failing_has_no_posture_to_hold() -> None:
    stab = make()
    stab._whole_body_kernel = FailingTick(stab._whole_body_kernel, raise_on={0})
    with pytest.raises(StabilizerFaultError, match="singular base Jacobian"):
        stab.update(Pattern().target(0.0))


@pytest.mark.parametrize("field", ["com", "zmp", "com_acceleration"])
def test_a_finite_but_absurd_target_does_not_poison_the_walk(field: str) -> None:
    """A target 1e300 m away is finite, so it passes the target checks, and no posture meets
    it: the IK's damping (e' W e) stops it there, and the next good target carries on."""
    stab = make()
    pattern = Pattern()
    outputs = run(stab, pattern, stamps(0.0, 1.0))
    good = pattern.target(1.0)
    far = stab.update(good._replace(**{field: getattr(good, field) + np.array([1e300, 0, 0])}))
    assert np.isfinite(far.q).all() and np.isfinite(far.tau).all()
    outputs.append((1.0, far))
    outputs += run(stab, pattern, stamps(1.005, 2.0))
    w = worst(stab, outputs)
    assert w["speed"] <= 1.0 and w["velocity_mismatch"] < 1e-6, w


# ---- gaps and restarts ------------------------------------------------------------------------
@pytest.mark.parametrize("gap", [0.06, 0.1, 0.15])
def test_a_gap_in_the_targets_is_spread_over_its_stamps(gap: float) -> None:
    """Targets of the walking pattern missing for up to max_target_gap: the step is taken
    over the stamps' interval, no faster than the joints' limits, efforts unclipped."""
    stab = make()
    at = stamps(0.0, 3.0, skip=[(1.5, 1.5 + gap - DT), (2.2, 2.2 + gap - DT)])
    outputs = run(stab, Pattern(), at)
    assert max(np.diff([t for t, _ in outputs])) == pytest.approx(gap)
    assert stab.resumes == 0
    assert_physical(stab, outputs)


def _stance(stab: Stabilizer) -> dict[Side, tuple[float, float, float]]:
    """The stance the stabilizer publishes, as the walk generator node reads it."""
    soles = stab.stance()
    assert soles is not None
    return {
        side: (float(s.translation[0]), float(s.translation[1]),
               float(heading(pin.Quaternion(s.rotation).coeffs())))
        for side, s in zip(SIDES, soles, strict=True)
    }


@pytest.mark.parametrize("kill_at", [2.3, 2.65, 3.0])
def test_a_restarted_pattern_on_the_stance_carries_on_where_the_robot_stands(
    kill_at: float,
) -> None:
    """The walk generator dies mid-walk (at three phases of a step) and a new one starts a
    second later on the stabilizer's stance: the output resumes from the held posture within
    every limit, the base does not jump, and the walk goes on from there."""
    stab = make()
    outputs = run(stab, Pattern(), stamps(0.0, kill_at))
    stood = outputs[-1][1].base_position.copy()
    restart = kill_at + 1.0
    outputs += run(stab, Pattern(restart, _stance(stab)), stamps(restart, restart + 4.0))
    assert stab.resumes == 1
    assert_physical(stab, outputs)
    after = outputs[round(kill_at / DT)][1].base_position
    assert np.linalg.norm(after[:2] - stood[:2]) < 1e-6
    assert outputs[-1][1].base_position[0] > stood[0] + 0.4


def test_a_restarted_pattern_elsewhere_is_joined_by_the_blend_within_the_limits() -> None:
    """A new pattern at the origin (no stance heard): no jump, no joint at its limit; the
    robot is brought there at resume_speed."""
    stab = make()
    outputs = run(stab, Pattern(), stamps(0.0, 2.0))
    outputs += run(stab, Pattern(3.0), stamps(3.0, 9.0))
    w = worst(stab, outputs)
    assert w["speed"] < 0.5 and w["velocity_mismatch"] < 1e-6, w
    assert stab.resumes == 1


def test_a_stabilizer_started_mid_walk_does_not_kick() -> None:
    """Its first velocity is not a difference: the next acceleration (and so the effort) must
    not be taken from it."""
    pattern = Pattern()
    for t in stamps(0.0, 2.0):
        pattern.target(t)
    stab = make()
    outputs = run(stab, pattern, stamps(2.0, 3.0))
    assert_physical(stab, outputs[1:])
    assert not outputs[1][1].diagnostics["effort_clipped"]
