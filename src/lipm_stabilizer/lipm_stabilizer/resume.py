"""Carrying on from the last posture when the walk targets broke off: a walk generator that
restarted, a gap longer than ``max_target_gap``, a stamp going back, a failed tick.

Followed at once, the new target would be chased by the IK at the joints' velocity limits, and
the finite differences of that chase saturate the feed-forward efforts. Instead the task
targets (both soles, the CoM, the body orientation) move from where the last output put them to
the live targets along a minimum-jerk blend s(u) = 10u^3 - 15u^4 + 6u^5, u = (t - t_0) / T:
p = p_0 + s (p(t) - p_0) for positions, R = R_0 exp(s log(R_0' R(t))) for rotations. The live
targets keep moving meanwhile and the blend ends on them. T is the shortest blend whose peak
speed over the displacement at the start (15/8 of the mean speed: the peak of s') stays at
``speed`` and ``angular_speed``, and at least ``min_duration``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

PEAK = 15.0 / 8.0
"""Peak of ds/du of the minimum-jerk blend."""


class Tasks(NamedTuple):
    """The IK's targets of one tick."""

    left: pin.SE3
    right: pin.SE3
    com: np.ndarray
    base_rotation: np.ndarray


def min_jerk(u: float) -> float:
    """s(u) = 10u^3 - 15u^4 + 6u^5: 0 to 1 with zero velocity and acceleration at both ends."""
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(pin.log3(a.T @ b)))


def _toward(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    return a @ pin.exp3(s * pin.log3(a.T @ b))


class Blend:
    """From a posture's targets to the live ones; inactive until ``start``, and once ended."""

    def __init__(self, speed: float, angular_speed: float, min_duration: float) -> None:
        self._speed, self._angular_speed, self._min = speed, angular_speed, min_duration
        self._from: Tasks | None = None
        self._t0 = self._duration = 0.0

    @property
    def active(self) -> bool:
        return self._from is not None

    def state(self) -> tuple[Tasks | None, float, float]:
        return self._from, self._t0, self._duration

    def restore(self, state: tuple[Tasks | None, float, float]) -> None:
        self._from, self._t0, self._duration = state

    def start(self, t0: float, posture: Tasks, live: Tasks) -> float:
        """Begin at ``t0`` from ``posture``; returns the blend's duration."""
        distance = max(
            float(np.linalg.norm(posture.left.translation - live.left.translation)),
            float(np.linalg.norm(posture.right.translation - live.right.translation)),
            float(np.linalg.norm(posture.com - live.com)),
        )
        angle = max(
            _angle(posture.left.rotation, live.left.rotation),
            _angle(posture.right.rotation, live.right.rotation),
            _angle(posture.base_rotation, live.base_rotation),
        )
        self._duration = max(
            self._min, PEAK * distance / self._speed, PEAK * angle / self._angular_speed
        )
        self._t0 = t0
        self._from = posture if self._duration > 0.0 else None
        return self._duration

    def apply(self, t: float, live: Tasks) -> Tasks:
        """The targets at ``t``: ``live`` itself once the blend has ended."""
        start = self._from
        if start is None:
            return live
        u = (t - self._t0) / self._duration
        if u >= 1.0:
            self._from = None
            return live
        s = min_jerk(max(u, 0.0))
        feet = []
        for a, b in ((start.left, live.left), (start.right, live.right)):
            position = a.translation + s * (b.translation - a.translation)
            feet.append(pin.SE3(_toward(a.rotation, b.rotation, s), position))
        return Tasks(
            feet[0],
            feet[1],
            start.com + s * (live.com - start.com),
            _toward(start.base_rotation, live.base_rotation, s),
        )
