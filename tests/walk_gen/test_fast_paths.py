"""The fast paths of the real-time path agree with the plain definitions they replace."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lipm_common.sides import Side
from lipm_common.step_command import STOP, StepCommand
from lipm_walk_gen import scenarios
from lipm_walk_gen.foot_placement import (
    StepTiming,
    periodic_end_states,
    periodic_end_states_by_solve,
)
from lipm_walk_gen.footprint import rectangle_distance, rectangle_gap
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.lipm import PlanarMotion, horner
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import FootPose, PatternSample
from lipm_walk_gen.rotation import yaw_quaternion
from lipm_walk_gen.start_stop import REST_DURATION_FACTORS, rest_motion
from lipm_walk_gen.swing import DETOUR_MARGIN, SwingTrajectory

pytestmark = pytest.mark.unit

P = WalkParams.defaults()
L, W = P.foot_length, P.foot_width
TIMING = StepTiming(P.single_support_time, P.double_support_time, P.time_constant)

# Relative yaws where corners tie (parallel edges, right angles) and generic ones.
relative_yaws = st.sampled_from([0.0, 0.5 * math.pi, -0.5 * math.pi, math.pi]) | st.floats(
    -3.2, 3.2
)


@settings(max_examples=300)
@given(st.floats(-0.45, 0.45), st.floats(-0.45, 0.45), st.floats(-3.2, 3.2), relative_yaws)
def test_rectangle_gap_is_the_distance(x: float, y: float, yaw_b: float, relative: float) -> None:
    yaw_a = yaw_b + relative
    gap = rectangle_gap(x, y, yaw_a, 0.0, 0.0, yaw_b, L, W)
    exact = rectangle_distance(np.array([x, y]), np.array(yaw_a), np.zeros(2), np.array(yaw_b),
                               L, W)
    assert gap == pytest.approx(float(exact), abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.04, 0.04), st.floats(-0.04, 0.04), st.floats(-0.1, 0.1),
       st.floats(-0.1, 0.1), st.floats(-3.2, 3.2))
def test_rest_motion_ends_at_rest_with_the_zmp_inside_the_feet(
    x0: float, y0: float, vx: float, vy: float, yaw: float
) -> None:
    midpoint = (0.3, -0.2)
    c, s = math.cos(yaw), math.sin(yaw)
    com = (midpoint[0] + c * x0 - s * y0, midpoint[1] + s * x0 + c * y0)
    motion, _ = rest_motion(1.0, com, (vx, vy), midpoint, yaw, TIMING, P)
    assert any(motion.duration == f * P.weight_shift_time for f in REST_DURATION_FACTORS)
    (ex, ey), (evx, evy) = motion.end_state()
    assert (ex, ey) == pytest.approx(midpoint, abs=1e-9)
    assert (evx, evy) == pytest.approx((0.0, 0.0), abs=1e-9)
    # The ZMP polynomial on the grid, read on the feet's axes, against the hull of the two
    # soles less the margin.
    t = np.linspace(0.0, motion.duration, 65)
    px = np.array([horner(motion.x.zmp, v) for v in t]) - midpoint[0]
    py = np.array([horner(motion.y.zmp, v) for v in t]) - midpoint[1]
    margin = 0.1 * min(L, W)
    assert np.all(np.abs(c * px + s * py) <= 0.5 * L - margin + 1e-9)
    assert np.all(np.abs(c * py - s * px) <= 0.5 * (P.step_width + W) - margin + 1e-9)


def _reference_detour(start: tuple, end: tuple, support: tuple, sign: float) -> float:
    """The detour's definition without any bound: four rounds, each growing it by the largest
    (separation + margin - distance) / bump over every inner check point, distances exact."""
    tau = np.linspace(0.0, 1.0, 41)
    bump = 64.0 * (tau * (1.0 - tau)) ** 3
    tau, bump = tau[bump > 1e-3], bump[bump > 1e-3]
    s = tau**3 * (10.0 + tau * (-15.0 + 6.0 * tau))
    outward = np.array((-math.sin(support[2]), math.cos(support[2]))) * sign
    dyaw = (end[2] - start[2] + math.pi) % (2.0 * math.pi) - math.pi
    straight = np.array(start[:2]) + s[:, None] * (np.array(end[:2]) - np.array(start[:2]))
    need = P.min_foot_separation + DETOUR_MARGIN * bump
    detour = 0.0
    for _ in range(4):
        xy = straight + (detour * bump)[:, None] * outward
        gap = rectangle_distance(xy, start[2] + s * dyaw, np.array(support[:2]),
                                 np.array(support[2]), L, W)
        grow = max(0.0, float(np.max((need - gap) / bump)))
        if grow == 0.0:
            break
        detour += grow
    return detour


@settings(max_examples=150, deadline=None)
@given(st.floats(-0.4, 0.4), st.floats(0.0, 0.35), st.floats(-0.7, 0.7), st.floats(-0.4, 0.4),
       st.floats(0.05, 0.35), st.floats(-0.7, 0.7), st.floats(-3.2, 3.2), st.sampled_from([1, -1]))
def test_swing_detour_is_the_four_round_fit_over_every_check_point(
    x0: float, y0: float, yaw0: float, x1: float, y1: float, yaw1: float, support_yaw: float,
    sign: int,
) -> None:
    """The bounds only skip exact distances: the detour is that of the unpruned definition."""
    c, s = math.cos(support_yaw), math.sin(support_yaw)

    def pose(dx: float, dy: float, dyaw: float) -> tuple[float, float, float]:
        return 0.5 + c * dx - s * sign * dy, -0.2 + s * dx + c * sign * dy, support_yaw + dyaw

    start, end, support = pose(x0, y0, yaw0), pose(x1, y1, yaw1), (0.5, -0.2, support_yaw)
    swing = SwingTrajectory(0.0, 0.7, start, end, support, float(sign), 0.05,
                            (L, W, P.min_foot_separation))
    assert swing.detour == pytest.approx(_reference_detour(start, end, support, sign), abs=1e-12)


poly = st.lists(st.floats(-2.0, 2.0), min_size=1, max_size=6)


@settings(max_examples=200)
@given(poly, poly, st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0),
       st.floats(-1.0, 1.0), st.floats(0.0, 2.0), st.booleans())
def test_planar_state_is_both_axis_states(
    zx: list[float], zy: list[float], x0: float, v0: float, y0: float, w0: float, t: float,
    rest_state: bool,
) -> None:
    """Fused, and without Horner loops for a ZMP at most linear: the two axes' closed forms."""
    if rest_state:  # the CoM state the ZMP polynomial drives alone (no cosh/sinh part)
        x0, v0, y0, w0 = zx[0], zx[1] if len(zx) > 1 else 0.0, zy[0], zy[1] if len(zy) > 1 else 0.0
    motion = PlanarMotion.from_state(0.3, 1.0, zx, zy, (x0, y0), (v0, w0), TIMING.t_c)
    expected = motion.x.state(t) + motion.y.state(t)
    assert motion.state(t) == expected
    (ex, ey), (evx, evy) = motion.end_state()
    assert (ex, evx, ey, evy) == (*motion.x.state(1.0)[:2], *motion.y.state(1.0)[:2])


