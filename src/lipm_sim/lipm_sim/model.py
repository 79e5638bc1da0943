"""MuJoCo model of a biped built from its URDF (the robot the stabilizer drives, simulated).

The URDF is read as MuJoCo reads URDF, once its mesh URIs point at the installed files and a
``<mujoco><compiler/></mujoco>`` block keeps every link a body (``fusestatic="false"``, so the
sole, ankle and IMU frames exist as bodies); ``mujoco.MjSpec`` then adds what a URDF cannot
say: a free joint on the root link, a floor plane (tilted for a ramp, lowered so that the sole
frames stand on the walk's ground plane), the solver options, the rotor armature of each hinge
(SRDF rotor inertia x gear ratio squared), one torque motor per hinge limited to the URDF effort,
an IMU (orientation, gyro, accelerometer) at the IMU frame and a force/torque sensor at each
ankle. Only the feet collide (with the floor): the legs are not checked against each other.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from lipm_common.sides import Side

COMPILER = (
    '<mujoco><compiler discardvisual="true" balanceinertia="true" fusestatic="false" '
    'strippath="false" angle="radian"/></mujoco>'
)
_PACKAGE_URI = re.compile(r"package://+([^/\"']+)/")


@dataclass(frozen=True)
class ModelOptions:
    """What the simulated world adds to the URDF."""

    left_foot_frame: str = "left_sole_link"
    right_foot_frame: str = "right_sole_link"
    imu_frame: str = "imu_link"
    timestep: float = 0.001
    floor_slope_x: float = 0.0  # ground z = slope_x x + slope_y y (the walk's eq. 3 plane)
    floor_slope_y: float = 0.0
    friction: float = 1.0
    armature: float = 0.1  # hinges the SRDF gives no rotor parameters for [kg m^2]


@dataclass(frozen=True)
class Foot:
    """Ids of one foot in the compiled model."""

    body: int  # the link that carries the collision box (the ankle's child link)
    sole: int  # body of the sole frame
    geoms: tuple[int, ...]
    force_adr: int  # sensordata address of the ankle force sensor (3)
    torque_adr: int  # ... and of the torque sensor (3)
    site: int  # the ankle sensor site (origin of the foot link)


@dataclass(frozen=True)
class SimModel:
    """The compiled model and the index maps the simulator needs."""

    model: mujoco.MjModel
    joint_names: tuple[str, ...]  # actuated hinges, actuator order
    qpos_adr: np.ndarray  # qpos address per actuated joint
    dof_adr: np.ndarray  # qvel address per actuated joint
    effort_limit: np.ndarray
    leg: np.ndarray  # per actuated joint: True on a chain from the base to a foot
    root_body: int
    imu_quat_adr: int
    imu_gyro_adr: int
    imu_accel_adr: int
    feet: dict[Side, Foot]
    floor_geom: int
    floor_normal: np.ndarray
    sole_clearance: float  # sole frame height above the underside of its collision box [m]

    @property
    def mass(self) -> float:
        return float(self.model.body_subtreemass[self.root_body])


def urdf_for_mujoco(urdf: Path, package_dir: Callable[[str], Path]) -> str:
    """The URDF text with ``package://<name>/`` URIs made absolute (``package_dir(name)``)
    and the compiler block inserted."""
    text = _PACKAGE_URI.sub(lambda m: f"{package_dir(m.group(1))}/", urdf.read_text())
    text, count = re.subn(r"(<robot\b[^>]*>)", r"\1" + COMPILER, text, count=1)
    if count != 1:
        raise ValueError(f"{urdf} has no <robot> element")
    return text


def rotor_armature(srdf: Path | None) -> dict[str, float]:
    """Reflected rotor inertia per joint from an SRDF's ``rotor_params`` (mass x gear^2)."""
    if srdf is None:
        return {}
    out = {}
    for params in ET.parse(srdf).getroot().iter("rotor_params"):
        for joint in params.iter("joint"):
            a = joint.attrib
            out[a["name"]] = float(a["mass"]) * float(a["gear_ratio"]) ** 2
    return out


def group_state(srdf: Path, name: str) -> dict[str, float]:
    """1-DoF joint values of an SRDF ``group_state`` (a free joint's 7 values are skipped);
    ``ValueError`` if there is none so named."""
    for state in ET.parse(srdf).getroot().iter("group_state"):
        if state.attrib.get("name") == name:
            values = {j.attrib["name"]: j.attrib["value"].split() for j in state.iter("joint")}
            return {joint: float(v[0]) for joint, v in values.items() if len(v) == 1}
    raise ValueError(f"posture {name!r} is not in {srdf}")


def floor_quaternion(slope_x: float, slope_y: float) -> np.ndarray:
    """Rotation (w, x, y, z) taking the world z axis onto the normal of z = kx x + ky y."""
    normal = np.array([-slope_x, -slope_y, 1.0])
    normal /= np.linalg.norm(normal)
    axis = np.cross([0.0, 0.0, 1.0], normal)
    s = float(np.linalg.norm(axis))
    if s < 1e-15:
        return np.array([1.0, 0.0, 0.0, 0.0])
    angle = math.atan2(s, normal[2])
    return np.concatenate([[math.cos(angle / 2)], axis / s * math.sin(angle / 2)])


def _body(spec: mujoco.MjSpec, name: str) -> mujoco.MjsBody:
    body = spec.body(name)
    if body is None:
        raise ValueError(f"{name!r} is not a link of the robot")
    return body


