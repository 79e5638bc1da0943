"""Starting from rest and coming back to rest, in closed form.

Start: a weight shift in double support. Seen in the rest frame (origin midway between the
parallel feet), each axis gets the cubic ZMP

    p(u) = Delta (3 u^2 - 2 u^3) + c u^2 (1 - u),   u = t / T_0,

that leaves the midpoint at rest (p(0) = 0, p'(0) = 0) and arrives at the first support ankle
Delta (p(1) = Delta). The CoM follows the closed form of ``lipm`` from rest, so its end state is
affine in c, and so is the velocity at the end of the first single support (eq. 16). c is
chosen to hit the periodic gait's end velocity there (the periodic initial state itself is out
of reach with the ZMP inside the feet; eq. 17 absorbs the rest over the next steps), then
clamped so the ZMP stays a margin inside the hull of the two soles. The lateral ZMP first
moves toward the swing foot, which pushes the CoM over the support foot: the anticipatory
weight shift of human gait, derived rather than faked with a velocity jump.

Stop: the capture point xi = x + T_c v obeys xi' = (xi - p) / T_c. The last free foothold
(``capture_foothold``) is placed so that xi arrives exactly at the final midpoint at the end of
its single support; from full speed this is a longer last step. The other foot then closes
alongside at step_width, and the CoM is brought to rest at the midpoint m along the quintic
x - m = c0 tau^4 + c1 tau^5 (tau = T - t): x and its first three derivatives vanish at T (at
rest, ZMP at m and still), c0, c1 match the CoM state at t = 0. Its ZMP is p = x - T_c^2 x''
(the LIPM read backwards); fed to the closed form, the polynomial solution of that ZMP is x
itself (the sum telescopes), so the cosh/sinh part is zero and x(T) = m, v(T) = 0 exactly.
The shortest duration keeping the ZMP inside the
margin is taken from a few multiples of ``weight_shift_time``.
"""

from __future__ import annotations

import math
from functools import lru_cache
from math import comb

import numpy as np

from lipm_walk_gen.foot_placement import StepTiming
from lipm_walk_gen.lipm import AxisMotion, PlanarMotion, Poly, derivative
from lipm_walk_gen.params import WalkParams

_GRID = np.linspace(0.0, 1.0, 65)
# The weight shift's ZMP shape functions on the grid (``_shift_axis``), where h > 0.
_SHIFT_G = 3.0 * _GRID**2 - 2.0 * _GRID**3
_SHIFT_H = _GRID**2 * (1.0 - _GRID)
_SHIFT_INNER = _SHIFT_H > 1e-9
_SHIFT_G_INNER, _SHIFT_H_INNER = _SHIFT_G[_SHIFT_INNER], _SHIFT_H[_SHIFT_INNER]
REST_DURATION_FACTORS = (1.0, 1.5, 2.0, 3.0)
"""Durations tried for the final weight shift, in units of weight_shift_time."""


def zmp_margin(params: WalkParams) -> float:
    """How far inside the soles' hull the start/stop ZMP stays [m]: a tenth of the sole."""
    return 0.1 * min(params.foot_length, params.foot_width)


def _bounds(params: WalkParams) -> tuple[tuple[float, float], tuple[float, float]]:
    """Half-extents (x, y) of the hull of two parallel soles side by side, less the margin."""
    m = zmp_margin(params)
    hx = 0.5 * params.foot_length - m
    hy = 0.5 * (params.step_width + params.foot_width) - m
    return (-hx, hx), (-hy, hy)


def _to_world(
    px: Poly, py: Poly, origin: tuple[float, float], yaw: float
) -> tuple[Poly, Poly]:
    c, s = math.cos(yaw), math.sin(yaw)
    wx = [c * a - s * b for a, b in zip(px, py, strict=True)]
    wy = [s * a + c * b for a, b in zip(px, py, strict=True)]
    wx[0] += origin[0]
    wy[0] += origin[1]
    return tuple(wx), tuple(wy)


def _shift_axis(
    delta: float, target_velocity: float, timing: StepTiming, duration: float,
    bounds: tuple[float, float],
) -> Poly:
    t0 = duration

    def cubic(c: float) -> Poly:
        return (0.0, 0.0, (3.0 * delta + c) / t0**2, -(2.0 * delta + c) / t0**3)

    def end_velocity(c: float) -> float:
        x, v, _, _ = AxisMotion(cubic(c), 0.0, 0.0, timing.t_c).state(t0)
        return (timing.s / timing.t_c) * (x - delta) + timing.c * v

    base = end_velocity(0.0)
    c = (target_velocity - base) / (end_velocity(1.0) - base)
    g, h = _SHIFT_G_INNER, _SHIFT_H_INNER
    low = np.max((bounds[0] - delta * g) / h)
    high = np.min((bounds[1] - delta * g) / h)
    return cubic(float(min(max(c, low), high)))


