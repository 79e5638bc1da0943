"""Walking targets for the stabilizer tests and benchmark: synthetic ones, and the paper's walk.

The synthetic walk is independent of the walk generator, so that the stabilizer's tests do not
test it through the generator's choices: LIPM-consistent by construction (ZMP = c - c_ddot /
omega^2 exactly), the CoM follows the midpoint of the feet smoothly and sways sideways toward
the support foot; swing soles travel on smooth arcs; steps of 0.8 s (0.7 s single + 0.1 s
double support). It can also ask for what the generator never gives (an unreachable stride).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.interpolate import CubicSpline

from lipm_stabilizer.walk_target import Target
from lipm_walk_gen.params import WalkParams

GRAVITY = float(np.linalg.norm(pin.Model().gravity.linear))  # the robot model's, as the stabilizer
DT = 0.005


@dataclass(frozen=True)
class Step:
    stride: float  # displacement of the walking frame along its x axis [m]
    turn: float  # rotation of the walking frame [rad], counter-clockwise positive


def paper_like_steps() -> list[Step]:
    """19 steps like the paper's experiment (3 forward, 8 turning right, then backward, the last
    one shorter) and two steps in place to stop."""
    forward = [Step(0.25, 0.0)] * 3
    turning = [Step(0.15, -0.34)] * 8
    backward = [Step(-0.25, 0.0)] * 6 + [Step(-0.125, 0.0)]
    return forward + turning + [Step(0.0, 0.0)] + backward + [Step(0.0, 0.0)] * 2


def _smooth(s: np.ndarray | float) -> np.ndarray | float:
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s * s)


def _yaw_quat(yaw: float) -> np.ndarray:
    return np.array([0.0, 0.0, np.sin(yaw / 2.0), np.cos(yaw / 2.0)])


class SyntheticWalk:
    """Targets at 200 Hz for a sequence of steps, starting and ending in double support."""

    def __init__(
        self,
        steps: Sequence[Step],
        *,
        step_time: float = 0.8,
        double_time: float = 0.1,
        com_height: float = 0.85,
        step_width: float = 0.17,
        swing_height: float = 0.05,
        sway: float = 0.025,
        rest: float = 0.8,
    ) -> None:
        self.T, self.Tdbl, self.zc, self.sway, self.rest = (
            step_time,
            double_time,
            com_height,
            sway,
            rest,
        )
        self.h = swing_height
        self.omega2 = GRAVITY / com_height
        # walking frames (x, y, yaw); footholds alternate starting with the right foot swinging
        frames = [np.zeros(3)]
        for st in steps:
            x, y, yaw = frames[-1]
            yaw2 = yaw + st.turn
            frames.append(
                np.array([x + st.stride * np.cos(yaw2), y + st.stride * np.sin(yaw2), yaw2])
            )
        self.frames = frames
        half = step_width / 2.0

        def place(frame: np.ndarray, side: int) -> np.ndarray:  # side +1 left, -1 right
            x, y, yaw = frame
            return np.array([x - side * half * np.sin(yaw), y + side * half * np.cos(yaw), yaw])

        # footholds per side after k steps; step k swings right if k even
        self.left = [place(frames[0], 1)]
        self.right = [place(frames[0], -1)]
        for k in range(1, len(frames)):
            if k % 2 == 1:
                self.right.append(place(frames[k], -1))
                self.left.append(self.left[-1])
            else:
                self.left.append(place(frames[k], 1))
                self.right.append(self.right[-1])
        self.n = len(steps)
        self.duration = rest + self.n * step_time + rest
        # the CoM's path: a C2 spline through the feet's midpoints at the step boundaries
        knots = [0.0] + [rest + k * step_time for k in range(self.n + 1)] + [self.duration]
        mids = [0.5 * (lf + rf) for lf, rf in zip(self.left, self.right, strict=True)]
        self._mid = CubicSpline(knots, [mids[0], *mids, mids[-1]], bc_type="clamped")

    # ---- continuous-time pattern ------------------------------------------------------------
    def _step_of(self, t: float) -> tuple[int, float]:
        """Step index (-1 before, n after) and the time into it."""
        u = t - self.rest
        if u < 0.0:
            return -1, u
        k = int(np.floor(u / self.T + 1e-9))  # sample times land on step boundaries
        return (k, u - k * self.T) if k < self.n else (self.n, u - self.n * self.T)

    def _feet(self, t: float) -> tuple[np.ndarray, np.ndarray, float]:
        """Left and right (x, y, z, yaw) and the swing progress (nan in double support)."""
        k, tau = self._step_of(t)
        if k < 0 or k >= self.n:
            idx = 0 if k < 0 else self.n
            return (
                np.append(self.left[idx][:2], [0.0, self.left[idx][2]]),
                np.append(self.right[idx][:2], [0.0, self.right[idx][2]]),
                float("nan"),
            )
        s = (tau - self.Tdbl) / (self.T - self.Tdbl)
        out = []
        for feet in (self.left, self.right):
            a, b = feet[k], feet[k + 1]
            if np.allclose(a, b):
                out.append(np.append(a[:2], [0.0, a[2]]))
                continue
            w = _smooth(s)
            xy = a[:2] + (b[:2] - a[:2]) * w
            z = self.h * 16.0 * np.clip(s, 0, 1) ** 2 * (1 - np.clip(s, 0, 1)) ** 2
            out.append(np.array([xy[0], xy[1], z, a[2] + (b[2] - a[2]) * w]))
        return out[0], out[1], (s if 0.0 <= s <= 1.0 else float("nan"))

    def _com(self, t: float) -> np.ndarray:
        mid = self._mid(t)
        yaw = mid[2]
        # sideways sway toward the support foot (left supports when the right swings: even k)
        u = t - self.rest
        envelope = _smooth(u / self.T) * _smooth((self.n * self.T - u) / self.T)
        lateral = self.sway * envelope * np.sin(np.pi * u / self.T)
        return np.array([mid[0] - lateral * np.sin(yaw), mid[1] + lateral * np.cos(yaw), self.zc])

    def support(self, t: float) -> int:
        k, tau = self._step_of(t)
        if k < 0 or k >= self.n or tau < self.Tdbl:
            return 0
        return 1 if k % 2 == 0 else 2

    def target(self, t: float) -> Target:
        h = 1e-4
        c = self._com(t)
        cv = (self._com(t + h) - self._com(t - h)) / (2 * h)
        ca = (self._com(t + h) - 2 * c + self._com(t - h)) / (h * h)
        zmp = c - ca / self.omega2
        zmp[2] = 0.0
        left, right, _ = self._feet(t)
        base_yaw = 0.5 * (left[3] + right[3])
        return Target.of_values(t, self.support(t), [
            *c, *cv, *ca, *zmp, *left[:3], *_yaw_quat(left[3]), *right[:3],
            *_yaw_quat(right[3]), *_yaw_quat(base_yaw),
        ])

    def targets(self) -> list[Target]:
        return [self.target(k * DT) for k in range(round(self.duration / DT) + 1)]


def paper_experiment_targets() -> list[Target]:
    """The paper's experiment (section 4.3, 19 steps) from the walk generator core."""
    from lipm_walk_gen.generator import WalkGenerator
    from lipm_walk_gen.scenarios import (
        PAPER_STEPS,
        STOP_STEPS,
        paper_experiment_commands,
        run,
        walk_duration,
    )

    params = WalkParams.from_values({})
    samples = run(
        WalkGenerator(params),
        paper_experiment_commands(params),
        walk_duration(params, len(PAPER_STEPS) + STOP_STEPS),
    )
    return [Target.of_sample(s) for s in samples]
