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
"""

from __future__ import annotations

import math

import numpy as np

from lipm_walk_gen.footprint import rectangle_distance, separation_lower_bound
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


class SwingTrajectory:
    """The swing foot from ``start`` to ``end`` over [t0, t0 + duration] beside ``support``."""

    __slots__ = ("_detour", "_dyaw", "_outward", "duration", "end", "height", "start", "t0")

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
        self._fit_detour(support, foot)

    def _horizontal[T: (float, np.ndarray)](self, tau: T) -> tuple[T, T, T]:
        s, b = _blend(tau), self._detour * _bump(tau)
        x = self.start[0] + s * (self.end[0] - self.start[0]) + b * self._outward[0]
        y = self.start[1] + s * (self.end[1] - self.start[1]) + b * self._outward[1]
        return x, y, self.start[2] + s * self._dyaw

    def _fit_detour(self, support: Pose2, foot: tuple[float, float, float]) -> None:
        """Grow the detour until every inner check point keeps the separation."""
        length, width, separation = foot
        sup_xy, sup_yaw = np.array(support[:2]), np.array(support[2])
        bump = _bump(_CHECKS)
        inner = bump > 1e-3
        x, y, yaw = self._horizontal(_CHECKS)
        bound = separation_lower_bound(np.stack([x, y], -1), yaw, sup_xy, support[2], length,
                                       width)
        if np.all(bound[inner] >= separation + DETOUR_MARGIN * bump[inner]):
            return
        for _ in range(4):
            x, y, yaw = self._horizontal(_CHECKS)
            gap = rectangle_distance(np.stack([x, y], -1), yaw, sup_xy, sup_yaw, length, width)
            deficit = separation + DETOUR_MARGIN * bump[inner] - gap[inner]
            if not np.any(deficit > 0.0):
                return
            self._detour += float(np.max(np.maximum(deficit, 0.0) / bump[inner]))

    @property
    def detour(self) -> float:
        """Amplitude [m] of the outward detour (0 for a straight path)."""
        return self._detour

    def pose(self, t: float) -> tuple[float, float, float, float]:
        """(x, y, yaw, height above ground) at pattern time t (clamped to the phase)."""
        tau = min(max((t - self.t0) / self.duration, 0.0), 1.0)
        x, y, yaw = self._horizontal(tau)
        return x, y, yaw, self.height * _bump(tau)
