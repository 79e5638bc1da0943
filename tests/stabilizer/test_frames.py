"""The frames on /tf (REP-120 base_footprint) and the joint order of the ros2_control commands."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st

from lipm_stabilizer.commands import joint_indices
from lipm_stabilizer.frames import footprint, heading

pytestmark = pytest.mark.unit

angle = st.floats(-3.1, 3.1)
tilt = st.floats(-0.6, 0.6)  # roll and pitch well short of a quarter turn: the x axis stays
coordinate = st.floats(-5.0, 5.0)


@given(coordinate, coordinate, st.floats(0.5, 1.2), tilt, tilt, angle, st.floats(-0.2, 0.2),
       st.floats(-0.2, 0.2))
def test_footprint_lies_on_the_lower_sole_under_the_base_with_its_heading(
    x: float, y: float, z: float, roll: float, pitch: float, yaw: float, left_z: float,
    right_z: float,
) -> None:
    base = pin.SE3(pin.utils.rpyToMatrix(roll, pitch, yaw), np.array([x, y, z]))
    quaternion = pin.Quaternion(base.rotation).coeffs()
    translation, rotation = footprint(base.translation, quaternion, min(left_z, right_z))
    under = pin.XYZQUATToSE3(np.array([*translation, *rotation]))
    assert np.linalg.norm(rotation) == pytest.approx(1.0, abs=1e-12)
    in_odom = base * under  # base_link -> base_footprint, chained from odom
    assert np.allclose(in_odom.translation, [x, y, min(left_z, right_z)], atol=1e-12)
    assert np.allclose(in_odom.rotation[:, 2], [0.0, 0.0, 1.0], atol=1e-12)  # level
    forward = base.rotation[:2, 0] / np.linalg.norm(base.rotation[:2, 0])
    assert np.allclose(in_odom.rotation[:2, 0], forward, atol=1e-9)  # the base's heading


@given(angle)
def test_heading_is_the_yaw_of_a_level_rotation(yaw: float) -> None:
    assert heading(pin.Quaternion(pin.utils.rpyToMatrix(0.0, 0.0, yaw)).coeffs()) == (
        pytest.approx(yaw, abs=1e-12))


MODEL = ["leg_left_1_joint", "leg_left_2_joint", "leg_right_1_joint", "torso_1_joint"]


def test_joints_are_taken_in_the_controllers_order() -> None:
    order = ["torso_1_joint", "leg_right_1_joint", "leg_left_1_joint"]
    assert [MODEL[i] for i in joint_indices(MODEL, order)] == order


def test_no_joints_means_every_model_joint_in_model_order() -> None:
    assert joint_indices(MODEL, []).tolist() == [0, 1, 2, 3]


def test_a_joint_the_model_lacks_is_refused_by_name() -> None:
    with pytest.raises(ValueError, match=r"no joint 'arm_left_1_joint', 'head_2_joint'"):
        joint_indices(MODEL, ["leg_left_1_joint", "arm_left_1_joint", "head_2_joint"])


def test_a_joint_listed_twice_is_refused() -> None:
    with pytest.raises(ValueError, match="listed twice: 'torso_1_joint'"):
        joint_indices(MODEL, ["torso_1_joint", "leg_left_1_joint", "torso_1_joint"])
