"""Yaw angles and quaternions in ROS order (x, y, z, w), on plain floats (``heading``: arrays)."""

from __future__ import annotations

import math

import numpy as np

Quaternion = tuple[float, float, float, float]


def wrap_angle(angle: float) -> float:
    """The angle in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def yaw_quaternion(yaw: float) -> Quaternion:
    """Rotation by ``yaw`` about z."""
    return 0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)


def multiply(a: Quaternion, b: Quaternion) -> Quaternion:
    """Hamilton product a * b (apply b, then a)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def heading(quaternions: np.ndarray) -> np.ndarray:
    """Yaw of the x axis of (x, y, z, w) quaternions (..., 4), projected on the ground."""
    x, y, z, w = np.moveaxis(np.asarray(quaternions, dtype=float), -1, 0)
    return np.arctan2(2.0 * (x * y + z * w), 1.0 - 2.0 * (y * y + z * z))
