"""The robot of a recording: whole-body configurations from ``joint_states`` and base poses, and
their forward kinematics (Pinocchio) for drawing it and for checking the IK against the targets.

The floating base comes from the recorded ``base_pose``; a recording without it (``ros2 bag
record`` of the contract's topics only) gets it from the support sole instead: the base that
puts that sole's forward kinematics on its ``walk_target`` pose. The IK residuals are those of
the stabilizer's output (``joint_command`` in a simulated run); a simulated robot is drawn from
the measured ``joint_states`` on the ground-truth base.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from lipm_analysis.bag_io import BasePoses, JointStates, WalkBag, matching_stamps
from lipm_common.sides import Support
from lipm_stabilizer.robot_model import RobotModel, load_robot, resolve_robot_files

BODY, LEFT_LIMB, RIGHT_LIMB = 0, 1, 2


def load(robot: str = "talos", urdf_path: str = "", srdf_path: str = "") -> RobotModel:
    """The stabilizer's model of ``robot`` (its default frames and posture)."""
    urdf, srdf = resolve_robot_files(robot, urdf_path, srdf_path)
    return load_robot(urdf, srdf, "half_sitting" if srdf else "", "left_sole_link",
                      "right_sole_link")


@dataclass(frozen=True)
class Kinematics:
    """One configuration's geometry in the world frame."""

    segments: np.ndarray  # (S, 2, 3) stick-figure links, parent joint -> child joint
    limbs: np.ndarray  # (S,) BODY / LEFT_LIMB / RIGHT_LIMB of each segment
    head: np.ndarray  # (3,)
    left_sole: pin.SE3
    right_sole: pin.SE3
    com: np.ndarray  # (3,)


@dataclass(frozen=True)
class Residuals:
    """|FK - target| per matched sample: soles (position [m], orientation [rad]) and CoM [m]."""

    stamp: np.ndarray
    foot_position: np.ndarray
    foot_orientation: np.ndarray
    com: np.ndarray
    base_from_sole: bool  # True: the support sole's residual is zero by construction
    joints_topic: str  # where the stabilizer's joint targets were recorded


def _limb(name: str) -> int:
    return LEFT_LIMB if "left" in name else RIGHT_LIMB if "right" in name else BODY


def _se3(position: np.ndarray, quaternion: np.ndarray) -> pin.SE3:
    x, y, z, w = quaternion
    return pin.SE3(pin.Quaternion(w, x, y, z).normalized().matrix(), np.asarray(position))


class RobotReplay:
    """Configurations of ``robot`` from joint states named ``joint_names`` (any order)."""

    def __init__(self, robot: RobotModel, joint_names: Sequence[str]) -> None:
        model = robot.full
        missing = [n for n in joint_names if not model.existJointName(n)]
        if missing:
            raise ValueError(f"joints not in the robot model: {', '.join(missing)}")
        self.robot = robot
        self._q_index = np.array([model.idx_qs[model.getJointId(n)] for n in joint_names])
        self._data = model.createData()
        self._joints = range(2, model.njoints)  # 0: universe, 1: the free flyer
        self._limbs = np.array([_limb(model.names[j]) for j in self._joints] + [LEFT_LIMB,
                                                                                 RIGHT_LIMB])
        self._ankles = [model.frames[f].parentJoint for f in (robot.left_frame_full,
                                                                 robot.right_frame_full)]
        self._head = model.getJointId("head_2_joint") if model.existJointName(
            "head_2_joint") else model.njoints - 1

    def configuration(
        self, joints: np.ndarray, base_position: np.ndarray, base_quaternion: np.ndarray
    ) -> np.ndarray:
        q = self.robot.q_ref_full.copy()
        q[0:3], q[3:7] = base_position, base_quaternion
        q[self._q_index] = joints
        return q

    def base_on_sole(
        self, joints: np.ndarray, right: bool, position: np.ndarray, quaternion: np.ndarray
    ) -> np.ndarray:
        """The configuration whose (right or left) sole is at the given world pose."""
        q = self.configuration(joints, np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))
        frame = self.robot.right_frame_full if right else self.robot.left_frame_full
        pin.forwardKinematics(self.robot.full, self._data, q)
        sole_in_base = pin.updateFramePlacement(self.robot.full, self._data, frame)
        q[0:7] = pin.SE3ToXYZQUAT(_se3(position, quaternion) * sole_in_base.inverse())
        return q

    def kinematics(self, q: np.ndarray) -> Kinematics:
        model, data = self.robot.full, self._data
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        com = pin.centerOfMass(model, data, q, False)
        joint = [data.oMi[j].translation for j in range(model.njoints)]
        segments = [(joint[model.parents[j]], joint[j]) for j in self._joints]
        left = data.oMf[self.robot.left_frame_full]
        right = data.oMf[self.robot.right_frame_full]
        segments += [(joint[self._ankles[0]], left.translation),
                     (joint[self._ankles[1]], right.translation)]
        return Kinematics(
            segments=np.array(segments),
            limbs=self._limbs,
            head=joint[self._head].copy(),
            left_sole=left.copy(),
            right_sole=right.copy(),
            com=np.array(com),
        )


