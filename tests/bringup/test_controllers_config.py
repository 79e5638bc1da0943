"""config/controllers.yaml, the ros2_control example: every controller commands the joints the
stabilizer is given, in the same order, and the robot model has each of them."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from lipm_stabilizer.commands import joint_indices
from lipm_stabilizer.params import SPECS, StabilizerParams
from lipm_stabilizer.robot_model import RobotModel, load_robot, resolve_robot_files

pytestmark = pytest.mark.unit

CONTROLLERS = Path(__file__).resolve().parents[2] / "src/lipm_bringup/config/controllers.yaml"
DOC = yaml.safe_load(CONTROLLERS.read_text())
COMMANDERS = [name for name, spec in
              DOC["controller_manager"]["ros__parameters"].items()
              if isinstance(spec, dict) and not spec["type"].startswith("joint_state_broadcaster")]


def _talos() -> RobotModel:
    defaults = {s.name: s.default for s in SPECS}
    p = StabilizerParams.from_values(defaults)
    urdf, srdf = resolve_robot_files(p.robot, p.urdf_path, p.srdf_path)
    return load_robot(urdf, srdf, p.reference_posture, p.left_foot_frame, p.right_foot_frame)


def test_every_command_controller_has_the_stabilizers_joints_in_order() -> None:
    ours = DOC["stabilizer"]["ros__parameters"]["joints"]
    assert {"leg_trajectory_controller", "leg_position_controller",
            "leg_effort_controller"} == set(COMMANDERS)
    for name in COMMANDERS:
        assert DOC[name]["ros__parameters"]["joints"] == ours, name


def test_the_model_has_every_joint_and_the_legs_are_all_of_them() -> None:
    ours = DOC["stabilizer"]["ros__parameters"]["joints"]
    robot = _talos()
    chosen = [robot.joint_names[i] for i in joint_indices(robot.joint_names, ours)]
    assert chosen == ours and len(ours) == 12
    assert all(name.startswith("leg_") for name in ours)


def test_the_forward_controllers_interfaces_are_what_the_stabilizer_sends() -> None:
    interfaces = {DOC[name]["ros__parameters"].get("interface_name") for name in COMMANDERS}
    choices = next(s.choices for s in SPECS if s.name == "forward_command_interface")
    assert interfaces - {None} == set(choices)
