"""Sole rectangles, clearance, step conventions, swing trajectory, constraint plane."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lipm_common.sides import Side
from lipm_common.step_command import StepCommand
from lipm_walk_gen.footprint import (
    convex_margin,
    corners,
    lateral_clearance,
    rectangle_distance,
    separation_lower_bound,
    support_polygon,
)
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.plane import ConstraintPlane
from lipm_walk_gen.rotation import multiply, yaw_quaternion
from lipm_walk_gen.step_geometry import commanded_step, first_swing_side, keep_clear
from lipm_walk_gen.swing import SwingTrajectory

pytestmark = pytest.mark.unit

P = WalkParams.defaults()
L, W = P.foot_length, P.foot_width


def _boundary(x: float, y: float, yaw: float, n: int = 200) -> np.ndarray:
    c = corners(np.array([x, y]), np.array(yaw), L, W)
    u = np.linspace(0.0, 1.0, n, endpoint=False)[:, None]
    return np.concatenate([c[k] + u * (c[(k + 1) % 4] - c[k]) for k in range(4)])


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.4, 0.4), st.floats(0.14, 0.4), st.floats(-1.5, 1.5), st.floats(-1.5, 1.5))
def test_rectangle_distance_matches_dense_boundary_sampling(
    x: float, y: float, yaw_a: float, yaw_b: float
) -> None:
    exact = float(rectangle_distance(np.array([x, y]), np.array(yaw_a), np.zeros(2),
                                     np.array(yaw_b), L, W))
    a, b = _boundary(x, y, yaw_a), _boundary(0.0, 0.0, yaw_b)
    brute = np.min(np.linalg.norm(a[:, None] - b[None], axis=-1))
    if exact > 0.0:
        assert exact == pytest.approx(brute, abs=2e-3)
    else:
        assert brute < 2e-3


def test_overlapping_soles_have_zero_distance() -> None:
    d = rectangle_distance(np.array([[0.0, 0.05], [0.0, 0.0]]), np.array([0.0, 1.2]),
                           np.zeros(2), np.array(0.0), L, W)
    assert np.all(d == 0.0)


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.34, 0.34), st.floats(-0.3, 0.3))
def test_lateral_clearance_keeps_the_separation(yaw: float, dx: float) -> None:
    dy = lateral_clearance(yaw, L, W, P.min_foot_separation)
    d = rectangle_distance(np.array([dx, dy]), np.array(yaw), np.zeros(2), np.array(0.0), L, W)
    assert d >= P.min_foot_separation - 1e-12


def test_support_polygon_of_side_by_side_feet_is_their_bounding_box() -> None:
    hull = support_polygon([(0.0, 0.085, 0.0), (0.0, -0.085, 0.0)], L, W)
    assert len(hull) == 4
    assert convex_margin(hull, np.array([0.0, 0.0])) == pytest.approx(L / 2)
    assert convex_margin(hull, np.array([0.0, 0.2])) < 0.0


def test_straight_step_is_stride_ahead_and_step_width_aside() -> None:
    assert commanded_step(StepCommand(True, 0.2), Side.LEFT, P) == pytest.approx((0.2, 0.17, 0.0))
    assert commanded_step(StepCommand(True, 0.2), Side.RIGHT, P) == pytest.approx((0.2, -0.17, 0.0))


def test_lateral_stride_is_taken_by_the_outward_foot() -> None:
    cmd = StepCommand(True, 0.0, 0.05)
    assert commanded_step(cmd, Side.LEFT, P)[1] == pytest.approx(0.17 + 0.1)
    assert commanded_step(cmd, Side.RIGHT, P)[1] == pytest.approx(-0.17)
    assert first_swing_side(cmd) == Side.LEFT
    assert first_swing_side(StepCommand(True, 0.0, 0.0, -0.2)) == Side.RIGHT


def test_stride_is_applied_along_the_mid_heading() -> None:
    """Without clearance widening (narrow feet), the step is R(turn / 2)(s_x, +-w cos(turn/2))."""
    narrow = P.replace(foot_width=0.05, min_foot_separation=0.0)
    for side, sign in ((Side.LEFT, 1.0), (Side.RIGHT, -1.0)):
        dx, dy, dyaw = commanded_step(StepCommand(True, -0.25, 0.0, 0.3), side, narrow)
        c, s = math.cos(0.15), math.sin(0.15)
        along, across = c * dx + s * dy, -s * dx + c * dy
        assert (along, across, dyaw) == pytest.approx((-0.25, sign * 0.17 * c, 0.3))


def test_backward_turning_steps_never_curl_behind_the_support_foot() -> None:
    """The landing ankle stays on its own side, at least the clearance from the support."""
    for side, sign in ((Side.LEFT, 1.0), (Side.RIGHT, -1.0)):
        for turn in (-0.34, 0.34):
            _, dy, dyaw = commanded_step(StepCommand(True, -0.25, 0.0, turn), side, P)
            assert sign * dy >= lateral_clearance(dyaw, L, W, P.min_foot_separation) - 1e-12


def test_keep_clear_pushes_a_crossing_foothold_outward() -> None:
    support = (0.0, -0.085, 0.0)
    moved = keep_clear(support, (0.1, -0.05, 0.0), Side.LEFT, P)
    assert moved[1] - support[1] == pytest.approx(W + P.min_foot_separation)
    assert moved[0] == pytest.approx(0.1)


def _swing(start: tuple, end: tuple, support: tuple, sign: float) -> SwingTrajectory:
    return SwingTrajectory(0.0, 0.7, start, end, support, sign, 0.05,
                           (L, W, P.min_foot_separation))


def test_swing_ends_at_rest_on_its_footholds_with_apex_height() -> None:
    sw = _swing((0.0, 0.085, 0.0), (0.2, 0.09, 0.3), (0.1, -0.085, 0.0), 1.0)
    assert sw.pose(0.0) == pytest.approx((0.0, 0.085, 0.0, 0.0))
    assert sw.pose(0.7) == pytest.approx((0.2, 0.09, 0.3, 0.0))
    assert sw.pose(0.35)[3] == pytest.approx(0.05)
    for t, sign in ((1e-4, 1.0), (0.7 - 1e-4, -1.0)):
        a, b = np.array(sw.pose(t)), np.array(sw.pose(t + sign * 1e-4))
        assert np.linalg.norm(a - b) / 1e-4 < 1e-3


def test_swing_detours_outward_when_the_straight_path_is_too_close() -> None:
    """Closing from far behind-inside to alongside, turned: the straight path grazes the
    support sole; the detour keeps the separation at every instant."""
    support = (0.0, -0.085, 0.3)
    sw = _swing((-0.25, 0.02, 0.0), (-0.05, 0.09, 0.3), support, 1.0)
    assert sw.detour > 0.0
    t = np.linspace(0.0, 0.7, 2001)
    poses = np.array([sw.pose(x) for x in t])
    gap = rectangle_distance(poses[:, :2], poses[:, 2], np.array(support[:2]),
                             np.array(support[2]), L, W)
    assert gap.min() >= P.min_foot_separation - 1e-9


def test_plane_lifts_and_tilts() -> None:
    plane = ConstraintPlane(0.1, -0.05, 0.85)
    assert plane.com_height(1.0, 2.0) == pytest.approx(0.1 - 0.1 + 0.85)
    q = np.array(plane.sole_quaternion(0.4))
    x, y, z, w = q
    normal = np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
    assert normal == pytest.approx(np.array([-0.1, 0.05, 1.0]) / math.sqrt(1.0125))
    assert multiply(yaw_quaternion(0.2), yaw_quaternion(0.3)) == pytest.approx(
        yaw_quaternion(0.5)
    )


@settings(max_examples=60)
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-3.0, 3.0), st.floats(-3.0, 3.0))
def test_separation_lower_bound_never_exceeds_the_distance_and_sees_overlap(
    x: float, y: float, yaw_a: float, yaw_b: float
) -> None:
    exact = float(rectangle_distance(np.array([x, y]), np.array(yaw_a), np.zeros(2),
                                     np.array(yaw_b), L, W))
    bound = separation_lower_bound(x, y, yaw_a, 0.0, 0.0, yaw_b, L, W)
    assert bound <= exact + 1e-12
    assert (bound > 0.0) == (exact > 0.0)  # no separating edge axis: they overlap


def test_separation_lower_bound_is_exact_side_by_side() -> None:
    bound = separation_lower_bound(0.03, 0.17, 0.0, 0.0, 0.0, 0.0, L, W)
    assert bound == pytest.approx(0.17 - W)
