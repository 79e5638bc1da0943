"""Swing foot trajectory: lift-off to touch-down in one single support phase (issue item 6).

With tau = (t - t0) / T_s in [0, 1]:
- horizontal position and yaw follow the quintic s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, whose
  velocity and acceleration vanish at both ends: the foot leaves and lands at rest, and the yaw
  turns smoothly to the new heading;
- height above the ground under the foot is h 64 tau^3 (1 - tau)^3: apex h at mid-swing, zero
  at both ends with zero vertical velocity, never negative;
- if the straight path would bring the sole closer than the allowed separation to the support
  sole (turning, crossing back to side-by-side), a lateral detour b 64 tau^3 (1 - tau)^3 along
  the support foot's outward axis is added (flat at both ends like the height, so lift-off and
  touch-down stay at rest), b the smallest amplitude that restores the
  separation at every checked instant (plus a small margin mid-swing for the instants between).
  It is fitted on first use, i.e. at lift-off: the touch-down tick that plans the swing (and
  fixes the next foothold) does not carry it.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from lipm_walk_gen.footprint import lateral_clearance, rectangle_gap
from lipm_walk_gen.rotation import wrap_angle

Pose2 = tuple[float, float, float]
"""(x, y, yaw) on the ground, seen from above."""

DETOUR_MARGIN = 0.002
"""Extra separation [m] the detour aims at mid-swing, for instants between its check points.

