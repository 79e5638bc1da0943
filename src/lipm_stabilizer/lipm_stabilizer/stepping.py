"""Push recovery by stepping: the swing foot lands where the measured capture point went.

The ankle (body inclination control) and the torso (ZMP feedback) can move the ZMP only inside
the support foot; a push that carries the capture point beyond it needs a new foothold. The
law, in three parts.

1. Capture-point error from the IMU. The robot tipping about its support as a rigid body by
   the tilt r (``tilt_of``: rotation vector taking the desired body z axis onto the measured
   one; +y = leaning toward +x) carries its CoM by r x (0, 0, h) = h (r_y, -r_x), h the CoM
   height above the ZMP, at the rate h (r_y_dot, -r_x_dot) (the IMU's angular velocity). The
   divergent component of the LIPM (the capture point) xi = c + c_dot / omega, omega =
   sqrt(g / h), is therefore off the plan's by

       e = h (r_y, -r_x) + (h / omega) (r_y_dot, -r_x_dot).

   Leaning toward +y (r_x < 0) or tipping that way (r_x_dot < 0) gives e_y > 0: the capture
   point is left of the plan's.
2. Landing offset goal of the swing foot, lateral only: with n the support sole's lateral
   axis pointing toward the swing foot's side (n = (-sin yaw, cos yaw) for a left swing foot,
   its opposite for a right one) and e_n = e . n,
       g = min(K (e_n - d), L) n  if e_n > d,  else g = 0,
   L the bound on the offset, d a dead zone (the everyday sway of a walk, about 1 cm, does not
   move footholds). Only outward offsets: the legs never cross, and the foot's lateral distance
   from the support sole never falls below the plan's, which keeps the walk generator's minimum
   separation (a push toward the support side is caught by the next step, the other foot's,
   whose outward side it is). K = 1 puts the foot where the plan's foothold would be, seen from
   the pushed capture point; K > 1 also covers the part of the push the rigid-body estimate
   misses (joint compliance). The sagittal component is not used: measured in simulation,
   moving the swing foot back and forth makes the trunk pitch with the swing leg's reaction,
   which the IMU reads as a capture-point error, and the loop oscillated (a lateral push
   survived less with it, filtered or not).
3. Offset dynamics, per foot. A foot's offset o moves only while that foot swings (the plan
   says single support on the other foot and the foot's own measured load is below
   ``min_contact_force``, or no load is measured): critically damped toward the goal,
       o_ddot = w^2 (g - o) - 2 w o_dot,
   so it starts at rest at lift-off and follows a growing error smoothly. On contact o is held
   (o_dot = 0) through the landing and that foot's whole support phase; in its next swing the
   goal (zero once the error is back inside the dead zone) takes it back to the plan. Without
   IMU data the goal is zero: offsets return to the plan in the next swings.

What the generator's reference (which does not know the shift) is made to do. The walk is
moved under the robot by the offsets of the feet that carry it: the reference ZMP and the
contact wrenches by ``zmp_shift`` = s_L o_L + s_R o_R (s the feed-forward's load shares: all
on the support foot in single support, the ZMP's position between the soles in double
support), so the planned ZMP stays at the same place in the shifted foot; the CoM target by
``com_shift`` = c_L o_L + c_R o_R, with c_L the CoM reference's position along the segment
right sole -> left sole (clipped to [0, 1]), continuous in time (the ZMP's share jumps in
double support, the CoM's does not), so the CoM shares each foot's offset as it shares the
span between them: it drifts with the pushed capture point while the displaced foot swings
out and settles between the feet it actually stands on.
"""

from __future__ import annotations

import math

import numpy as np

from lipm_common.sides import SIDES, Side, Support

from .feedforward import left_share


def capture_point_error(
    tilt: np.ndarray, tilt_rate: np.ndarray, height: float, gravity: float
) -> np.ndarray:
    """e = h (r_y, -r_x) + (h / omega) (r_y_dot, -r_x_dot), omega = sqrt(g / h) [m]."""
    omega = math.sqrt(gravity / height)
    return height * np.array(
        (tilt[1] + tilt_rate[1] / omega, -(tilt[0] + tilt_rate[0] / omega))
    )


def landing_goal(
    error: np.ndarray,
    gain: float,
    deadband: float,
    limit: float,
    outward: np.ndarray,
) -> np.ndarray:
    """Offset goal of the swing foot (world x, y) for the capture-point error ``error``;
    ``outward`` is the support foot's unit lateral axis pointing toward the swing foot's side.
    Along ``outward`` only, never inward, at most ``limit`` long."""
    lateral = float(error @ outward)
    if lateral <= deadband:  # inside the dead zone, or toward the support foot
        return np.zeros(2)
    return min(gain * (lateral - deadband), limit) * outward


class StepAdjustment:
    """Landing offsets of both feet (world x, y), moved only while a foot swings."""

    def __init__(
        self, gain: float, deadband: float, limit: float, frequency: float, gravity: float
    ) -> None:
        self._gain, self._deadband, self._limit = gain, deadband, limit
        self._w, self._g = frequency, gravity
        self.offset = {s: np.zeros(2) for s in SIDES}
        self.velocity = {s: np.zeros(2) for s in SIDES}
        self.error = np.zeros(2)  # last capture-point error estimate
        self._active = False  # any offset or velocity non-zero (they change only in update)

    @property
    def enabled(self) -> bool:
        return self._gain > 0.0 and self._limit > 0.0

    def active(self) -> bool:
        """Any foot off its planned position (or on its way)."""
        return self._active

    def update(
        self,
        support: Support,
        tilt: np.ndarray | None,
        tilt_rate: np.ndarray | None,
        height: float,
        support_yaw: float,
        loaded: dict[Side, bool],
        dt: float,
    ) -> dict[Side, np.ndarray]:
        """Advance one tick. ``support`` is the plan's;
        ``support_yaw`` the support sole's heading; ``loaded[side]`` whether that foot's
        measured vertical force is at least ``min_contact_force`` (False when not measured)."""
        if not self.enabled:
            return self.offset
        sensed = tilt is not None and tilt_rate is not None
        if tilt is not None and tilt_rate is not None:
            self.error = capture_point_error(tilt, tilt_rate, height, self._g)
        elif not self.active():
            return self.offset
        w = self._w
        swing = support.swing
        # new dicts, never changed in place: a copy of this object keeps its state
        offset, velocity = dict(self.offset), dict(self.velocity)
        for side in SIDES:
            swinging = side is swing and not loaded.get(side, False)
            if not swinging:
                velocity[side] = np.zeros(2)  # in contact: held where it is
                continue
            goal = np.zeros(2)
            if sensed:
                outward = side.sign * np.array((-math.sin(support_yaw), math.cos(support_yaw)))
                goal = landing_goal(self.error, self._gain, self._deadband, self._limit, outward)
            o, v = offset[side], velocity[side]
            v = v + (w * w * (goal - o) - 2.0 * w * v) * dt
            velocity[side], offset[side] = v, o + v * dt
        self.offset, self.velocity = offset, velocity
        self._active = any(self.offset[s].any() or self.velocity[s].any() for s in SIDES)
        return self.offset

    def shifts(
        self,
        shares: tuple[float, float],
        com: np.ndarray,
        left: np.ndarray,
        right: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(zmp_shift, com_shift), world x, y: the offsets weighted by the load ``shares``
        (left, right) and by the CoM's position along the planned soles' segment."""
        o_l, o_r = self.offset[Side.LEFT], self.offset[Side.RIGHT]
        c = left_share(com, left, right)
        return shares[0] * o_l + shares[1] * o_r, c * o_l + (1.0 - c) * o_r
