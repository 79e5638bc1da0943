"""Free-flyer Pinocchio model of a biped with two 6-DoF legs.

``load_robot`` builds the whole-body model (every actuated joint, used for the dynamics and
the published JointState) and a reduced copy in which every joint off the two legs is locked at
the reference posture (used by the inverse kinematics: 6 base + 12 leg unknowns). Locking keeps
the mass distribution, so the reduced model's centre of mass is the whole body's.
"""

from __future__ import annotations

import os
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

#: robot name -> (URDF, SRDF) relative to example-robot-data's ``robots`` directory.
KNOWN_ROBOTS: dict[str, tuple[str, str]] = {
    "talos": ("talos_data/robots/talos_reduced.urdf", "talos_data/srdf/talos.srdf"),
}

_PACKAGE = "example-robot-data"
_CMEEL_PREFIX = "cmeel.prefix"  # cmeel.consts.CMEEL_PREFIX, without importing cmeel


def _candidate_prefixes() -> list[Path]:
    """Install prefixes to search: the ament prefix path, then cmeel's prefix in site-packages."""
    prefixes = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    site = [sysconfig.get_paths()[k] for k in ("purelib", "platlib")] + sys.path
    prefixes += [Path(p) / _CMEEL_PREFIX for p in site if p]
    return prefixes


def example_robot_data_dir() -> Path:
    """The installed ``share/example-robot-data/robots`` directory.

    Found through the package's ament index entry (ROS install or the cmeel wheel, which ships
    one), never from a hard-coded path.
    """
    for prefix in _candidate_prefixes():
        marker = prefix / "share" / "ament_index" / "resource_index" / "packages" / _PACKAGE
        robots = prefix / "share" / _PACKAGE / "robots"
        if marker.is_file() and robots.is_dir():
            return robots
    raise FileNotFoundError(
        "example-robot-data is not installed (no share/ament_index/resource_index/packages/"
        "example-robot-data under AMENT_PREFIX_PATH or a cmeel prefix); install it or set "
        "urdf_path/srdf_path"
    )


def resolve_robot_files(robot: str, urdf_path: str, srdf_path: str) -> tuple[Path, Path | None]:
    """URDF and SRDF files to load: the explicit paths if given, else the named robot's."""
    if urdf_path:
        return Path(urdf_path), (Path(srdf_path) if srdf_path else None)
    if robot not in KNOWN_ROBOTS:
        raise ValueError(f"unknown robot {robot!r}; known: {', '.join(KNOWN_ROBOTS)}")
    base = example_robot_data_dir()
    urdf, srdf = KNOWN_ROBOTS[robot]
    return base / urdf, base / srdf


@dataclass(frozen=True)
class RobotModel:
    """Whole-body and reduced models, the reference posture and index maps between them."""

    full: pin.Model
    reduced: pin.Model
    q_ref_full: np.ndarray  # reference posture, soles on z = 0
    q_ref_reduced: np.ndarray
    left_frame_reduced: int  # sole frames in the reduced (IK) model
    right_frame_reduced: int
    left_frame_full: int  # sole frames in the full model
    right_frame_full: int
    joint_names: tuple[str, ...]  # actuated joints (full model, URDF names, v order)
    reduced_to_full_q: np.ndarray  # full q indices of reduced q entries
    reduced_to_full_v: np.ndarray  # full v indices of reduced v entries
    mass: float
    gravity: float

    def frame_id(self, name: str) -> int:
        """Id of a frame of the whole-body model, or ``ValueError``."""
        if not self.full.existFrame(name):
            raise ValueError(f"{name!r} is not a frame of the robot model")
        return self.full.getFrameId(name)

    def full_q(self, q_reduced: np.ndarray) -> np.ndarray:
        """Whole-body configuration: the reduced one, other joints at the reference posture."""
        q = self.q_ref_full.copy()
        q[self.reduced_to_full_q] = q_reduced
        return q

    def full_v(self, v_reduced: np.ndarray) -> np.ndarray:
        """Whole-body velocity (or acceleration): locked joints at zero."""
        v = np.zeros(self.full.nv)
        v[self.reduced_to_full_v] = v_reduced
        return v


def _leg_joints(model: pin.Model, frame_id: int, frame_name: str) -> tuple[int, ...]:
    joints = []
    j = model.frames[frame_id].parentJoint
    while j > 1:  # joint 1 is the free flyer
        joints.append(j)
        j = model.parents[j]
    if j != 1 or len(joints) != 6 or any(model.joints[k].nv != 1 for k in joints):
        raise ValueError(
            f"foot frame {frame_name!r} must hang from the floating base through exactly six "
            f"1-DoF joints (found {len(joints)})"
        )
    return tuple(reversed(joints))


def load_robot(
    urdf: Path,
    srdf: Path | None,
    posture: str,
    left_foot_frame: str,
    right_foot_frame: str,
) -> RobotModel:
    """Build the models; the reference posture is translated so both soles average z = 0."""
    if not urdf.is_file():
        raise FileNotFoundError(f"URDF not found: {urdf}")
    full = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    if full.names[1] != "root_joint" or full.joints[1].nv != 6:
        raise ValueError("the model's first joint must be the free flyer")
    q_ref = pin.neutral(full)
    if posture:
        if srdf is None or not srdf.is_file():
            raise FileNotFoundError(f"SRDF with posture {posture!r} not found: {srdf}")
        pin.loadReferenceConfigurations(full, str(srdf))
        if posture not in full.referenceConfigurations:
            raise ValueError(f"posture {posture!r} is not in {srdf}")
        q_ref = full.referenceConfigurations[posture].copy()
    for name in (left_foot_frame, right_foot_frame):
        if not full.existFrame(name):
            raise ValueError(f"foot frame {name!r} is not a frame of {urdf}")
    if left_foot_frame == right_foot_frame:
        raise ValueError("left and right foot frames must differ")
    bad = [full.names[j] for j in range(2, full.njoints) if full.joints[j].nq != 1]
    if bad:
        raise ValueError(f"only 1-DoF revolute/prismatic joints are supported (not {bad})")

    lf, rf = full.getFrameId(left_foot_frame), full.getFrameId(right_foot_frame)
    data = full.createData()
    pin.framesForwardKinematics(full, data, q_ref)
    q_ref[2] -= 0.5 * (data.oMf[lf].translation[2] + data.oMf[rf].translation[2])

    legs = {*_leg_joints(full, lf, left_foot_frame), *_leg_joints(full, rf, right_foot_frame)}
    locked = [j for j in range(2, full.njoints) if j not in legs]
    reduced = pin.buildReducedModel(full, locked, q_ref)
    kept = [full.getJointId(reduced.names[j]) for j in range(1, reduced.njoints)]
    to_q = np.concatenate([np.arange(full.idx_qs[j], full.idx_qs[j] + full.nqs[j]) for j in kept])
    to_v = np.concatenate([np.arange(full.idx_vs[j], full.idx_vs[j] + full.nvs[j]) for j in kept])

    return RobotModel(
        full=full,
        reduced=reduced,
        q_ref_full=q_ref,
        q_ref_reduced=q_ref[to_q].copy(),
        left_frame_reduced=reduced.getFrameId(left_foot_frame),
        right_frame_reduced=reduced.getFrameId(right_foot_frame),
        left_frame_full=lf,
        right_frame_full=rf,
        joint_names=tuple(full.names[j] for j in range(2, full.njoints)),
        reduced_to_full_q=to_q,
        reduced_to_full_v=to_v,
        mass=float(sum(i.mass for i in full.inertias)),
        gravity=float(np.linalg.norm(full.gravity.linear)),
    )
