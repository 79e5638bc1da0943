"""Eq. 17 (corrected) against brute force, the erratum, eq. 18, the periodic gait."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from lipm_walk_gen.foot_placement import (
    StepTiming,
    foothold_offset,
    periodic_end_states,
    periodic_lateral,
    periodic_sagittal,
)
from lipm_walk_gen.lipm import support_transition

pytestmark = pytest.mark.unit

FIG5 = StepTiming(0.4, 0.1, math.sqrt(0.877 / 9.81))


def _norm(x_i: float, v_i: float, x_d: float, v_d: float, a: float, b: float) -> float:
    x_f, v_f = support_transition(FIG5.single_support, FIG5.t_c) @ np.array([x_i, v_i])
    return a * (x_d - x_f) ** 2 + b * (v_d - v_f) ** 2


def _printed_eq17(x_d: float, v_d: float, v_i: float, a: float, b: float) -> float:
    """Eq. 17 as printed in the paper (v_d in the first bracket)."""
    c, s, t_c = FIG5.c, FIG5.s, FIG5.t_c
    d = a * c * c + b * (s / t_c) ** 2
    return (a * c * (x_d - s * t_c * v_d) + b * s / t_c * (v_d - c * v_i)) / d


@settings(max_examples=60, deadline=None)
@given(
    st.floats(-0.2, 0.2), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0),
    st.floats(0.1, 100.0), st.floats(0.1, 100.0),
)
def test_eq17_is_the_minimiser_of_n(x_d: float, v_d: float, v_i: float, a: float, b: float) -> None:
    best = minimize_scalar(
        lambda x: _norm(x, v_i, x_d, v_d, a, b), bracket=(-1.0, 1.0),
        options={"xtol": 1e-12},
    )
    assert foothold_offset(x_d, v_d, v_i, FIG5, a, b) == pytest.approx(best.x, abs=1e-6)


def test_printed_eq17_is_not_the_minimiser() -> None:
    args = (0.08, 0.45, 0.2, 10.0, 1.0)
    corrected = foothold_offset(args[0], args[1], args[2], FIG5, args[3], args[4])
    printed = _printed_eq17(*args)
    assert _norm(printed, 0.2, 0.08, 0.45, 10.0, 1.0) > _norm(corrected, 0.2, 0.08, 0.45, 10.0, 1.0)


def _error_gain(place: object) -> float:
    """d v_f(next) / d v_f(this) of the sagittal step-to-step map (T_dbl carried through)."""
    x_d, v_d = periodic_sagittal(0.2, FIG5)

    def next_velocity(v: float) -> float:
        x_i = place(x_d, v_d, v)  # type: ignore[operator]
        return float((support_transition(FIG5.single_support, FIG5.t_c) @ [x_i, v])[1])

    return (next_velocity(v_d + 1e-6) - next_velocity(v_d - 1e-6)) / 2e-6


def test_erratum_error_gains() -> None:
    """The erratum: Talos z_c 0.877 m, Fig. 5 timing, a = 10, b = 1: a C / D = 0.27, a C^3 / D
    = 1.10 for the printed form, whose footholds therefore run away."""
    d = 10.0 * FIG5.c**2 + (FIG5.s / FIG5.t_c) ** 2
    good = _error_gain(lambda x, v, vi: foothold_offset(x, v, vi, FIG5, 10.0, 1.0))
    bad = _error_gain(lambda x, v, vi: _printed_eq17(x, v, vi, 10.0, 1.0))
    assert abs(good) == pytest.approx(10.0 * FIG5.c / d, rel=1e-5)
    assert abs(bad) == pytest.approx(10.0 * FIG5.c**3 / d, rel=1e-5)
    assert abs(good) == pytest.approx(0.27, abs=0.005)
    assert abs(bad) == pytest.approx(1.10, abs=0.005)


def test_periodic_closed_forms_match_the_two_step_fixed_point() -> None:
    stride, width = 0.2, 0.17
    s_left, s_right = periodic_end_states((stride, width, 0.0), (stride, -width, 0.0), FIG5)
    big_x, big_v = periodic_sagittal(stride, FIG5)
    big_y, speed = periodic_lateral(width, FIG5)
    assert s_left == pytest.approx([big_x, -big_y, big_v, -speed], abs=1e-12)
    assert s_right == pytest.approx([big_x, big_y, big_v, speed], abs=1e-12)


def _one_step(state: tuple[float, ...], step: tuple[float, float, float]) -> list[float]:
    """The end-of-single-support state after one step, written out: double support at constant
    velocity (eq. 18), the next foothold's frame (3.3), single support about it (eq. 16)."""
    x, y, vx, vy = state
    dx, dy, dyaw = step
    x, y = x + vx * FIG5.double_support - dx, y + vy * FIG5.double_support - dy
    c, s = math.cos(dyaw), math.sin(dyaw)
    x, y, vx, vy = c * x + s * y, -s * x + c * y, c * vx + s * vy, -s * vx + c * vy
    ch, sh, t_c = FIG5.c, FIG5.s, FIG5.t_c
    return [ch * x + t_c * sh * vx, ch * y + t_c * sh * vy,
            sh / t_c * x + ch * vx, sh / t_c * y + ch * vy]


def test_two_step_fixed_point_is_periodic_when_turning_sideways() -> None:
    step_a, step_b = (0.05, 0.33, 0.3), (0.02, -0.19, 0.3)
    s_a, s_b = periodic_end_states(step_a, step_b, FIG5)
    assert _one_step(s_a, step_b) == pytest.approx(s_b, abs=1e-12)
    assert _one_step(s_b, step_a) == pytest.approx(s_a, abs=1e-12)
