"""Figures of merit of one simulated walk (``WalkLog``), against the plan.

All horizontal quantities are taken in the floor's own plane (the tilted one on a ramp).

- steps: footholds the plan landed before the end (or the fall); fell: base below fall height.
- foothold error: sole position at the end of the double support after each touch-down
  against the planned foothold (largest).
- slip / sole tilt: for each stance of each foot, over the ticks the foot carries at least
  ``LOADED`` of the weight, the sole's largest displacement from where it was first loaded and
  its largest angle to the floor (largest over stances).
- ZMP margin: in single support (per plan), the contact ZMP's distance inside the support
  polygon (convex hull of the soles in contact; none in contact: outside); the share of those
  ticks with at least ``MARGIN``.
- RMS: contact ZMP vs reference ZMP, base tilt from vertical, CoM vs planned CoM (horizontal),
  and the stabilizer's sensor-based ZMP vs the contact ZMP (a check of the sensor read-out).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lipm_common.sides import SIDES, Support
from lipm_walk_gen.footprint import convex_hull, convex_margin
from lipm_walk_gen.params import WalkParams

from .closed_loop import WalkLog

LOADED = 0.1  # share of the robot's weight on a foot for it to count as loaded
CONTACT = 0.01  # ... for it to count in the support polygon
MARGIN = 0.01  # [m]


@dataclass(frozen=True)
class WalkMetrics:
    steps: int
    fell: bool
    duration: float  # simulated [s]
    foothold_error: float  # [m], largest
    slip: float  # [m], largest per stance
    sole_tilt: float  # [rad], largest while loaded
    zmp_margin_share: float  # of single-support ticks with margin >= MARGIN
    zmp_margin_min: float  # [m], smallest in single support
    zmp_rms: float  # [m]
    tilt_rms: float  # [rad]
    com_rms: float  # [m]
    sensor_zmp_rms: float  # [m]
    real_time_factor: float


def _rms(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) of each run of True."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def evaluate(
    log: WalkLog, walk: WalkParams, floor_rotation: np.ndarray, weight: float
) -> WalkMetrics:
    """Metrics of ``log``; ``floor_rotation`` takes floor-plane axes to world axes, ``weight``
    is the robot's [N]."""
    to_floor = floor_rotation.T
    support = log.arrays("support")
    dt = 1.0 / walk.rate

    def flat(points: np.ndarray) -> np.ndarray:
        return (points @ to_floor.T)[:, :2]

    soles = {s: np.asarray(log.sole_position[s]) for s in SIDES}
    rotations = {s: np.asarray(log.sole_rotation[s]) for s in SIDES}
    loads = {s: np.asarray(log.foot_force[s]) @ floor_rotation[:, 2] for s in SIDES}

    foothold = 0.0
    for step in log.footsteps:
        k = round((step.touchdown + walk.double_support_time) / dt)
        if k < len(log.t):
            side = step.side
            planned = flat(step.pose.position[None])[0]
            foothold = max(foothold, float(np.linalg.norm(flat(soles[side][k][None])[0] - planned)))

    slip = sole_tilt = 0.0
    for side in SIDES:
        normal_cos = rotations[side][:, :, 2] @ floor_rotation[:, 2]
        tilt = np.arccos(np.clip(normal_cos, -1.0, 1.0))
        for start, stop in _runs(support != Support.of(side.other)):
            loaded = start + np.flatnonzero(loads[side][start:stop] >= LOADED * weight)
            if loaded.size:
                xy = flat(soles[side][loaded])
                slip = max(slip, float(np.linalg.norm(xy - xy[0], axis=1).max()))
                sole_tilt = max(sole_tilt, float(tilt[loaded].max()))

    zmp = log.arrays("zmp")
    margins = []
    half_l, half_w = 0.5 * walk.foot_length, 0.5 * walk.foot_width
    offsets = np.array([[sx * half_l, sy * half_w, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
    for k in np.flatnonzero(support != Support.DOUBLE).tolist():
        if not np.isfinite(zmp[k, 0]):
            margins.append(-math.inf)
            continue
        corners = [
            soles[s][k] + offsets @ rotations[s][k].T
            for s in SIDES
            if loads[s][k] >= CONTACT * weight
        ]
        if not corners:  # a contact ZMP from a grazing touch: no support polygon to be inside
            margins.append(-math.inf)
            continue
        hull = convex_hull(flat(np.vstack(corners)))
        margins.append(float(convex_margin(hull, flat(zmp[k][None])[0])))
    margins_arr = np.array(margins)

    com_err = flat(log.arrays("com")) - flat(log.arrays("plan_com"))
    zmp_err = flat(zmp) - flat(log.arrays("plan_zmp"))
    sensor_err = flat(log.arrays("sensor_zmp")) - flat(zmp)
    base_tilt = np.arccos(np.clip(log.arrays("base_rotation")[:, 2, 2], -1.0, 1.0))
    duration = log.t[-1] if log.t else 0.0
    return WalkMetrics(
        steps=len(log.footsteps),
        fell=log.fell_at is not None,
        duration=duration,
        foothold_error=foothold,
        slip=slip,
        sole_tilt=sole_tilt,
        zmp_margin_share=float(np.mean(margins_arr >= MARGIN)) if margins else math.nan,
        zmp_margin_min=float(margins_arr.min()) if margins else math.nan,
        zmp_rms=_rms(np.linalg.norm(zmp_err, axis=1)),
        tilt_rms=_rms(base_tilt),
        com_rms=_rms(np.linalg.norm(com_err, axis=1)),
        sensor_zmp_rms=_rms(np.linalg.norm(sensor_err, axis=1)),
        real_time_factor=duration / log.wall_time if log.wall_time > 0 else math.nan,
    )