def start_motion(
    t0: float,
    midpoint: tuple[float, float],
    yaw: float,
    support_ankle: tuple[float, float],
    target_velocity: tuple[float, float],
    timing: StepTiming,
    params: WalkParams,
) -> PlanarMotion:
    """The weight shift from rest at ``midpoint`` onto ``support_ankle`` (both feet at ``yaw``).

    ``target_velocity``: wanted CoM velocity at the end of the first single support, in the
    feet's frame.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    rx, ry = support_ankle[0] - midpoint[0], support_ankle[1] - midpoint[1]
    bx, by = _bounds(params)
    duration = params.weight_shift_time
    px = _shift_axis(c * rx + s * ry, target_velocity[0], timing, duration, bx)
    py = _shift_axis(-s * rx + c * ry, target_velocity[1], timing, duration, by)
    wx, wy = _to_world(px, py, midpoint, yaw)
    return PlanarMotion.from_state(t0, duration, wx, wy, midpoint, (0.0, 0.0), timing.t_c)


def capture_foothold(
    com: tuple[float, float],
    velocity: tuple[float, float],
    yaw: float,
    closing_sign: float,
    timing: StepTiming,
    width: float,
) -> tuple[float, float]:
    """The last free foothold: xi reaches the final midpoint at the end of its single support.

    Over a zero-input support at F, xi - F grows by e^(T_s / T_c); the final midpoint is
    F + R(yaw)(0, closing_sign w / 2). Solving e^(T_s/T_c) (xi_0 - F) = R(yaw)(0, +-w/2) gives
    F = xi_0 - e^(-T_s/T_c) R(yaw)(0, +-w/2).
    """
    shrink = math.exp(-timing.single_support / timing.t_c) * 0.5 * width * closing_sign
    xi_x = com[0] + timing.t_c * velocity[0]
    xi_y = com[1] + timing.t_c * velocity[1]
    return xi_x + math.sin(yaw) * shrink, xi_y - math.cos(yaw) * shrink


def _rest_axis(x0: float, v0: float, duration: float) -> tuple[float, float]:
    """(a4, a5) of the CoM path x = c0 tau^4 + c1 tau^5 from (x0, v0) to rest at 0.

    With w = tau / T = 1 - t / T, x = a4 w^4 + a5 w^5 (a4 = c0 T^4, a5 = c1 T^5). At t = 0
    (w = 1): a4 + a5 = x0 and -(4 a4 + 5 a5) / T = v0 (dw/dt = -1 / T), so a4 = 5 x0 + v0 T
    and a5 = -(4 x0 + v0 T).
    """
    return 5.0 * x0 + v0 * duration, -(4.0 * x0 + v0 * duration)


def _rest_zmp(a4: float, a5: float, duration: float, t_c: float) -> Poly:
    """ZMP p = x - T_c^2 x'' of x = a4 w^4 + a5 w^5 (w = 1 - t / T), ascending powers of t.

    The k-th coefficient of w^n is binom(n, k) (-1 / T)^k; x'' = (12 a4 w^2 + 20 a5 w^3) / T^2.
    """
    q = -1.0 / duration
    com = [(comb(4, k) * a4 + comb(5, k) * a5) * q**k for k in range(5)]
    com.append(a5 * q**5)
    acc = derivative(derivative(tuple(com)))
    return tuple(c - t_c * t_c * (acc[k] if k < len(acc) else 0.0) for k, c in enumerate(com))


@lru_cache(maxsize=16)
def _rest_shapes(
    duration: float, t_c: float
) -> tuple[tuple[tuple[float, float], ...], float, float]:
    """The rest ZMP on the grid u = t / T per unit a4 and a5, and the largest of each.

    With w = 1 - u: f4 = w^4 - (T_c / T)^2 12 w^2 and f5 = w^5 - (T_c / T)^2 20 w^3; returns
    ((f4, f5) per grid point, max |f4|, max |f5|).
    """
    r = (t_c / duration) ** 2
    shapes = tuple(
        (w**4 - r * 12.0 * w**2, w**5 - r * 20.0 * w**3) for w in (1.0 - _GRID).tolist()
    )
    return shapes, max(abs(f4) for f4, _ in shapes), max(abs(f5) for _, f5 in shapes)


def _rest_excess(
    a4: float, a5: float, duration: float, t_c: float, bounds: tuple[float, float]
) -> float:
    """How far the rest ZMP a4 f4 + a5 f5 leaves ``bounds`` on the grid (< 0: inside).

    -inf, without the grid, when |a4| max|f4| + |a5| max|f5| already keeps it inside.
    """
    shapes, top4, top5 = _rest_shapes(duration, t_c)
    low, high = bounds
    if abs(a4) * top4 + abs(a5) * top5 <= min(high, -low):
        return -math.inf
    values = [a4 * f4 + a5 * f5 for f4, f5 in shapes]
    return max(max(values) - high, low - min(values))


def rest_motion(
    t0: float,
    com: tuple[float, float],
    velocity: tuple[float, float],
    midpoint: tuple[float, float],
    yaw: float,
    timing: StepTiming,
    params: WalkParams,
) -> tuple[PlanarMotion, float]:
    """The final weight shift: from (com, velocity) to rest at ``midpoint`` (feet at ``yaw``),
    and how far [m] its ZMP leaves the bounds (<= 0: inside).

    The first duration whose ZMP stays inside the bounds at every grid point is kept, else the
    one that exceeds them least.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    rx, ry = com[0] - midpoint[0], com[1] - midpoint[1]
    x0, y0 = c * rx + s * ry, -s * rx + c * ry
    vx, vy = c * velocity[0] + s * velocity[1], -s * velocity[0] + c * velocity[1]
    bx, by = _bounds(params)
    best: tuple[float, float, tuple[float, float], tuple[float, float]] | None = None
    for factor in REST_DURATION_FACTORS:
        duration = factor * params.weight_shift_time
        ax, ay = _rest_axis(x0, vx, duration), _rest_axis(y0, vy, duration)
        excess = max(
            _rest_excess(*ax, duration, timing.t_c, bx), _rest_excess(*ay, duration, timing.t_c, by)
        )
        if best is None or excess < best[0]:
            best = (excess, duration, ax, ay)
        if excess <= 0.0:
            break
    assert best is not None
    excess, duration, ax, ay = best
    wx, wy = _to_world(
        _rest_zmp(*ax, duration, timing.t_c), _rest_zmp(*ay, duration, timing.t_c), midpoint, yaw
    )
    return PlanarMotion.from_state(t0, duration, wx, wy, com, velocity, timing.t_c), excess


