"""The joint servo (paper 4.2, "motor servo"): tau = kp (q_d - q) + kd (v_d - v) + tau_ff.

Commands arrive every few milliseconds (the stabilizer's 200 Hz JointState: position, velocity,
feed-forward effort, stamped with the instant they describe); the servo runs every simulation
step. Between the stamps of the last two commands the targets are interpolated linearly; past
the newest stamp the position target moves on at the newest velocity for at most
``max_extrapolation`` and then holds (velocity target zero), so a command stream that stops
leaves the robot holding its last posture. Before the first command the servo holds the posture
given to ``hold``; when commands start (or resume after a gap longer than
``max_extrapolation``) the targets blend from what was held to the commanded ones over
``blend_time`` (smoothstep), so the first command does not jerk the robot. Torques are clipped
to the effort limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Targets = tuple[np.ndarray, np.ndarray, np.ndarray]

@dataclass(frozen=True)
class JointCommand:
    """Targets for every actuated joint, in the simulator's joint order."""

    stamp: float
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray


class JointServo:
    """PD + feed-forward per joint with interpolated targets."""

    def __init__(
        self,
        kp: np.ndarray,
        kd: np.ndarray,
        effort_limit: np.ndarray,
        max_extrapolation: float,
        blend_time: float,
    ) -> None:
        self.kp, self.kd = np.asarray(kp, float), np.asarray(kd, float)
        self._limit = np.asarray(effort_limit, float)
        self._max_extrapolation = max_extrapolation
        self._blend_time = blend_time
        self._low = -self._limit
        zero = np.zeros_like(self._limit)
        self._held: Targets = (zero, zero, zero)
        self._blend_start = -np.inf
        self._prev: JointCommand | None = None
        self._last: JointCommand | None = None
        self._delta: Targets | None = None  # last - prev of (q, v, tau): the interpolation's
        self._hold_q = zero  # position target once the extrapolation has ended
        # buffers of ``torque``, which runs every physics step
        self._out: Targets = (zero.copy(), zero.copy(), zero.copy())
        self._position, self._velocity = zero.copy(), zero.copy()

    def hold(self, q: np.ndarray) -> None:
        """Hold posture ``q`` (no feed-forward) until commands arrive; forget any stream."""
        self._held = (np.asarray(q, float).copy(), np.zeros_like(q), np.zeros_like(q))
        self._prev = self._last = None
        self._delta = None
        self._blend_start = -np.inf

    def command(self, cmd: JointCommand) -> None:
        """Take a new command (an older one replaces nothing; one for the same instant, as in a
        burst that arrived between two simulation steps, replaces the last: the newest wins)."""
        last = self._last
        if last is not None and cmd.stamp < last.stamp:
            return
        if last is not None and cmd.stamp == last.stamp:
            self._take(self._prev, cmd)
            return
        if last is None or cmd.stamp - last.stamp > self._max_extrapolation:
            self._held = self.targets(cmd.stamp)
            self._blend_start = cmd.stamp
            last = None
        self._take(last, cmd)

    def _take(self, prev: JointCommand | None, last: JointCommand) -> None:
        """The stream's last two commands, and what every step's targets need of them."""
        self._prev, self._last = prev, last
        self._delta = None if prev is None else (
            last.q - prev.q, last.v - prev.v, last.tau - prev.tau)
        self._hold_q = last.q + self._max_extrapolation * last.v

    def targets(self, t: float) -> Targets:
        """(q_d, v_d, tau_ff) at time ``t``."""
        if self._last is None:
            return self._held
        stream = self._stream(t)
        w = (t - self._blend_start) / self._blend_time if self._blend_time > 0.0 else 1.0
        if w >= 1.0:
            return stream
        w = max(w, 0.0)
        w = w * w * (3.0 - 2.0 * w)
        (q0, v0, tau0), (q1, v1, tau1) = self._held, stream
        return q0 + w * (q1 - q0), v0 + w * (v1 - v0), tau0 + w * (tau1 - tau0)

    def _stream(self, t: float, out: Targets | None = None) -> Targets:
        """The stream's targets at ``t``; those computed go into ``out`` if given (the
        others are the newest command's own arrays: not to be written to)."""
        last, prev = self._last, self._prev
        assert last is not None
        if prev is not None and t < last.stamp:
            assert self._delta is not None
            u = min(max((t - prev.stamp) / (last.stamp - prev.stamp), 0.0), 1.0)
            dq, dv, dtau = self._delta
            if out is None:
                return prev.q + u * dq, prev.v + u * dv, prev.tau + u * dtau
            for a, d, o in zip((prev.q, prev.v, prev.tau), self._delta, out, strict=True):
                np.multiply(d, u, out=o)
                o += a
            return out
        ahead = max(t - last.stamp, 0.0)
        if ahead > self._max_extrapolation:
            zero = np.zeros_like(last.v) if out is None else _zero(out[1])
            return self._hold_q, zero, last.tau
        if out is None:
            return last.q + ahead * last.v, last.v, last.tau
        q_d = np.multiply(last.v, ahead, out=out[0])
        q_d += last.q
        return q_d, last.v, last.tau

    def torque(
        self, t: float, q: np.ndarray, v: np.ndarray, out: np.ndarray | None = None
    ) -> np.ndarray:
        """Joint torques for the measured (q, v) at ``t`` (into ``out`` if given)."""
        w = (t - self._blend_start) / self._blend_time if self._blend_time > 0.0 else 1.0
        if self._last is None or w < 1.0:
            q_d, v_d, tau_ff = self.targets(t)
        else:  # the stream alone (no blend): the same arithmetic, without new arrays
            q_d, v_d, tau_ff = self._stream(t, self._out)
        position, velocity = self._position, self._velocity
        np.subtract(q_d, q, out=position)
        position *= self.kp
        np.subtract(v_d, v, out=velocity)
        velocity *= self.kd
        position += velocity
        position += tau_ff
        np.maximum(position, self._low, out=position)
        return np.minimum(position, self._limit, out=out)


def _zero(a: np.ndarray) -> np.ndarray:
    a.fill(0.0)
    return a
