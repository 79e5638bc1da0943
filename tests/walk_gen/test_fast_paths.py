"""The fast paths of the real-time path agree with the plain definitions they replace."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lipm_walk_gen.foot_placement import StepTiming
from lipm_walk_gen.footprint import rectangle_distance, rectangle_gap
from lipm_walk_gen.lipm import horner
from lipm_walk_gen.params import WalkParams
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