def clip_to_sole(
    dx: float, dy: float, yaw: float, params: WalkParams
) -> tuple[tuple[float, float], float]:
    """The offset (dx, dy) from an ankle (world frame, sole heading ``yaw``) kept inside the
    sole less the margin, and how far [m] it had to be moved."""
    c, s = math.cos(yaw), math.sin(yaw)
    m = zmp_margin(params)
    hx, hy = 0.5 * params.foot_length - m, 0.5 * params.foot_width - m
    ux, uy = c * dx + s * dy, -s * dx + c * dy
    lx, ly = min(max(ux, -hx), hx), min(max(uy, -hy), hy)
    return (c * lx - s * ly, s * lx + c * ly), math.hypot(ux - lx, uy - ly)


def capture_zmp_offset(
    com: tuple[float, float],
    velocity: tuple[float, float],
    foot: tuple[float, float, float],
    midpoint: tuple[float, float],
    timing: StepTiming,
    params: WalkParams,
) -> tuple[tuple[float, float], float]:
    """ZMP offset (world frame) inside the capture foot that still sends xi to ``midpoint``,
    and how far [m] the sole fell short of it.

    When the capture foothold is not at ``capture_foothold`` (moved for separation, or given by
    a plan), the ankle no longer does it: with the ZMP held at F + d, xi_end = F + d +
    e (xi_0 - F - d), e = e^(T_s / T_c), and xi_end = m gives d = (e (xi_0 - F) - (m - F)) /
    (e - 1), clamped to the sole less the margin (zero where F is the capture foothold).
    """
    x, y, yaw = foot
    grow = math.exp(timing.single_support / timing.t_c)
    dx = (grow * (com[0] + timing.t_c * velocity[0] - x) - (midpoint[0] - x)) / (grow - 1.0)
    dy = (grow * (com[1] + timing.t_c * velocity[1] - y) - (midpoint[1] - y)) / (grow - 1.0)
    return clip_to_sole(dx, dy, yaw, params)