@settings(max_examples=150, deadline=None)
@given(st.floats(-0.4, 0.4), st.floats(0.0, 0.35), st.floats(-0.7, 0.7), st.floats(-0.4, 0.4),
       st.floats(0.05, 0.35), st.floats(-0.7, 0.7), st.floats(-3.2, 3.2), st.sampled_from([1, -1]),
       st.floats(-0.2, 1.0))
def test_swing_pose_is_its_definition(
    x0: float, y0: float, yaw0: float, x1: float, y1: float, yaw1: float, support_yaw: float,
    sign: int, t: float,
) -> None:
    """The 200 Hz pose, its arithmetic written out, is the blend, bump and detour of the module
    docstring (clamped before and after the swing); detours included."""
    c, s = math.cos(support_yaw), math.sin(support_yaw)

    def pose(dx: float, dy: float, dyaw: float) -> tuple[float, float, float]:
        return 0.5 + c * dx - s * sign * dy, -0.2 + s * dx + c * sign * dy, support_yaw + dyaw

    swing = SwingTrajectory(0.1, 0.7, pose(x0, y0, yaw0), pose(x1, y1, yaw1),
                            (0.5, -0.2, support_yaw), float(sign), 0.05,
                            (L, W, P.min_foot_separation))
    assert swing.pose(t) == swing.pose_by_definition(t)


