"""Eq. 13-16 in closed form against numerical integration."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lipm_walk_gen.lipm import AxisMotion, particular_solution, support_transition, time_constant

pytestmark = pytest.mark.unit

T_C = time_constant(0.85, 9.81)


def _integrate(zmp: tuple[float, ...], x0: float, v0: float, duration: float) -> np.ndarray:
    def rhs(t: float, s: np.ndarray) -> list[float]:
        p = np.polynomial.polynomial.polyval(t, zmp)
        return [s[1], (s[0] - p) / T_C**2]

    sol = solve_ivp(rhs, (0.0, duration), [x0, v0], method="DOP853", rtol=1e-13, atol=1e-15)
    return sol.y[:, -1]


@pytest.mark.parametrize(("x0", "v0", "duration"), [(-0.08, 0.45, 0.4), (0.07, -0.2, 0.7)])
def test_eq16_matches_integration_of_eq13_14(x0: float, v0: float, duration: float) -> None:
    closed = support_transition(duration, T_C) @ np.array([x0, v0])
    numeric = _integrate((0.0,), x0, v0, duration)
    assert np.all(np.abs(closed - numeric) <= 1e-9 * np.abs(numeric))


def test_polynomial_zmp_closed_form_matches_integration() -> None:
    zmp = (0.01, -0.2, 0.5, -0.3, 0.1, -0.02)
    motion = AxisMotion(zmp, 0.03, 0.1, T_C)
    x, v, a, p = motion.state(0.9)
    numeric = _integrate(zmp, 0.03, 0.1, 0.9)
    assert np.allclose([x, v], numeric, rtol=1e-9, atol=0.0)
    assert a == pytest.approx((x - p) / T_C**2, abs=1e-12)


def test_particular_solution_solves_the_lipm() -> None:
    zmp = (0.2, 1.0, -0.5, 0.25)
    big_p = np.polynomial.Polynomial(particular_solution(zmp, T_C))
    residual = big_p.deriv(2) - (big_p - np.polynomial.Polynomial(zmp)) / T_C**2
    assert np.allclose(residual.coef, 0.0, atol=1e-12)