It fades in like the detour itself: the end poses are exact (``step_geometry``), so asking for
more there would demand an unbounded detour amplitude."""

_CHECKS = np.linspace(0.0, 1.0, 41)


def _blend[T: (float, np.ndarray)](tau: T) -> T:
    return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))


def _bump[T: (float, np.ndarray)](tau: T) -> T:
    lift = tau * (1.0 - tau)
    return 64.0 * lift * lift * lift


# The inner check points (bump > 1e-3: the detour can act there): blend and bump values.
_INNER_TAU = _CHECKS[_bump(_CHECKS) > 1e-3]
_INNER_FLOATS = tuple(
    zip(_blend(_INNER_TAU).tolist(), _bump(_INNER_TAU).tolist(), strict=True)
)
_INNER_S_FIRST, _INNER_S_LAST = _INNER_FLOATS[0][0], _INNER_FLOATS[-1][0]


@lru_cache(maxsize=8)
def _checks(separation: float) -> tuple[tuple[float, float, float], ...]:
    """(blend, bump, separation + margin) at each inner point: the margin fades in like the
    detour (DETOUR_MARGIN x bump)."""
    return tuple((s, bump, separation + DETOUR_MARGIN * bump) for s, bump in _INNER_FLOATS)


class SwingTrajectory:
    """The swing foot from ``start`` to ``end`` over [t0, t0 + duration] beside ``support``."""

    __slots__ = (
        "_detour", "_dyaw", "_outward", "_unfitted", "duration", "end", "height", "start", "t0"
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

        Each round grows the detour by max(deficit / bump) over the inner check points (deficit
        = separation + margin - distance), at most four rounds. The exact distance is computed
        only where it can decide that maximum: ``active`` keeps, per point not yet known to
        stay clear, a lower bound of its distance, affine in the detour growth (value, slope;
        with the point's bump and separation + margin).
        At first it is the cheap separating-axis bound: the gap |p| - e along the best axis,
        whose projection p changes by db bump (axis . outward), so |p| >= sign(p) p gives the
        slope. Once a point's distance is computed, the distance to a convex set being convex
        along a translation, its tangent (slope bump n.outward, n the direction of the
        distance) bounds it for every later growth. A point's deficit is at most separation +
        margin - value: points are taken by that upper bound, largest first, until it cannot
        beat the largest exact ratio of the round; a point whose bound clears with a slope
        >= 0 stays clear.
        """
        length, width, separation = foot
        active = self._clearance_bound(support, length, width, separation)
        if active is None:
            return
        sx, sy, syaw = support
        ox, oy = self._outward
        for _ in range(4):
            candidates = sorted(
                (((need - low) / bump, k)
                 for k, (low, _, bump, need) in active.items() if low < need),
                reverse=True,
            )
            grow = 0.0
            for most, k in candidates:
                if most <= grow:
                    break
                _, _, bump, need = active[k]
                px, py, pyaw = self._path(_INNER_FLOATS[k][0], bump)
                gap, nx, ny = rectangle_gap(px, py, pyaw, sx, sy, syaw, length, width)
                active[k] = (gap, bump * (nx * ox + ny * oy), bump, need)
                deficit = need - gap
                if deficit > 0.0 and deficit / bump > grow:
                    grow = deficit / bump
            if grow == 0.0:
                return
            self._detour += grow
            active = {
                k: (moved, rate, bump, need) for k, (low, rate, bump, need) in active.items()
                if (moved := low + grow * rate) < need or rate < 0.0
            }

    def _clearance_bound(
        self, support: Pose2, length: float, width: float, separation: float
    ) -> dict[int, tuple[float, float, float, float]] | None:
        """None if the straight path keeps every inner check point clear, else the cheap bound.

        Works in the support foot's frame, mirrored for a right swing foot so that outward is
        +y, where the path without detour is affine in the blend value s: centre (u, v) =
        (u0, v0) + s (u1 - u0, v1 - v0) and relative yaw psi0 + s dyaw. Cheapest first:
        1. closed form on the support sole's lateral axis: the sole's lateral reach
           (L/2)|sin psi| + (W/2)|cos psi| (``lateral_clearance``) grows with |psi| up to
           atan(L / W), so on the swing's psi range it is largest at an end; the offset is
           affine in s, smallest at the first or last inner point; the margin is at most
           1 x DETOUR_MARGIN;
        2. the same axis at each inner point (first without trigonometry, (L/2)|psi| + W
           bounding the reach): the gap v - across grows by the full bump per unit of detour,
           so a point it clears stays clear;
        3. at a point it does not clear, ``separation_lower_bound`` (the four edge axes; same
           bound, computed in this frame).
        Returns the points not known to stay clear as {k: (value, slope, bump, separation +
        margin)}: that bound and, as a lower bound of its growth per unit of detour, sign(p)
        bump (axis . outward) of its best axis, p the projection on it (the outward axis is
        this frame's +y: the dot products are exact); None if every bound clears. Plain
        floats: on 39 points numpy's per-call cost, high when its code is not in cache,
        outweighs the loop.
        """
        c, s = math.cos(support[2]), math.sin(support[2])
        side = self._outward[0] * -s + self._outward[1] * c  # +1 left swing foot, -1 right
        rx0, ry0 = self.start[0] - support[0], self.start[1] - support[1]
        rx1, ry1 = self.end[0] - support[0], self.end[1] - support[1]
        u0, v0 = c * rx0 + s * ry0, side * (c * ry0 - s * rx0)
        u1, v1 = c * rx1 + s * ry1, side * (c * ry1 - s * rx1)
        psi0, dyaw = side * (self.start[2] - support[2]), side * self._dyaw
        psi1 = psi0 + dyaw
        hl, hw = 0.5 * length, 0.5 * width
        du, dv = u1 - u0, v1 - v0
        if max(abs(psi0), abs(psi1)) <= math.atan2(hl, hw):
            least = max(
                lateral_clearance(psi0, length, width, separation),
                lateral_clearance(psi1, length, width, separation),
            )
            if min(v0 + _INNER_S_FIRST * dv, v0 + _INNER_S_LAST * dv) >= least + DETOUR_MARGIN:
                return None
        active: dict[int, tuple[float, float, float, float]] = {}
        short = False
        for k, (s_k, bump, need) in enumerate(_checks(separation)):
            psi, v = psi0 + s_k * dyaw, v0 + s_k * dv
            if v - hl * abs(psi) - width >= need:  # |sin psi| <= |psi|, |cos psi| <= 1
                continue
            cp, sp = math.cos(psi), math.sin(psi)
            acp, asp = abs(cp), abs(sp)
            across = hl * asp + hw * (1.0 + acp)
            if v - across >= need:
                continue
            u = u0 + s_k * du
            along = hl * (1.0 + acp) + hw * asp
            p0, p1 = cp * u + sp * v, cp * v - sp * u
            # The swing sole's axes, then the support's; rate: (axis . outward) sign(p).
            g0, g1, g2 = abs(p0) - along, abs(p1) - across, abs(u) - along
            low = max(g0, g1, g2, abs(v) - across)
            if low == g0:
                rate = sp if p0 >= 0.0 else -sp
            elif low == g1:
                rate = cp if p1 >= 0.0 else -cp
            else:
                rate = 0.0 if low == g2 else math.copysign(1.0, v)
            if low < need or rate < 0.0:
                active[k] = (low, bump * rate, bump, need)
                short = short or low < need
        return active if short else None

    @property
    def detour(self) -> float:
        """Amplitude [m] of the outward detour (0 for a straight path)."""
        self._fitted()
        return self._detour

    def pose(self, t: float) -> tuple[float, float, float, float]:
        """(x, y, yaw, height above ground) at pattern time t (clamped to the phase)."""
        self._fitted()
        tau = min(max((t - self.t0) / self.duration, 0.0), 1.0)
        x, y, yaw = self._horizontal(tau)
        return x, y, yaw, self.height * _bump(tau)
