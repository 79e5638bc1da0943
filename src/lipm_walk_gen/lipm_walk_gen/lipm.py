"""3D Linear Inverted Pendulum Mode (paper section 2, eq. 9-16) in closed form.

Under the 3D-LIPM each horizontal axis obeys x'' = (x - p) / T_c^2 with T_c = sqrt(z_c / g)
(eq. 9-10, the ankle input written as a ZMP p), and the plane's slope never enters (eq. 12).
With the ZMP held at the ankle (zero input, eq. 13-14) one support phase is the linear map of
eq. 16; because the field is central (eq. 15), the same holds along any rotated pair of axes,
which is what lets the walking frame turn (section 3.3).

For the phases where the ZMP must move (weight shift at start and stop, constant-velocity
double support) the ZMP is a polynomial p(t) and the motion stays closed form:

    x(t) = sum_k p^(2k)(t) T_c^(2k) + alpha cosh(t / T_c) + beta sinh(t / T_c),

because the polynomial sum is a particular solution (its second derivative times T_c^2 is
itself minus p) and cosh/sinh span the homogeneous ones. alpha, beta follow from the initial
state. Everything here works on plain floats so that one 200 Hz sample costs microseconds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

Poly = tuple[float, ...]
"""Polynomial coefficients, ascending powers of the phase-local time."""


def time_constant(com_height: float, gravity: float) -> float:
    """T_c = sqrt(z_c / g) (eq. 16)."""
    return math.sqrt(com_height / gravity)


def support_transition(duration: float, t_c: float) -> np.ndarray:
    """Eq. 16: the matrix taking (x_i, v_i) to (x_f, v_f) over a zero-input support phase.

    x is measured from the ZMP (the ankle). With C = cosh(T / T_c), S = sinh(T / T_c):
    [[C, T_c S], [S / T_c, C]].
    """
    c, s = math.cosh(duration / t_c), math.sinh(duration / t_c)
    return np.array([[c, t_c * s], [s / t_c, c]])


def derivative(poly: Poly) -> Poly:
    """Coefficients of dp/dt."""
    if len(poly) <= 1:
        return (0.0,)
    return tuple([k * poly[k] for k in range(1, len(poly))])


def horner(poly: Poly, t: float) -> float:
    """p(t)."""
    value = 0.0
    for coefficient in reversed(poly):
        value = value * t + coefficient
    return value


def particular_solution(zmp: Poly, t_c: float) -> Poly:
    """P = sum_k T_c^(2k) p^(2k): the CoM motion that a polynomial ZMP drives by itself.

    The sum is the solution of P = p + T_c^2 P'', coefficient by coefficient
    P_j = p_j + T_c^2 (j + 1)(j + 2) P_(j+2), solved from the highest power down.
    """
    tc2 = t_c * t_c
    total = list(zmp)
    for j in range(len(total) - 3, -1, -1):
        total[j] += tc2 * ((j + 1) * (j + 2)) * total[j + 2]
    return tuple(total)


class AxisMotion:
    """One horizontal axis driven by a polynomial ZMP from an initial CoM state (closed form)."""

    __slots__ = ("_alpha", "_beta", "_omega", "_p", "zmp")

    def __init__(self, zmp: Sequence[float], x0: float, v0: float, t_c: float) -> None:
        self.zmp: Poly = tuple(map(float, zmp))
        self._omega = 1.0 / t_c
        self._p = particular_solution(self.zmp, t_c)
        self._alpha = x0 - self._p[0]
        self._beta = (v0 - (self._p[1] if len(self._p) > 1 else 0.0)) * t_c

    def state(self, t: float) -> tuple[float, float, float, float]:
        """(position, velocity, acceleration, zmp) at phase-local time t."""
        w = self._omega
        if self._alpha == 0.0 and self._beta == 0.0:
            hom = hom_rate = 0.0
        else:
            ch, sh = math.cosh(w * t), math.sinh(w * t)
            hom = self._alpha * ch + self._beta * sh
            hom_rate = w * (self._alpha * sh + self._beta * ch)
        p = dp = half_ddp = 0.0  # P(t), P'(t), P''(t) / 2 in one Horner pass
        for coefficient in reversed(self._p):
            half_ddp = half_ddp * t + dp
            dp = dp * t + p
            p = p * t + coefficient
        return p + hom, dp + hom_rate, 2.0 * half_ddp + w * w * hom, horner(self.zmp, t)


class PlanarMotion:
    """Both horizontal axes of one phase: t0 (pattern clock), duration, x and y motions."""

    __slots__ = ("_end", "duration", "t0", "x", "y")

    def __init__(self, t0: float, duration: float, x: AxisMotion, y: AxisMotion) -> None:
        self.t0, self.duration, self.x, self.y = t0, duration, x, y
        self._end: tuple[tuple[float, float], tuple[float, float]] | None = None

    @classmethod
    def from_state(
        cls,
        t0: float,
        duration: float,
        zmp_x: Sequence[float],
        zmp_y: Sequence[float],
        com: Sequence[float],
        velocity: Sequence[float],
        t_c: float,
    ) -> PlanarMotion:
        """The motion from CoM state (com, velocity) at t0 under ZMP polynomials in t - t0."""
        return cls(
            t0,
            duration,
            AxisMotion(zmp_x, com[0], velocity[0], t_c),
            AxisMotion(zmp_y, com[1], velocity[1], t_c),
        )

    def end_state(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """((x, y), (vx, vy)) at the end of the phase (computed once: the foothold choice and
        the touch-down both need it)."""
        if self._end is None:
            x = self.x.state(self.duration)
            y = self.y.state(self.duration)
            self._end = (x[0], y[0]), (x[1], y[1])
        return self._end
