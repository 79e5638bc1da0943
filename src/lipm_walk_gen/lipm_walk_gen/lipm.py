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

    __slots__ = ("_alpha", "_beta", "_c0", "_c1", "_omega", "_p", "_p_down", "_zmp_down", "zmp")

    def __init__(self, zmp: Sequence[float], x0: float, v0: float, t_c: float) -> None:
        self.zmp: Poly = tuple(map(float, zmp))
        self._omega = 1.0 / t_c
        # At most linear (single and double support, rest), the ZMP is its own P.
        self._p = p = self.zmp if len(self.zmp) <= 2 else particular_solution(self.zmp, t_c)
        self._alpha = x0 - p[0]
        self._c0, self._c1 = p[0], p[1] if len(p) > 1 else 0.0  # P = c0 + c1 t if linear
        self._beta = (v0 - self._c1) * t_c
        self._p_down = p[::-1]  # highest power first, for Horner
        self._zmp_down = self.zmp[::-1]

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

    __slots__ = ("_end", "_linear", "duration", "end", "t0", "x", "y")

    def __init__(self, t0: float, duration: float, x: AxisMotion, y: AxisMotion) -> None:
        self.t0, self.duration, self.x, self.y = t0, duration, x, y
        self.end = t0 + duration
        """t0 + duration: when the phase ends on the pattern clock."""
        self._linear = len(x._p) <= 2 and len(y._p) <= 2  # single and double support, rest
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

    def state(self, t: float) -> tuple[float, float, float, float, float, float, float, float]:
        """``x.state(t) + y.state(t)`` (eq. 13-16 on both axes) in one pass: both axes share
        T_c, so cosh and sinh of t / T_c are computed once, and a ZMP at most linear in t (the
        single and double supports, rest) needs no Horner loop. Exact replacement of the two
        ``AxisMotion.state`` (to the sign of a zero), proven by
        test_planar_state_is_both_axis_states."""
        ax, ay = self.x, self.y
        w = ax._omega
        a_x, b_x, a_y, b_y = ax._alpha, ax._beta, ay._alpha, ay._beta
        if a_x == 0.0 and b_x == 0.0 and a_y == 0.0 and b_y == 0.0:
            hx = rx = hy = ry = 0.0
        else:
            ch, sh = math.cosh(w * t), math.sinh(w * t)
            hx, rx = a_x * ch + b_x * sh, w * (a_x * sh + b_x * ch)
            hy, ry = a_y * ch + b_y * sh, w * (a_y * sh + b_y * ch)
        ww = w * w
        if self._linear:
            px, py = ax._c1 * t + ax._c0, ay._c1 * t + ay._c0
            return px + hx, ax._c1 + rx, ww * hx, px, py + hy, ay._c1 + ry, ww * hy, py
        px = dpx = qx = 0.0  # P(t), P'(t), P''(t) / 2 in one Horner pass
        for coefficient in ax._p_down:
            qx = qx * t + dpx
            dpx = dpx * t + px
            px = px * t + coefficient
        py = dpy = qy = 0.0
        for coefficient in ay._p_down:
            qy = qy * t + dpy
            dpy = dpy * t + py
            py = py * t + coefficient
        zx = zy = 0.0
        for coefficient in ax._zmp_down:
            zx = zx * t + coefficient
        for coefficient in ay._zmp_down:
            zy = zy * t + coefficient
        return (px + hx, dpx + rx, 2.0 * qx + ww * hx, zx,
                py + hy, dpy + ry, 2.0 * qy + ww * hy, zy)

    def end_state(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """((x, y), (vx, vy)) at the end of the phase (computed once: the foothold choice and
        the touch-down both need it)."""
        if self._end is None:
            x, vx, _, _, y, vy, _, _ = self.state(self.duration)
            self._end = (x, y), (vx, vy)
        return self._end
