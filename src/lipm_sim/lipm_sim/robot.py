"""The simulator of ``SimParams``: robot files, model, servo gains, and the standing start.

``robot: talos`` is example-robot-data's ``talos_reduced_box.urdf``: the stabilizer's
``talos_reduced.urdf`` (same joints, masses and frames) with a box under each foot to stand on.
"""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from lipm_common.sides import SIDES
from lipm_stabilizer.robot_model import example_robot_data_dir

from .model import ModelOptions, build_model, floor_quaternion, group_state
from .params import SimParams
from .servo import JointServo
from .simulation import Simulation

#: robot name -> (URDF, SRDF) relative to example-robot-data's ``robots`` directory.
SIM_ROBOTS: dict[str, tuple[str, str]] = {
    "talos": ("talos_data/robots/talos_reduced_box.urdf", "talos_data/srdf/talos.srdf"),
}
_ROBOT_DATA = "example-robot-data"


def robot_files(params: SimParams) -> tuple[Path, Path | None]:
    if params.urdf_path:
        return Path(params.urdf_path), Path(params.srdf_path) if params.srdf_path else None
    base = example_robot_data_dir()
    urdf, srdf = SIM_ROBOTS[params.robot]
    return base / urdf, base / srdf


def package_dir(name: str) -> Path:
    """Directory a ``package://name/`` URI stands for: example-robot-data's installed share
    directory, or ``share/name`` under an ament prefix."""
    if name == _ROBOT_DATA:
        return example_robot_data_dir().parent
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        share = Path(prefix) / "share" / name
        if prefix and share.is_dir():
            return share
    raise ValueError(f"package://{name}/: no share/{name} under AMENT_PREFIX_PATH")


def make_simulation(params: SimParams) -> Simulation:
    """The simulated robot, standing in its reference posture (``stand``)."""
    urdf, srdf = robot_files(params)
    if not urdf.is_file():
        raise FileNotFoundError(f"URDF not found: {urdf}")
    options = ModelOptions(
        left_foot_frame=params.left_foot_frame,
        right_foot_frame=params.right_foot_frame,
        imu_frame=params.imu_frame,
        timestep=params.timestep,
        floor_slope_x=params.floor_slope_x,
        floor_slope_y=params.floor_slope_y,
        friction=params.friction,
    )
    sm = build_model(urdf, srdf, package_dir, options)
    kp = np.where(sm.leg, params.leg_kp, params.upper_body_kp)
    kd = np.where(sm.leg, params.leg_kd, params.upper_body_kd)
    servo = JointServo(
        kp, kd, sm.effort_limit, params.command_extrapolation, params.start_blend_time
    )
    sim = Simulation(sm, servo, params.fall_height)
    posture = {}
    if srdf is not None and params.reference_posture:
        posture = group_state(srdf, params.reference_posture)
    q = np.array([posture.get(name, 0.0) for name in sm.joint_names])
    stand(sim, q, (params.floor_slope_x, params.floor_slope_y))
    return sim


def stand(sim: Simulation, q: np.ndarray, slope: tuple[float, float]) -> None:
    """Reset to joint posture ``q`` with the soles flat on the floor, centred on the origin."""
    sm, d = sim.sm, sim.data
    sim.reset(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), q)
    soles = [d.xpos[sm.feet[s].sole].copy() for s in SIDES]
    mid = 0.5 * (soles[0] + soles[1])
    rot = np.zeros(9)
    quat = floor_quaternion(*slope)
    mujoco.mju_quat2Mat(rot, quat)
    base = rot.reshape(3, 3) @ -mid
    sim.reset(base, np.array([quat[1], quat[2], quat[3], quat[0]]), q)