def replay_configurations(
    bag: WalkBag, replay: RobotReplay, joints: JointStates, base: BasePoses | None
) -> tuple[np.ndarray, np.ndarray, bool]:
    """(stamps (M,), configurations (M, nq), base_from_sole) of the ``joints`` whose stamp has
    a walk_target (and a ``base`` pose, when given: else the base is put on the support sole)."""
    assert bag.walk is not None and bag.foot_quaternions is not None
    walk = bag.walk
    rows, ks = matching_stamps(joints.timing.stamp, walk.t)
    if base is not None:
        keep, bases = matching_stamps(joints.timing.stamp[rows], base.timing.stamp)
        rows, ks = rows[keep], ks[keep]
        qs = [replay.configuration(joints.position[r], base.position[b], base.quaternion[b])
              for r, b in zip(rows, bases, strict=True)]
    else:
        qs = []
        for r, k in zip(rows, ks, strict=True):
            right = walk.support[k] == Support.RIGHT
            foot = walk.right if right else walk.left
            qs.append(replay.base_on_sole(joints.position[r], right, foot[k],
                                          bag.foot_quaternions[k, int(right)]))
    return joints.timing.stamp[rows], np.array(qs).reshape(len(qs), -1), base is None


def ik_residuals(bag: WalkBag, replay: RobotReplay) -> Residuals:
    """Forward kinematics of every configuration the stabilizer commanded (its joint targets
    and base_pose) against its walk_target."""
    assert bag.walk is not None and bag.foot_quaternions is not None
    joints = bag.stabilizer_joints
    assert joints is not None
    walk, feet = bag.walk, bag.foot_quaternions
    stamps, qs, from_sole = replay_configurations(bag, replay, joints, bag.base)
    foot_p, foot_r, com = [], [], []
    for k, q in zip(matching_stamps(stamps, walk.t)[1], qs, strict=True):
        kin = replay.kinematics(q)
        errors_p, errors_r = [], []
        for sole, pos, quat in ((kin.left_sole, walk.left[k], feet[k, 0]),
                                (kin.right_sole, walk.right[k], feet[k, 1])):
            target = _se3(pos, quat)
            errors_p.append(np.linalg.norm(sole.translation - target.translation))
            errors_r.append(np.linalg.norm(pin.log3(target.rotation.T @ sole.rotation)))
        foot_p.append(max(errors_p))
        foot_r.append(max(errors_r))
        com.append(np.linalg.norm(kin.com - walk.com[k]))
    return Residuals(stamps, np.array(foot_p), np.array(foot_r), np.array(com), from_sole,
                     "joint_command" if bag.commanded is not None else "joint_states")