class _Definition(WalkGenerator):
    """``sample`` as the composition of the plain definitions it replaces: each axis's closed
    form (``AxisMotion.state``), the plane's lift (``ConstraintPlane``), the swing pose by its
    definition, a new array for every vector."""

    def sample(self, t: float) -> PatternSample:
        t = max(t, self._t)
        self._t = t
        motion = self._phase.motion
        while t >= motion.t0 + motion.duration:
            self._next_phase()
            motion = self._phase.motion
        phase = self._phase
        tau = t - motion.t0
        x, vx, ax, px = motion.x.state(tau)
        y, vy, ay, py = motion.y.state(tau)
        plane = self.plane
        feet = {Side.LEFT: self._left_pose, Side.RIGHT: self._right_pose}
        if phase.swing is not None:
            sx, sy, yaw, lift = phase.swing.pose_by_definition(t)
            swing_side = phase.support.swing
            assert swing_side is not None
            feet[swing_side] = FootPose(np.array((sx, sy, plane.ground(sx, sy) + lift)),
                                        np.array(plane.sole_quaternion(yaw)))
        return PatternSample(
            t=t,
            step_index=self._landed,
            support=phase.support,
            phase=0.0 if self.is_at_rest else min(tau / motion.duration, 1.0),
            com=np.array((x, y, plane.com_height(x, y))),
            com_velocity=np.array((vx, vy, plane.rate(vx, vy))),
            com_acceleration=np.array((ax, ay, plane.rate(ax, ay))),
            zmp=np.array((px, py, plane.ground(px, py))),
            left_foot=feet[Side.LEFT],
            right_foot=feet[Side.RIGHT],
            base_orientation=np.array(yaw_quaternion(self._base_yaw(t))),
            next_footstep=(self._idle_footstep(t) if self._next_footstep is None
                           else self._next_footstep),
        )


def _numbers(s: PatternSample) -> list[float]:
    f = s.next_footstep
    return [s.t, s.step_index, s.support, s.phase, *s.com, *s.com_velocity, *s.com_acceleration,
            *s.zmp, *s.left_foot.position, *s.left_foot.quaternion, *s.right_foot.position,
            *s.right_foot.quaternion, *s.base_orientation, f.index, f.side, *f.pose.position,
            *f.pose.quaternion, f.touchdown]


@pytest.mark.parametrize("walk", ["paper", "slope", "sideways turning", "plan", "skipped ticks"])
def test_sample_is_its_definition(walk: str) -> None:
    """Every number of every sample, walks with turns, detours, a slope, a plan, stops and
    skipped ticks: the fast ``sample`` equals its definition (== on floats)."""
    params = P.replace(plane_slope_x=0.1, plane_slope_y=-0.05) if walk == "slope" else P
    fast, plain = WalkGenerator(params), _Definition(params)
    times = [k / params.rate for k in range(3000)]
    if walk == "skipped ticks":
        times = [t for k, t in enumerate(times) if k % 7 not in (3, 4)]
    schedule = {} if walk == "plan" else dict(scenarios.paper_experiment_commands(params))
    if walk == "sideways turning":
        schedule = {0.0: StepCommand(True, 0.05, 0.06, 0.3),
                    8.0: StepCommand(True, -0.1, -0.05, -0.34), 14.0: STOP}
    for t in times:
        for at in [at for at in schedule if at <= t]:
            fast.set_command(schedule[at])
            plain.set_command(schedule.pop(at))
        if walk == "plan" and t == 0.5:
            fast.set_plan(list(scenarios.TWELVE_FOOTHOLD_PLAN))
            plain.set_plan(list(scenarios.TWELVE_FOOTHOLD_PLAN))
        assert _numbers(fast.sample(t)) == _numbers(plain.sample(t)), t
    assert fast.footsteps_landed == plain.footsteps_landed > 10


step = st.tuples(st.floats(-0.4, 0.4), st.floats(-0.4, 0.4), st.floats(-0.8, 0.8))


@settings(max_examples=300)
@given(step, step, st.floats(0.2, 1.2), st.floats(0.2, 1.2), st.floats(0.02, 0.4))
def test_periodic_gait_closed_form_is_the_4x4_solve(
    step_a: tuple[float, float, float], step_b: tuple[float, float, float], t_s: float,
    t_s_b: float, t_dbl: float,
) -> None:
    """The complex 2 x 2 closed form is the 4 x 4 system's solution, also with a second T_s
    (to 1e-12 over walking timings; longer steps make the system ill-conditioned for both)."""
    timing = StepTiming(t_s, t_dbl, P.time_constant)
    for other in (None, StepTiming(t_s_b, t_dbl, P.time_constant)):
        fast = periodic_end_states(step_a, step_b, timing, other)
        exact = periodic_end_states_by_solve(step_a, step_b, timing, other)
        assert np.allclose(fast, exact, rtol=0.0, atol=1e-12)
