"""Foot placement: eq. 17 (corrected), eq. 18 and the periodic gait it aims at.

Notation of the paper: T_c = sqrt(z_c / g), C = cosh(T_s / T_c), S = sinh(T_s / T_c), weights
a, b > 0. All states are measured from the support ankle, along the axes of the support foot.

Eq. 17, derived. The single support that starts at the chosen foothold ends at (eq. 16)

    x_f = C x_i + T_c S v_i,        v_f = (S / T_c) x_i + C v_i,

where v_i is not free: it is the velocity carried through the preceding double support (eq. 18
keeps it constant). Only x_i, the CoM position relative to the new foothold, can be chosen.
N = a (x_d - x_f)^2 + b (v_d - v_f)^2 is a parabola in x_i; dN/dx_i = 0 gives

    a C (C x_i + T_c S v_i - x_d) + b (S / T_c)((S / T_c) x_i + C v_i - v_d) = 0
    x_i = [a C (x_d - T_c S v_i) + b (S / T_c)(v_d - C v_i)] / D,   D = a C^2 + b (S / T_c)^2.

Erratum: the paper prints v_d in place of v_i in the first bracket. That expression is not the
stationary point of N, and it feeds the velocity error back with gain a C^3 / D instead of
a C / D (Talos, z_c = 0.877 m, at the Fig. 5 timing, a = 10, b = 1: 1.10 against 0.27), so
footholds diverge.

Eq. 18: the double support moves the CoM at the constant velocity v_f by d = v_f T_dbl.

The desired end state (x_d, v_d) is the end-of-single-support state of the periodic gait for
the commanded step (``periodic_end_states``), so a constant command converges to footholds
exactly one commanded step apart; since x_i depends only on v_i, reaching the periodic v_i once
puts every later step on the gait.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from lipm_walk_gen.lipm import support_transition

State = tuple[float, float, float, float]
"""(x, y, vx, vy) relative to a support ankle, along the axes of that foot."""


@dataclass(frozen=True)
class StepTiming:
    """T_s, T_dbl, T_c and the derived C, S of one gait."""

    single_support: float
    double_support: float
    t_c: float

    @cached_property
    def c(self) -> float:
        """C = cosh(T_s / T_c)."""
        return math.cosh(self.single_support / self.t_c)

    @cached_property
    def s(self) -> float:
        """S = sinh(T_s / T_c)."""
        return math.sinh(self.single_support / self.t_c)

    @cached_property
    def double_support_map(self) -> np.ndarray:
        """(x, y, vx, vy) -> the same after the constant-velocity double support (eq. 18)."""
        ds = np.eye(4)
        ds[0, 2] = ds[1, 3] = self.double_support
        return ds

    @cached_property
    def single_support_map(self) -> np.ndarray:
        """Eq. 16 on both axes of (x, y, vx, vy)."""
        a2 = support_transition(self.single_support, self.t_c)
        ss = np.zeros((4, 4))
        ss[np.ix_([0, 2], [0, 2])] = a2
        ss[np.ix_([1, 3], [1, 3])] = a2
        return ss


def foothold_offset(
    x_d: float, v_d: float, v_i: float, timing: StepTiming, a: float, b: float
) -> float:
    """Eq. 17 (corrected): x_i, the CoM relative to the foothold that minimises N."""
    c, s, t_c = timing.c, timing.s, timing.t_c
    d = a * c * c + b * (s / t_c) ** 2
    return (a * c * (x_d - t_c * s * v_i) + b * (s / t_c) * (v_d - c * v_i)) / d


def periodic_sagittal(stride: float, timing: StepTiming) -> tuple[float, float]:
    """(X, V): single support runs from (-X, V) to (X, V), the double support adds V T_dbl.

    From X = C (-X) + T_c S V and 2X + V T_dbl = stride (eq. 16 and 18). Reference: the
    closed form of ``periodic_end_states`` for a straight gait (tests compare the two).
    """
    c, s, t_c = timing.c, timing.s, timing.t_c
    x = stride / (2.0 + (1.0 + c) * timing.double_support / (t_c * s))
    return x, x * (1.0 + c) / (t_c * s)


def periodic_lateral(width: float, timing: StepTiming) -> tuple[float, float]:
    """(Y, |v|): single support starts and ends Y from the ankle toward the other foot.

    The CoM arrives moving toward the ankle and leaves at the same speed: Y = C Y - T_c S |v|
    and 2Y + |v| T_dbl = width. Reference, as ``periodic_sagittal``.
    """
    c, s, t_c = timing.c, timing.s, timing.t_c
    y = width / (2.0 + (c - 1.0) * timing.double_support / (t_c * s))
    return y, y * (c - 1.0) / (t_c * s)


def _rotation4(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    r = np.array([[c, -s], [s, c]])
    out = np.zeros((4, 4))
    out[:2, :2] = r
    out[2:, 2:] = r
    return out


def step_map(step: tuple[float, float, float], timing: StepTiming) -> tuple[np.ndarray, np.ndarray]:
    """One step as an affine map s -> M s + c of the end-of-single-support state.

    s = (x, y, vx, vy) relative to the support ankle in its frame; ``step`` = (dx, dy, dyaw) of
    the next foothold in that frame. Constant-velocity double support (eq. 18), change to the
    new foothold's frame (section 3.3), single support about it (eq. 16, both axes).
    """
    dx, dy, dyaw = step
    ss_rot = timing.single_support_map @ _rotation4(-dyaw)
    return ss_rot @ timing.double_support_map, ss_rot @ np.array([-dx, -dy, 0.0, 0.0])


def periodic_end_states(
    step_a: tuple[float, float, float],
    step_b: tuple[float, float, float],
    timing: StepTiming,
    timing_b: StepTiming | None = None,
) -> tuple[State, State]:
    """Two-step fixed point of a gait alternating steps a and b (sideways and turning gaits).

    Returns (s_a, s_b): the end-of-single-support states on the foothold that step a places
    and on the one step b places. s_b = M_b s_a + c_b and s_a = M_a s_b + c_a, hence
    (I - M_a M_b) s_a = M_a c_b + c_a. The two-step map is hyperbolic, so I - M_a M_b is
    invertible. Solved once per command. ``timing``: of the single support on a's foothold,
    ``timing_b`` of the one on b's (default: the same; planned steps may differ).

    Solved in closed form: with the plane as complex numbers, z = x + i y and w = vx + i vy,
    eq. 16 and 18 act alike on both axes, as the real 2 x 2 matrix A D on (z, w), and the
    change of frame is the product with e^(-i dyaw), which commutes with them (``step_map``:
    M = e^(-i dyaw) A D, c = A (-e^(-i dyaw) (dx + i dy), 0)). The 4 x 4 system is then a
    2 x 2 complex one, (I - u P) s = r, solved along the eigenvectors of the real P (Cramer's
    rule would cancel products of P's entries, ~C^4, to its determinant 1). Exact replacement
    of ``periodic_end_states_by_solve`` (to rounding: as close to the exact solution),
    proven by test_periodic_gait_closed_form_is_the_4x4_solve.
    """
    u_a, m_a, c_a = _step_complex(step_a, timing)
    u_b, m_b, c_b = _step_complex(step_b, timing_b or timing)
    a00, a01, a10, a11 = m_a
    b00, b01, b10, b11 = m_b
    # M_a M_b = u P with P = m_a m_b real, det P = 1 (C^2 - S^2 = 1), trace > 2: eigenvalues
    # mu > 1 and 1 / mu. Along P's eigenvectors (I - u P) s = r is two scalar equations.
    u = u_a * u_b
    p00, p01 = a00 * b00 + a01 * b10, a00 * b01 + a01 * b11
    p10, p11 = a10 * b00 + a11 * b10, a10 * b01 + a11 * b11
    r0 = u_a * (a00 * c_b[0] + a01 * c_b[1]) + c_a[0]
    r1 = u_a * (a10 * c_b[0] + a11 * c_b[1]) + c_a[1]
    half = 0.5 * (p00 - p11)
    root = math.sqrt(half * half + p01 * p10)  # (mu - 1 / mu) / 2
    mid = 0.5 * (p00 + p11)
    big, small = mid + root, 1.0 / (mid + root)
    # eigenvectors (p01, big - p00) and (p01, small - p00); big - p00 = root - half, small -
    # p00 = -(root + half): with p01, p10 > 0 (P's entries are positive), no cancellation
    e1, e2 = root - half, -(root + half)
    # r = alpha (p01, e1) + beta (p01, e2)
    alpha = (r1 - r0 * e2 / p01) / (e1 - e2)
    beta = (r0 * e1 / p01 - r1) / (e1 - e2)
    alpha /= 1.0 - u * big
    beta /= 1.0 - u * small
    z = (alpha + beta) * p01
    w = alpha * e1 + beta * e2
    zb = u_b * (b00 * z + b01 * w) + c_b[0]
    wb = u_b * (b10 * z + b11 * w) + c_b[1]
    return (z.real, z.imag, w.real, w.imag), (zb.real, zb.imag, wb.real, wb.imag)


def _step_complex(
    step: tuple[float, float, float], timing: StepTiming
) -> tuple[complex, tuple[float, float, float, float], tuple[complex, complex]]:
    """``step_map`` in the complex form of ``periodic_end_states``: (e^(-i dyaw), A D by rows,
    c as (z, w))."""
    dx, dy, dyaw = step
    c, s, t_c, t_dbl = timing.c, timing.s, timing.t_c, timing.double_support
    u = complex(math.cos(dyaw), -math.sin(dyaw))
    a01, a10 = t_c * s, s / t_c
    offset = -u * complex(dx, dy)
    return u, (c, c * t_dbl + a01, a10, a10 * t_dbl + c), (c * offset, a10 * offset)


def periodic_end_states_by_solve(
    step_a: tuple[float, float, float],
    step_b: tuple[float, float, float],
    timing: StepTiming,
    timing_b: StepTiming | None = None,
) -> tuple[State, State]:
    """``periodic_end_states`` as its definition: the 4 x 4 system (np.linalg.solve)."""
    m_a, c_a = step_map(step_a, timing)
    m_b, c_b = step_map(step_b, timing_b or timing)
    s_a = np.linalg.solve(np.eye(4) - m_a @ m_b, m_a @ c_b + c_a)
    s_b = m_b @ s_a + c_b
    return _state(s_a), _state(s_b)


def _state(s: np.ndarray) -> State:
    x, y, vx, vy = s.tolist()
    return x, y, vx, vy


def foothold(
    com: tuple[float, float],
    velocity: tuple[float, float],
    yaw: float,
    desired: State,
    timing: StepTiming,
    a: float,
    b: float,
) -> tuple[float, float]:
    """The foothold (x, y) for a single support starting at CoM state (com, velocity).

    Section 3.3: the state is expressed in the new foothold's frame (heading ``yaw``), eq. 17
    gives x_i per axis from ``desired`` = (x_d, y_d, vx_d, vy_d) in that frame, and the
    foothold is the CoM minus x_i.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    vx, vy = c * velocity[0] + s * velocity[1], -s * velocity[0] + c * velocity[1]
    xi = foothold_offset(desired[0], desired[2], vx, timing, a, b)
    yi = foothold_offset(desired[1], desired[3], vy, timing, a, b)
    return com[0] - (c * xi - s * yi), com[1] - (s * xi + c * yi)
