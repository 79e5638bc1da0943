"""The paper's two stabilizer loops (4.2), free of any robot model.

Body inclination control: the soles in contact are rotated about the reference ZMP by a
correction that follows K x tilt (+ K_d x tilt rate) through a first-order lag and is clipped;
rotating the ground under the robot by +theta is, for the legs, the body leaning by -theta, so
the correction opposes the measured tilt like an inverted pendulum pushed back upright.

ZMP feedback: the horizontal torso (CoM target) offset dx is a second-order state driven by
an estimate of the CoM error, u = dx_ddot = -k1 e_x - k2 dx_dot - k0 dx: poles of the tracking
error at s^2 + k2 s + k1 (k1 = w^2, k2 = 2 zeta w), a leak k0 = leak k1 that brings dx back to
zero. The real CoM is the commanded one (x_ref + dx) plus a disturbance delta, e_x = dx + delta,
and delta is estimated from two measurements that are good in different frequency bands:
- the body tilt r (IMU): the commanded posture rotated about the support by r puts the CoM at
  r x (0, 0, h), i.e. delta_tilt = h (r_y, -r_x); immediate, but blind to a CoM that is off
  while the body stays upright;
- the ZMP: from p = x - x_ddot / omega^2, a CoM off by delta moves the measured ZMP by
  delta - delta_ddot / omega^2 away from the ZMP the commanded motion produces, which is the
  ZMP of the feed-forward's contact wrenches (whole body, with dx and u in it), not the LIPM
  reference: their difference is the swing leg's and the trunk's dynamics the robot realises
  on purpose (periodic with the stride). e_p = p_measured - p_feedforward
  estimates delta at low frequency (there the delta_ddot term vanishes).
delta = delta_tilt + b, where b follows e_p - delta_tilt through a first-order lag of time
constant T (a complementary filter: the ZMP above 1 / T is left to the tilt). Signs: leaning or
a ZMP ahead (+x) means the CoM is ahead, so u < 0 moves the torso back. A constant ZMP offset
delta (no tilt) is reduced to delta leak / (1 + leak). Without a measurement the estimate keeps
dx (and b leaks to zero), so the offset returns to zero along the same stable dynamics.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .vec3 import Vec, cross


@dataclass(frozen=True)
class WorldWrench:
    """One foot's measured wrench in world axes: force, moment about the world origin, and the
    height of that foot's sole (the ground under it)."""

    force: Vec
    moment: Vec
    ground_height: float


def zmp_from_wrenches(wrenches: Sequence[WorldWrench], min_force: float) -> np.ndarray | None:
    """Centre of pressure on the ground of the summed wrenches (single or double support).

    The ground height is the force-weighted sole height. None when the total vertical force is
    below ``min_force`` (no contact to speak of).
    """
    fx = fy = fz = mx = my = 0.0
    for w in wrenches:
        f, m = w.force, w.moment
        fx, fy, fz, mx, my = fx + f[0], fy + f[1], fz + f[2], mx + m[0], my + m[1]
    if fz < min_force:
        return None
    weights = np.array([max(w.force[2], 0.0) for w in wrenches])
    z = float(weights @ np.array([w.ground_height for w in wrenches]) / weights.sum())
    # moment about (px, py, z) has no horizontal part:
    # M_x - (py F_z - z F_y) = 0,  M_y - (z F_x - px F_z) = 0
    return np.array(((z * fx - my) / fz, (mx + z * fy) / fz, z))


def tilt_of(measured: np.ndarray, desired: np.ndarray) -> np.ndarray:
    """Horizontal rotation vector (world x, y) that takes the desired body z axis onto the
    measured one: +y = leaning forward (toward +x), +x = leaning toward -y."""
    zd, zm = desired[:, 2].tolist(), measured[:, 2].tolist()
    ax, ay, az = cross(zd, zm)
    s = math.sqrt(ax * ax + ay * ay + az * az)
    if s < 1e-15:
        return np.zeros(2)
    scale = math.atan2(s, zd[0] * zm[0] + zd[1] * zm[1] + zd[2] * zm[2]) / s
    return np.array((ax * scale, ay * scale))


class InclinationControl:
    """theta follows target = K tilt + K_d tilt_rate with time constant T, |theta_i| <= limit.

    T d(theta)/dt = target - theta: with no IMU data the target is zero and theta leaks away.
    """

    def __init__(self, gain: float, rate_gain: float, time_constant: float, limit: float):
        self._k, self._kd, self._T, self._limit = gain, rate_gain, time_constant, limit
        self.theta = np.zeros(2)
        self._zero = True  # theta is zero (it changes only in update)

    def update(
        self, tilt: np.ndarray | None, tilt_rate: np.ndarray | None, dt: float
    ) -> np.ndarray:
        if tilt is None or tilt_rate is None:
            if self._zero:
                return self.theta
            target = np.zeros(2)
        else:
            target = self._k * tilt + self._kd * tilt_rate
        theta = self.theta + (target - self.theta) * (1.0 - np.exp(-dt / self._T))
        self.theta = np.clip(theta, -self._limit, self._limit)
        self._zero = not self.theta.any()
        return self.theta


class ZmpFeedback:
    """Horizontal torso offset from the estimated LIPM tracking error, per world axis (x, y)."""

    def __init__(
        self, frequency: float, damping: float, leak: float, limit: float, time_constant: float
    ):
        self._k1 = frequency**2
        self._k2 = 2.0 * damping * frequency
        self._k0 = leak * self._k1
        self._limit = limit
        self._T = time_constant
        self.offset = np.zeros(2)  # dx
        self.velocity = np.zeros(2)  # dx_dot
        self.acceleration = np.zeros(2)  # u = dx_ddot of the last tick
        self.bias = np.zeros(2)  # b: CoM error the ZMP shows and the tilt does not
        self.idle = True  # offset, velocity and bias zero (they change only in update)

    def update(
        self, zmp_error: np.ndarray | None, tilt: np.ndarray | None, height: float, dt: float
    ) -> np.ndarray:
        """Advance one tick; ``zmp_error`` = measured - feed-forward ZMP (x, y) and ``tilt``
        the body's (``tilt_of``, world x, y), each None when not measured; ``height`` of the
        CoM above the ZMP."""
        if zmp_error is None and tilt is None and self.idle:
            return self.offset
        # the commanded posture rotated about the support by the tilt: CoM moved by r x (0, 0, h)
        lean = np.zeros(2) if tilt is None else height * np.array([tilt[1], -tilt[0]])
        seen = lean if zmp_error is None else zmp_error
        self.bias = self.bias + (seen - lean - self.bias) * (1.0 - np.exp(-dt / self._T))
        com_error = self.offset + lean + self.bias
        u = -self._k1 * com_error - self._k2 * self.velocity - self._k0 * self.offset
        velocity = self.velocity + u * dt
        offset = self.offset + velocity * dt
        beyond = np.abs(offset) > self._limit
        if beyond.any():  # saturate: stop there, without winding up
            offset = np.clip(offset, -self._limit, self._limit)
            velocity = np.where(beyond, 0.0, velocity)
            u = np.where(beyond, 0.0, u)
        self.acceleration, self.velocity, self.offset = u, velocity, offset
        self.idle = not (offset.any() or velocity.any() or self.bias.any())
        return self.offset
