"""Swing foot trajectory: lift-off to touch-down in one single support phase.

With tau = (t - t0) / T_s in [0, 1]:
- horizontal position and yaw follow the quintic s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, whose
  velocity and acceleration vanish at both ends: the foot leaves and lands at rest, and the yaw
  turns smoothly to the new heading;
- height above the ground under the foot is h 64 tau^3 (1 - tau)^3: apex h at mid-swing, zero
  at both ends with zero vertical velocity, never negative;
- if the straight path would bring the sole closer than the allowed separation to the support
  sole (turning, crossing back to side-by-side), a lateral detour b 64 tau^3 (1 - tau)^3 along
  the support foot's outward axis is added (flat at both ends like the height, so lift-off and
  touch-down stay at rest); b is grown, in up to four rounds, by the largest shortfall of
  separation at the checked instants (over the bump there), plus a small margin mid-swing for
  the instants between.
  It is fitted by ``fit`` or on first use; the generator fits it in the touch-down tick that
  plans the swing (and fixes the next foothold), so that the lift-off tick only samples.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from lipm_walk_gen.footprint import (
    lateral_clearance,
    rectangle_gap,
)
from lipm_walk_gen.rotation import wrap_angle

Pose2 = tuple[float, float, float]
"""(x, y, yaw) on the ground, seen from above."""

DETOUR_MARGIN = 0.002
"""Extra separation [m] the detour aims at mid-swing, for instants between its check points.

