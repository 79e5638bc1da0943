"""Walk the robot from a gamepad: teleop -> walk_generator -> stabilizer, shown in RViz.

    ros2 launch lipm_walk_gen walk.launch.py                            # a gamepad (joy)
    ros2 launch lipm_walk_gen walk.launch.py scenario:=paper_experiment # the virtual gamepad
    ros2 launch lipm_walk_gen walk.launch.py profile:=xbox joy_executable:=joy_node use_rviz:=false
    ros2 launch lipm_walk_gen walk.launch.py sim:=true scenario:=paper_experiment  # MuJoCo

The nodes get the shipped parameter files (config/ of each package), as ``walk_demo`` starts
them; ``robot_state_publisher`` gets the stabilizer's robot URDF (example-robot-data's Talos).
With ``sim:=true`` the MuJoCo ``simulator`` (lipm_sim) closes the loop as ``walk_demo --sim``
runs it: the stabilizer's ``joint_states`` go to ``joint_command``, ``joint_states`` is the
simulator's measurement, and every node runs on its ``/clock`` (``use_sim_time``).
"""

from __future__ import annotations

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

ARGUMENTS = (
    ("profile", "game_controller",
     "gamepad profile: lipm_teleop/config/<profile>.yaml (game_controller, xbox, ps4, f710)"),
    ("use_joy", "true", "start the joy package's gamepad driver (unless scenario is set)"),
    ("joy_executable", "game_controller_node",
     "joy driver: game_controller_node (profile game_controller) or joy_node (xbox, ps4, f710)"),
    ("scenario", "",
     "play this scenario with virtual_gamepad instead of a gamepad: a name in "
     "lipm_teleop/config/scenarios (paper_experiment, circle) or a YAML file"),
    ("use_rviz", "true", "start rviz2 with lipm_walk_gen/config/walk.rviz"),
    ("sim", "false", "walk the MuJoCo simulation (lipm_sim's simulator) on its clock"),
    ("real_time_factor", "1.0", "with sim: simulated seconds per wall-clock second"),
)


def _config(package: str, name: str) -> str:
    return os.path.join(get_package_share_directory(package), "config", name)


def _robot_description() -> str:
    from lipm_stabilizer.robot_model import resolve_robot_files

    urdf, _ = resolve_robot_files("talos", "", "")
    return urdf.read_text()


def _nodes(context: LaunchContext) -> list[Node]:
    def arg(name: str) -> str:
        return LaunchConfiguration(name).perform(context)

    def flag(name: str) -> bool:
        return arg(name).lower() in ("true", "1", "yes")

    profile, scenario, sim = arg("profile"), arg("scenario"), flag("sim")
    clock = {"use_sim_time": sim}
    nodes = [
        Node(package="lipm_stabilizer", executable="stabilizer", output="screen",
             parameters=[_config("lipm_stabilizer", "stabilizer.yaml"), {"use_sim_time": sim}],
             remappings=[("joint_states", "joint_command")] if sim else []),
        Node(package="lipm_walk_gen", executable="walk_generator", output="screen",
             parameters=[_config("lipm_walk_gen", "walk_generator.yaml"),
                         {"use_sim_time": sim}]),
        Node(package="lipm_teleop", executable="teleop", output="screen",
             parameters=[_config("lipm_teleop", f"{profile}.yaml"),
                         {"profile": profile, "use_sim_time": sim}]),
        Node(package="robot_state_publisher", executable="robot_state_publisher",
             parameters=[{"robot_description": _robot_description()}, clock]),
    ]
    if sim:
        # command_extrapolation: see lipm_walk_gen.demo_graph.SIM_COMMAND_EXTRAPOLATION
        nodes.append(Node(package="lipm_sim", executable="simulator", output="screen",
                          parameters=[_config("lipm_sim", "simulator.yaml"),
                                      {"real_time_factor": float(arg("real_time_factor")),
                                       "command_extrapolation": 0.05}]))
    if scenario:
        nodes.append(Node(package="lipm_teleop", executable="virtual_gamepad", output="screen",
                          parameters=[{"scenario": scenario, "profile": profile,
                                       "use_sim_time": sim}]))
    elif flag("use_joy"):
        nodes.append(Node(package="joy", executable=arg("joy_executable")))
    if flag("use_rviz"):
        nodes.append(Node(package="rviz2", executable="rviz2", parameters=[clock],
                          arguments=["-d", _config("lipm_walk_gen", "walk.rviz")]))
    return nodes


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription(
        [DeclareLaunchArgument(name, default_value=default, description=description)
         for name, default, description in ARGUMENTS]
        + [OpaqueFunction(function=_nodes)]
    )
