"""Read the simulated sensors the way the stabilizer expects them, and the ground truth.

- IMU: orientation of the IMU frame in the world (x, y, z, w) and angular velocity and
  specific force in that frame (sensor_msgs/Imu conventions).
- Foot wrench: the ankle sensor measures the shin's force and torque on the foot, in the ankle
  site's frame. The ground's wrench on the foot is minus that, minus the foot's own weight
  (quasi-static: the foot's acceleration is ignored, as a real ankle sensor's offset
  compensation does); it is reported about the sole frame's origin in the sole frame's axes,
  a frame the stabilizer's model knows.
- Ground truth: base pose, whole-body CoM, and the contact centre of pressure (the contact
  points' normal-force-weighted mean, exactly the ZMP on a plane floor) of both feet.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from lipm_common.sides import SIDES, Side

from .model import SimModel


def xyzw(wxyz: np.ndarray) -> np.ndarray:
    return np.array([wxyz[1], wxyz[2], wxyz[3], wxyz[0]])


_NEXT, _AFTER = np.array([1, 2, 0]), np.array([2, 0, 1])


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors, computed as ``np.cross`` computes it (a1 b2 - a2 b1, ...: the
    same values) at a tenth of its overhead."""
    return a[_NEXT] * b[_AFTER] - a[_AFTER] * b[_NEXT]


@dataclass(frozen=True)
class ImuReading:
    orientation: np.ndarray  # x, y, z, w: IMU frame in the world
    angular_velocity: np.ndarray  # IMU frame [rad/s]
    linear_acceleration: np.ndarray  # IMU frame, specific force (1 g up at rest) [m/s^2]


@dataclass(frozen=True)
class FootWrench:
    force: np.ndarray  # ground on the foot, sole frame axes [N]
    torque: np.ndarray  # about the sole frame origin [N m]


@dataclass(frozen=True)
class FootContact:
    force: np.ndarray  # total contact force of the floor on this foot, world [N]
    sole_position: np.ndarray  # sole frame origin, world
    sole_rotation: np.ndarray  # 3 x 3, world


@dataclass(frozen=True)
class GroundTruth:
    base_position: np.ndarray
    base_orientation: np.ndarray  # x, y, z, w
    com: np.ndarray
    zmp: np.ndarray | None  # contact centre of pressure of both feet (None: no contact)
    feet: dict[Side, FootContact]  # empty if not asked for


def read_imu(sm: SimModel, d: mujoco.MjData) -> ImuReading:
    s = d.sensordata
    return ImuReading(
        orientation=xyzw(s[sm.imu_quat_adr : sm.imu_quat_adr + 4]),
        angular_velocity=s[sm.imu_gyro_adr : sm.imu_gyro_adr + 3].copy(),
        linear_acceleration=s[sm.imu_accel_adr : sm.imu_accel_adr + 3].copy(),
    )


def read_foot_wrench(sm: SimModel, d: mujoco.MjData, side: Side) -> FootWrench:
    foot, m, s = sm.feet[side], sm.model, d.sensordata
    site_rot = d.site_xmat[foot.site].reshape(3, 3)
    site_pos = d.site_xpos[foot.site]
    weight = m.body_subtreemass[foot.body] * m.opt.gravity
    lever = d.subtree_com[foot.body] - site_pos
    force = -site_rot @ s[foot.force_adr : foot.force_adr + 3] - weight
    torque = -site_rot @ s[foot.torque_adr : foot.torque_adr + 3] - cross(lever, weight)
    sole_rot = d.xmat[foot.sole].reshape(3, 3)
    torque += cross(site_pos - d.xpos[foot.sole], force)  # about the sole origin
    return FootWrench(force=sole_rot.T @ force, torque=sole_rot.T @ torque)


def _contacts(sm: SimModel, d: mujoco.MjData) -> dict[Side, list[tuple[np.ndarray, np.ndarray]]]:
    """(point, force of the floor on the foot, world) of every floor contact, per foot."""
    m, floor = sm.model, sm.floor_geom
    owner = {g: side for side in SIDES for g in sm.feet[side].geoms}
    out: dict[Side, list[tuple[np.ndarray, np.ndarray]]] = {side: [] for side in SIDES}
    if not d.ncon:
        return out
    contact = d.contact  # the arrays of all contacts at once: no object per contact
    frames, points = contact.frame, contact.pos
    local = np.zeros(6)
    for i, (geom1, geom2) in enumerate(contact.geom.tolist()):
        if floor not in (geom1, geom2):
            continue
        side = owner.get(geom2 if geom1 == floor else geom1)
        if side is None:
            continue
        mujoco.mj_contactForce(m, d, i, local)
        frame = frames[i].reshape(3, 3)  # rows: normal (geom1 -> geom2), tangents
        force = frame.T @ local[:3]  # on geom2 from geom1
        if geom1 != floor:
            force = -force
        out[side].append((points[i].copy(), force))
    return out


def _cop(points: list[tuple[np.ndarray, np.ndarray]], normal: np.ndarray) -> np.ndarray | None:
    if not points:
        return None
    weights = np.maximum(np.array([f for _, f in points]) @ normal, 0.0)
    total = weights.sum()
    if total <= 0.0:
        return None
    return weights @ np.array([p for p, _ in points]) / total


def ground_truth(sm: SimModel, d: mujoco.MjData, feet: bool = True) -> GroundTruth:
    """The ground truth; ``feet=False`` leaves out the per-foot contacts (``feet`` empty)."""
    contacts = _contacts(sm, d)
    per_foot = {}
    for side in SIDES if feet else ():
        pts, sole = contacts[side], sm.feet[side].sole
        per_foot[side] = FootContact(
            force=sum((f for _, f in pts), np.zeros(3)),
            sole_position=d.xpos[sole].copy(),
            sole_rotation=d.xmat[sole].reshape(3, 3).copy(),
        )
    root = sm.root_body
    return GroundTruth(
        base_position=d.xpos[root].copy(),
        base_orientation=xyzw(d.xquat[root]),
        com=d.subtree_com[root].copy(),
        zmp=_cop(contacts[Side.LEFT] + contacts[Side.RIGHT], sm.floor_normal),
        feet=per_foot,
    )
