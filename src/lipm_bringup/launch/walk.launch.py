"""Walk the robot from a gamepad: teleop -> walk_generator -> stabilizer, seen in RViz.

    ros2 launch lipm_bringup walk.launch.py                                  # a gamepad (joy)
    ros2 launch lipm_bringup walk.launch.py scenario:=paper_experiment       # virtual gamepad
    ros2 launch lipm_bringup walk.launch.py profile:=xbox joy_executable:=joy_node
    ros2 launch lipm_bringup walk.launch.py sim:=true scenario:=paper_experiment   # MuJoCo

The walk's nodes and their arguments are ``config/walk_graph.yaml``, which ``walk_demo`` starts
too. This file adds what the demo does not run: the gamepad driver (the joy package),
robot_state_publisher and RViz. Each of them starts only where its package is installed; where
it is not, the launch says so and goes on without it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ament_index_python.packages import PackageNotFoundError, get_package_prefix
from launch import Condition, LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.frontend.parse_substitution import parse_substitution
from launch.logging import get_logger
from launch.substitutions import (
    AndSubstitution,
    FileContent,
    IfElseSubstitution,
    LaunchConfiguration,
    NotEqualsSubstitution,
    NotSubstitution,
    PathJoinSubstitution,
)
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

from lipm_bringup.graph import Argument, load_graph

CONFIG = Path(__file__).resolve().parents[1] / "config"
TALOS_URDF = ("robots", "talos_data", "robots", "talos_reduced.urdf")  # in example-robot-data

# Launch arguments of the pieces outside the walk graph.
ARGUMENTS = {
    "use_joy": ("true", "start the joy package's gamepad driver (unless a scenario plays)"),
    "joy_executable": ("game_controller_node",
                       "joy driver: game_controller_node (profile game_controller) or joy_node "
                       "(profiles xbox, ps4, f710)"),
    "use_robot_state_publisher": ("true", "start robot_state_publisher with the Talos URDF"),
    "use_rviz": ("true", "start rviz2 with lipm_bringup/config/walk.rviz"),
}


def _switch(name: str, graph_arguments: dict[str, Argument]) -> Any:
    """The substitution that is 'true' when argument ``name`` holds (see walk_graph.yaml)."""
    value = LaunchConfiguration(name)
    return value if graph_arguments[name].is_switch else NotEqualsSubstitution(value, "")


def _value(value: Any) -> Any:
    return parse_substitution(value) if isinstance(value, str) else value


def _walk_node(node: dict[str, Any], arguments: dict[str, Argument]) -> Node:
    parameters: list[Any] = []
    for entry in node.get("parameters", []):
        if isinstance(entry, str):
            parameters.append(_value(entry))
        else:
            parameters.append({name: _value(value) for name, value in entry.items()})
    remappings = []
    for remap in node.get("remappings", []):
        source, target = _value(remap["from"]), _value(remap["to"])
        if "if" in remap:
            target = IfElseSubstitution(_switch(remap["if"], arguments), target, source)
        remappings.append((source, target))
    condition = IfCondition(_switch(node["if"], arguments)) if "if" in node else None
    return Node(package=node["package"], executable=node["executable"], output="screen",
                parameters=parameters, remappings=remappings, condition=condition)


def _installed(wanted: Any, package: str, *needs: str) -> Condition:
    """True when ``wanted`` is and ``package`` and what it ``needs`` are installed; a missing
    package is logged."""
    enabled = IfCondition(wanted)

    def predicate(context: LaunchContext) -> bool:
        if not enabled.evaluate(context):
            return False
        missing = []
        for name in (package, *needs):
            try:
                get_package_prefix(name)
            except PackageNotFoundError:
                missing.append(name)
        if missing:
            get_logger("walk.launch").warning(
                f"{package} not started: {', '.join(missing)} not installed")
        return not missing

    return Condition(predicate=predicate)


def generate_launch_description() -> LaunchDescription:
    graph = load_graph()
    arguments = graph.arguments
    declared = [
        DeclareLaunchArgument(a.name, default_value=_value(a.default), description=a.description)
        for a in arguments.values()
    ] + [DeclareLaunchArgument(name, default_value=default, description=description)
         for name, (default, description) in ARGUMENTS.items()]
    sim_time = {"use_sim_time": LaunchConfiguration("sim")}
    urdf = PathJoinSubstitution([FindPackageShare("example-robot-data"), *TALOS_URDF])
    others = [
        Node(package="joy", executable=LaunchConfiguration("joy_executable"),
             parameters=[sim_time],
             condition=_installed(AndSubstitution(
                 LaunchConfiguration("use_joy"),
                 NotSubstitution(_switch("scenario", arguments))), "joy")),
        Node(package="robot_state_publisher", executable="robot_state_publisher",
             parameters=[sim_time, {"robot_description": ParameterValue(FileContent(urdf),
                                                                         value_type=str)}],
             condition=_installed(LaunchConfiguration("use_robot_state_publisher"),
                                  "robot_state_publisher", "example-robot-data")),
        Node(package="rviz2", executable="rviz2", parameters=[sim_time],
             arguments=["-d", str(CONFIG / "walk.rviz")],
             condition=_installed(LaunchConfiguration("use_rviz"), "rviz2")),
    ]
    return LaunchDescription(
        declared + [_walk_node(node, arguments) for node in graph.nodes] + others
    )