It fades in like the detour itself: the end poses are exact (``step_geometry``), so asking for
more there would demand an unbounded detour amplitude."""

_CHECKS = np.linspace(0.0, 1.0, 41)
_new = tuple.__new__
"""A NamedTuple from the tuple of its fields, without its Python-level ``__new__``."""


def _blend[T: (float, np.ndarray)](tau: T) -> T:
    return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))


def _bump[T: (float, np.ndarray)](tau: T) -> T:
    lift = tau * (1.0 - tau)
    return 64.0 * lift * lift * lift


# The inner check points (bump > 1e-3: the detour can act there): blend and bump values.
_INNER_TAU = _CHECKS[_bump(_CHECKS) > 1e-3]
_INNER_POINTS = tuple(
    zip(_blend(_INNER_TAU).tolist(), _bump(_INNER_TAU).tolist(), strict=True)
)
_INNER_S_FIRST, _INNER_S_LAST = _INNER_POINTS[0][0], _INNER_POINTS[-1][0]


@lru_cache(maxsize=8)
def _checks(separation: float) -> tuple[tuple[float, float, float], ...]:
    """(blend, bump, separation + margin) at each inner point: the margin fades in like the
    detour (DETOUR_MARGIN x bump)."""
    return tuple((s, bump, separation + DETOUR_MARGIN * bump) for s, bump in _INNER_POINTS)


class _CheckPoint(NamedTuple):
    """An inner check point of the straight path in the support sole's frame, mirrored so that
    the detour is +v."""

    bump: float
    need: float  # separation + margin
    u: float
    v: float
    psi: float  # relative yaw
    cos: float
    sin: float
    clear: float  # lateral_clearance: beyond this v the point keeps the separation
    along: float  # relative_separation_bound's half-extent sums on the two kinds of axis
    across: float
    off_u: float  # its first term, |u| - along, which the detour does not change


class SwingTrajectory:
    """The swing foot from ``start`` to ``end`` over [t0, t0 + duration] beside ``support``."""

    __slots__ = (
        "_detour", "_dyaw", "_outward", "_side", "_unfitted", "duration", "end", "height",
        "start", "t0",
    )

    def __init__(
        self,
        t0: float,
        duration: float,
        start: Pose2,
        end: Pose2,
        support: Pose2,
        side_sign: float,
        height: float,
        foot: tuple[float, float, float],
    ) -> None:
        """``side_sign`` +1 for a left swing foot, -1 for right; ``foot`` = (L, W, separation)."""
        self.t0, self.duration, self.start, self.end, self.height = t0, duration, start, end, height
        self._dyaw = wrap_angle(end[2] - start[2])
        yaw = support[2]
        self._side = side_sign
        self._outward = (-math.sin(yaw) * side_sign, math.cos(yaw) * side_sign)
        self._detour = 0.0
        self._unfitted: tuple[Pose2, tuple[float, float, float]] | None = (support, foot)

    def _fitted(self) -> None:
        """Fit the detour if it is not yet (first ``pose`` or ``detour``)."""
        if self._unfitted is not None:
            support, foot = self._unfitted
            self._unfitted = None
            self._fit_detour(support, foot)

    def _horizontal[T: (float, np.ndarray)](self, tau: T) -> tuple[T, T, T]:
        return self._path(_blend(tau), _bump(tau))

    def _path[T: (float, np.ndarray)](self, s: T, bump: T) -> tuple[T, T, T]:
        """x, y, yaw at blend value s = _blend(tau) and bump = _bump(tau)."""
        b = self._detour * bump
        x = self.start[0] + s * (self.end[0] - self.start[0]) + b * self._outward[0]
        y = self.start[1] + s * (self.end[1] - self.start[1]) + b * self._outward[1]
        return x, y, self.start[2] + s * self._dyaw

    def _fit_detour(self, support: Pose2, foot: tuple[float, float, float]) -> None:
        """Grow the detour until every inner check point keeps the separation.

        The definition: at most four rounds; each grows the detour by the largest deficit / bump
        over the inner check points, the deficit being separation + margin - the distance from
        the swing sole to the support sole there. Computed with as few distances as decide that
        largest deficit: nothing when the whole straight path is clear alongside the support
        sole (``_clear_alongside``, the usual step); else, each round, a point's deficit is at
        most need - its separating-axis bound (``relative_separation_bound``, no trigonometry
        in the support sole's frame), so the points are taken by that bound, largest first,
        and their distances computed (``rectangle_gap``) until the bound cannot beat the
        largest deficit found. Exact replacement of the four rounds over every distance, proven
        by test_swing_detour_is_the_four_round_fit_over_every_check_point.
        """
        length, width, separation = foot
        if self._clear_alongside(support, length, width, separation):
            return
        points = self._points_alongside(support, separation, length, width)
        for _ in range(4):
            # Clear across the support sole's side by a margin, a point stays clear: the
            # detour moves it further out.
            points = [p for p in points if p.v + self._detour * p.bump < p.clear]
            candidates = []
            for p in points:
                v = p.v + self._detour * p.bump
                u, cos, sin, along, across = p.u, p.cos, p.sin, p.along, p.across
                # relative_separation_bound(u, v, cos, sin, length, width), its terms that do
                # not depend on v computed once per point
                bound = max(p.off_u, abs(v) - across, abs(cos * u + sin * v) - along,
                            abs(cos * v - sin * u) - across)
                if bound < p.need:
                    candidates.append(((p.need - bound) / p.bump, p.u, v, p.psi, p.bump, p.need))
            grow = 0.0
            for most, u, v, psi, bump, need in sorted(candidates, reverse=True):
                if most <= grow:
                    break
                gap = rectangle_gap(u, v, psi, 0.0, 0.0, 0.0, length, width)
                grow = max(grow, (need - gap) / bump)
            if grow == 0.0:
                return
            self._detour += grow

    def _points_alongside(
        self, support: Pose2, separation: float, length: float, width: float
    ) -> list[_CheckPoint]:
        """The inner check points of the straight path: ``_path`` at bump 0,
        ``lateral_clearance`` and ``relative_separation_bound``'s half-extents written out with
        one sine and cosine per point (exact replacements, proven by
        test_swing_detour_is_the_four_round_fit_over_every_check_point)."""
        c, s = math.cos(support[2]), math.sin(support[2])
        side = self._side
        (x0, y0, yaw0), end, dyaw = self.start, self.end, self._dyaw
        ex, ey = end[0] - x0, end[1] - y0
        b = self._detour * 0.0  # the straight path
        bx, by = b * self._outward[0], b * self._outward[1]
        sx, sy, syaw = support
        points = []
        for blend, bump, need in _checks(separation):
            dx, dy = x0 + blend * ex + bx - sx, y0 + blend * ey + by - sy
            psi = side * (yaw0 + blend * dyaw - syaw)
            cos, sin = math.cos(psi), math.sin(psi)
            ac, as_ = abs(cos), abs(sin)
            u = c * dx + s * dy
            along = 0.5 * (length * (1.0 + ac) + width * as_)
            points.append(_new(_CheckPoint, (
                bump, need, u, side * (c * dy - s * dx), psi, cos, sin,
                0.5 * width + need + (0.5 * length * as_ + 0.5 * width * ac), along,
                0.5 * (length * as_ + width * (1.0 + ac)), abs(u) - along)))
        return points

    def _clear_alongside(
        self, support: Pose2, length: float, width: float, separation: float
    ) -> bool:
        """Whether the straight path keeps every inner check point clear, judged on the support
        sole's lateral axis alone.

        In the support foot's frame, mirrored for a right swing foot so that outward is +y, the
        straight path's centre is (u0, v0) + s (u1 - u0, v1 - v0) and its relative yaw psi0 +
        s dyaw at blend value s. A sole turned by psi reaches (L/2)|sin psi| + (W/2)|cos psi|
        to the side (``lateral_clearance``), which grows with |psi| up to atan(L / W): on the
        swing's psi range it is largest at an end. The lateral offset is affine in s, so
        smallest at the first or last inner point; the margin is at most DETOUR_MARGIN.
        """
        c, s = math.cos(support[2]), math.sin(support[2])
        side = self._side
        rx0, ry0 = self.start[0] - support[0], self.start[1] - support[1]
        rx1, ry1 = self.end[0] - support[0], self.end[1] - support[1]
        v0, v1 = side * (c * ry0 - s * rx0), side * (c * ry1 - s * rx1)
        psi0 = side * (self.start[2] - support[2])
        psi1 = psi0 + side * self._dyaw
        if max(abs(psi0), abs(psi1)) > math.atan2(length, width):
            return False
        least = max(lateral_clearance(psi, length, width, separation) for psi in (psi0, psi1))
        nearest = min(v0 + _INNER_S_FIRST * (v1 - v0), v0 + _INNER_S_LAST * (v1 - v0))
        return nearest >= least + DETOUR_MARGIN

    @property
    def detour(self) -> float:
        """Amplitude [m] of the outward detour (0 for a straight path)."""
        self._fitted()
        return self._detour

    def fit(self) -> None:
        """Fit the detour now, if it is not yet (else the first ``pose`` does)."""
        self._fitted()

    def pose(self, t: float) -> tuple[float, float, float, float]:
        """(x, y, yaw, height above ground) at pattern time t (clamped to the phase).

        ``_horizontal`` and the height h _bump(tau) with their arithmetic written out, for the
        200 Hz tick. Exact replacement of them, proven by test_swing_pose_is_its_definition.
        """
        if self._unfitted is not None:
            self._fitted()
        tau = (t - self.t0) / self.duration
        if tau < 0.0:
            tau = 0.0
        elif tau > 1.0:
            tau = 1.0
        s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
        lift = tau * (1.0 - tau)
        bump = 64.0 * lift * lift * lift
        b = self._detour * bump
        start, end, outward = self.start, self.end, self._outward
        return (
            start[0] + s * (end[0] - start[0]) + b * outward[0],
            start[1] + s * (end[1] - start[1]) + b * outward[1],
            start[2] + s * self._dyaw,
            self.height * bump,
        )

    def pose_by_definition(self, t: float) -> tuple[float, float, float, float]:
        """``pose`` as the module docstring defines it: quintic blend, bump, detour."""
        self._fitted()
        tau = min(max((t - self.t0) / self.duration, 0.0), 1.0)
        x, y, yaw = self._horizontal(tau)
        return x, y, yaw, self.height * _bump(tau)
