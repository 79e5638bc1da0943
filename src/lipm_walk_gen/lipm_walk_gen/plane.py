"""The constraint plane of the 3D-LIPM (paper eq. 3-12).

The CoM moves on z = k_x x + k_y y + z_c (eq. 3), so z'' = k_x x'' + k_y y'' (eq. 4). Putting
this into the pendulum equations (1)-(2) couples the axes through the term x y'' - x'' y
(eq. 5-6); requiring the ankle inputs to produce no yaw moment, u_r x + u_p y = 0 (eq. 12),
removes it (eq. 11), leaving x'' = (g / z_c) x + u_p / (m z_c) and the same for y (eq. 9-10):
the horizontal motion is exactly that of the flat case, and only z_c matters. The generator
therefore plans everything horizontally and lifts it here: the CoM onto the constraint plane,
footholds and the ZMP onto the parallel ground plane z = k_x x + k_y y through the start point,
soles tilted to that ground (the body stays upright).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

from lipm_walk_gen.rotation import Quaternion, multiply, yaw_quaternion


@dataclass(frozen=True)
class ConstraintPlane:
    """z = k_x x + k_y y + z_c for the CoM; the ground is the same plane without z_c."""

    k_x: float
    k_y: float
    z_c: float

    def ground(self, x: float, y: float) -> float:
        """Ground height under (x, y)."""
        return self.k_x * x + self.k_y * y

    def com_height(self, x: float, y: float) -> float:
        """Eq. 3."""
        return self.k_x * x + self.k_y * y + self.z_c

    def rate(self, vx: float, vy: float) -> float:
        """Vertical rate of a point moving on the plane (eq. 3 differentiated; eq. 4 likewise)."""
        return self.k_x * vx + self.k_y * vy

    @cached_property
    def tilt(self) -> Quaternion:
        """The smallest rotation taking z up to the ground normal (-k_x, -k_y, 1)/norm."""
        norm = math.sqrt(self.k_x**2 + self.k_y**2 + 1.0)
        angle = math.acos(1.0 / norm)
        axis_norm = math.hypot(self.k_x, self.k_y)
        if axis_norm == 0.0:
            return 0.0, 0.0, 0.0, 1.0
        s = math.sin(0.5 * angle) / axis_norm
        return self.k_y * s, -self.k_x * s, 0.0, math.cos(0.5 * angle)

    def sole_quaternion(self, yaw: float) -> Quaternion:
        """Orientation of a sole lying on the ground with heading ``yaw``."""
        return multiply(self.tilt, yaw_quaternion(yaw))
