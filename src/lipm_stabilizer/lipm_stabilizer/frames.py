"""The frames the stabilizer puts on /tf (REP-105, REP-120): odom -> base_link is the commanded
floating base, base_link -> base_footprint the robot's place on the floor.

REP-120 puts base_footprint on the floor the supporting leg rests on, z = min(l_sole_z,
r_sole_z), under the base and turned with it about the vertical only, so that a planner reading
it sees a pose on the ground whatever the body's lean.
"""

from __future__ import annotations

import math

import numpy as np


def heading(quat_xyzw: np.ndarray) -> float:
    """Yaw of the x axis of a unit quaternion x, y, z, w, projected on the ground."""
    x, y, z, w = quat_xyzw.tolist()
    return math.atan2(2.0 * (x * y + z * w), 1.0 - 2.0 * (y * y + z * z))


def footprint(
    position: np.ndarray, orientation: np.ndarray, floor: float
) -> tuple[list[float], list[float]]:
    """base_footprint in the frame of a base at ``position`` with unit quaternion
    ``orientation`` (x, y, z, w) in odom: at height ``floor`` (the lower sole's) under the
    base's origin, with the base's heading and no roll or pitch (REP-120). Translation and
    quaternion x, y, z, w.

    Seen from the base, the footprint is turned by ``conj(q) qz(yaw)`` and lies ``floor -
    position.z`` along odom's z axis, which is the third row of the base's rotation.
    """
    x, y, z, w = orientation.tolist()
    half = 0.5 * heading(orientation)
    s, c = math.sin(half), math.cos(half)
    drop = floor - float(position[2])
    translation = [2.0 * (x * z - w * y) * drop, 2.0 * (y * z + w * x) * drop,
                   (1.0 - 2.0 * (x * x + y * y)) * drop]
    rotation = [-x * c - y * s, x * s - y * c, w * s - z * c, w * c + z * s]  # conj(q) qz(yaw)
    return translation, rotation
