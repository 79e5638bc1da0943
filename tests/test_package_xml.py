"""The package.xml files name only dependencies `rosdep install --from-paths src --ignore-src`
can resolve on Ubuntu 24.04 with ROS 2 Jazzy; what rosdep has no key for comes from pip and is
listed in requirements.txt.

ROSDEP_KEYS were checked against ros/rosdistro (rosdep/base.yaml at 8f8e55cd, rosdep/python.yaml
at 000730dc, jazzy/distribution.yaml at 0006cdad): each is a key there with a noble resolution,
or a package released into Jazzy. A new dependency joins the list once checked the same way.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[1]
MANIFESTS = sorted((REPO / "src").glob("*/package.xml"))
WORKSPACE = {ET.parse(m).getroot().findtext("name") for m in MANIFESTS}
DEPENDS = ("depend", "build_depend", "buildtool_depend", "exec_depend", "test_depend",
           "build_export_depend")

ROSDEP_KEYS = {
    # system keys (base.yaml, python.yaml)
    "eigen", "libboost-python-dev", "python3-dev", "python3-numpy", "python3-yaml",
    "python3-matplotlib", "python3-scipy", "python3-pytest", "python3-hypothesis",
    # released into Jazzy (distribution.yaml)
    "pinocchio", "eigenpy", "rclpy", "ament_cmake", "ament_cmake_python", "ament_index_python",
    "rosidl_default_generators", "rosidl_default_runtime", "builtin_interfaces", "action_msgs",
    "rcl_interfaces", "rosgraph_msgs", "std_msgs", "sensor_msgs", "geometry_msgs", "nav_msgs",
    "trajectory_msgs", "visualization_msgs", "diagnostic_msgs", "tf2_msgs", "launch",
    "launch_ros", "launch_testing", "launch_testing_ros", "joy", "robot_state_publisher",
    "rviz2",
}
PIP_ONLY = {"example-robot-data", "mujoco", "rosbags", "pygame-ce"}
"""No rosdep key resolves these (in the rosdistro files above: no python3-mujoco(-pip),
python3-rosbags(-pip), python3-pygame-ce-pip, and example-robot-data is not released into
Jazzy); python3-pygame is a key, but for pygame, not the pygame-ce gamepad_bridge is tested with."""


def _keys(manifest: Path) -> set[str]:
    root = ET.parse(manifest).getroot()
    return {e.text.strip() for tag in DEPENDS for e in root.iter(tag) if e.text}


@pytest.mark.parametrize("manifest", MANIFESTS, ids=lambda p: p.parent.name)
def test_every_dependency_is_a_checked_rosdep_key_or_in_the_workspace(manifest: Path) -> None:
    unknown = _keys(manifest) - ROSDEP_KEYS - WORKSPACE
    assert not unknown, f"not a checked rosdep key: {sorted(unknown)} (see this test's docstring)"


def test_what_rosdep_cannot_resolve_is_in_the_pip_requirements() -> None:
    required = {re.split(r"[\s#=<>]", line, maxsplit=1)[0]
                for line in (REPO / "requirements.txt").read_text().splitlines()
                if line and not line.startswith("#")}
    assert required >= PIP_ONLY
    assert not PIP_ONLY & ROSDEP_KEYS
