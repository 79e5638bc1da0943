"""The frames the stabilizer puts on /tf (REP-105, REP-120): odom -> base_link is the commanded
floating base, base_link -> base_footprint the robot's place on the floor.

REP-120 puts base_footprint on the floor the supporting leg rests on, z = min(l_sole_z,
r_sole_z), under the base and turned with it about the vertical only, so that a planner reading
it sees a pose on the ground whatever the body's lean.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin


def heading(quat_xyzw: np.ndarray) -> float:
    """Yaw of the x axis of a unit quaternion x, y, z, w, projected on the ground."""
    x, y, z, w = quat_xyzw.tolist()
    return math.atan2(2.0 * (x * y + z * w), 1.0 - 2.0 * (y * y + z * z))


def base_pose(position: np.ndarray, orientation: np.ndarray) -> pin.SE3:
    """The base as an SE3 of odom from a position and a unit quaternion x, y, z, w."""
    return pin.SE3(pin.Quaternion(np.asarray(orientation, dtype=float)).matrix(),
                   np.asarray(position, dtype=float))


def footprint(base: pin.SE3, soles: tuple[pin.SE3, pin.SE3]) -> pin.SE3:
    """base_footprint in the base frame: at the height of the lower sole, under the base's
    origin, with the base's heading and no roll or pitch (REP-120)."""
    x, y, _ = base.translation
    floor = min(sole.translation[2] for sole in soles)
    yaw = heading(pin.Quaternion(base.rotation).coeffs())
    on_floor = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, yaw), np.array([x, y, floor]))
    return base.actInv(on_floor)