def _add_sensors(spec: mujoco.MjSpec, options: ModelOptions, feet: dict[Side, str]) -> None:
    imu = _body(spec, options.imu_frame).add_site(name="imu")
    site_type = mujoco.mjtObj.mjOBJ_SITE
    spec.add_sensor(name="imu_quat", type=mujoco.mjtSensor.mjSENS_FRAMEQUAT,
                    objtype=site_type, objname=imu.name)
    spec.add_sensor(name="imu_gyro", type=mujoco.mjtSensor.mjSENS_GYRO,
                    objtype=site_type, objname=imu.name)
    spec.add_sensor(name="imu_accel", type=mujoco.mjtSensor.mjSENS_ACCELEROMETER,
                    objtype=site_type, objname=imu.name)
    for side, link in feet.items():
        site = _body(spec, link).add_site(name=f"{side.label}_ankle")
        spec.add_sensor(name=f"{side.label}_force", type=mujoco.mjtSensor.mjSENS_FORCE,
                        objtype=site_type, objname=site.name)
        spec.add_sensor(name=f"{side.label}_torque", type=mujoco.mjtSensor.mjSENS_TORQUE,
                        objtype=site_type, objname=site.name)


def build_model(
    urdf: Path, srdf: Path | None, package_dir: Callable[[str], Path], options: ModelOptions
) -> SimModel:
    """Compile the simulated robot (see the module docstring)."""
    spec = mujoco.MjSpec.from_string(urdf_for_mujoco(urdf, package_dir))
    spec.option.timestep = options.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    root = spec.worldbody.first_body()
    root.add_freejoint(name="root_joint")

    feet = {Side.LEFT: options.left_foot_frame, Side.RIGHT: options.right_foot_frame}
    foot_links = {side: _body(spec, sole).parent.name for side, sole in feet.items()}
    for geom in spec.geoms:
        collides = geom.parent.name in foot_links.values()
        geom.contype = geom.conaffinity = 1 if collides else 0
        geom.friction = [options.friction, 0.005, 0.0001]

    armature = rotor_armature(srdf)
    hinges = [j for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE]
    for joint in hinges:
        joint.armature = armature.get(joint.name, options.armature)
        motor = spec.add_actuator(
            name=joint.name, target=joint.name, trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        motor.set_to_motor()
        limit = float(joint.actfrcrange[1])
        if limit > 0.0:
            motor.ctrlrange = [-limit, limit]
            motor.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    _add_sensors(spec, options, foot_links)

    clearance = _sole_clearance(spec, feet, foot_links)
    normal_quat = floor_quaternion(options.floor_slope_x, options.floor_slope_y)
    floor = spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 1.0],
        quat=normal_quat, friction=[options.friction, 0.005, 0.0001],
    )
    normal = np.zeros(3)
    mujoco.mju_rotVecQuat(normal, np.array([0.0, 0.0, 1.0]), normal_quat)
    floor.pos = -clearance * normal
    model = spec.compile()
    return _index(model, feet, foot_links, normal, clearance)


def _sole_clearance(
    spec: mujoco.MjSpec, feet: dict[Side, str], foot_links: dict[Side, str]
) -> float:
    """Height of the sole frame above the bottom of its foot's box (left foot).

    Both are in the foot link's frame, which the URDF aligns with the sole."""
    link = _body(spec, foot_links[Side.LEFT])
    boxes = [g for g in link.geoms if g.type == mujoco.mjtGeom.mjGEOM_BOX]
    if not boxes:
        raise ValueError(f"foot link {link.name!r} has no collision box")
    bottom = min(float(g.pos[2] - g.size[2]) for g in boxes)
    return float(_body(spec, feet[Side.LEFT]).pos[2]) - bottom


def _index(
    model: mujoco.MjModel,
    feet: dict[Side, str],
    foot_links: dict[Side, str],
    normal: np.ndarray,
    clearance: float,
) -> SimModel:
    def sid(name: str) -> int:
        return model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)]

    def bid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)

    names = tuple(model.actuator(i).name for i in range(model.nu))
    joints = [model.joint(n) for n in names]
    chains: set[int] = set()
    for sole in feet.values():
        body = bid(sole)
        while body > 1:  # up to the root link, which carries the free joint
            chains.add(body)
            body = int(model.body_parentid[body])
    foot = {}
    for side, link in foot_links.items():
        body = bid(link)
        foot[side] = Foot(
            body=body,
            sole=bid(feet[side]),
            geoms=tuple(g for g in range(model.ngeom) if model.geom_bodyid[g] == body
                        and model.geom_contype[g]),
            force_adr=sid(f"{side.label}_force"),
            torque_adr=sid(f"{side.label}_torque"),
            site=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{side.label}_ankle"),
        )
    return SimModel(
        model=model,
        joint_names=names,
        qpos_adr=np.array([j.qposadr[0] for j in joints]),
        dof_adr=np.array([j.dofadr[0] for j in joints]),
        effort_limit=model.actuator_ctrlrange[:, 1].copy(),
        leg=np.array([int(j.bodyid[0]) in chains for j in joints]),
        root_body=1,
        imu_quat_adr=sid("imu_quat"),
        imu_gyro_adr=sid("imu_gyro"),
        imu_accel_adr=sid("imu_accel"),
        feet=foot,
        floor_geom=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor"),
        floor_normal=normal,
        sole_clearance=clearance,
    )
