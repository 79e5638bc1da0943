"""The launch file starts the walk graph as walk_demo starts it, and leaves out what is missing.

Its launch description is expanded with ROS 2's launch, without starting anything, for several
argument sets: the walk nodes it would start, with their parameter files, parameters and
remappings, are those ``lipm_bringup.graph`` resolves from the same ``walk_graph.yaml``. Skipped
where ROS 2's launch is not installed.
"""

from __future__ import annotations

import importlib.util
import itertools
from pathlib import Path
from typing import Any

import pytest
import yaml

pytest.importorskip("launch_ros")

from launch import LaunchContext
from launch.actions import DeclareLaunchArgument
from launch.utilities import (
    normalize_to_list_of_substitutions,
    perform_substitutions,
)
from launch_ros.actions import Node

from lipm_bringup.graph import load_graph
from ros_harness import INSTALL

pytestmark = pytest.mark.unit

LAUNCH_FILE = INSTALL / "lipm_bringup" / "share" / "lipm_bringup" / "launch" / "walk.launch.py"
OURS = ("lipm_stabilizer", "lipm_walk_gen", "lipm_teleop", "lipm_sim")


def _description() -> Any:
    spec = importlib.util.spec_from_file_location("walk_launch", LAUNCH_FILE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.generate_launch_description()


def _started(arguments: dict[str, str]) -> dict[str, tuple[list[str], dict[str, str], list]]:
    """Executable -> (parameter files, parameters, remappings) of the walk nodes it starts."""
    context = LaunchContext()
    description = _description()
    for entity in description.entities:
        if isinstance(entity, DeclareLaunchArgument):
            value = arguments.get(entity.name)
            context.launch_configurations[entity.name] = (
                value if value is not None else perform_substitutions(
                    context, entity.default_value))
    started = {}
    for node in description.entities:
        if not isinstance(node, Node) or node.node_package not in OURS:
            continue
        if node.condition is not None and not node.condition.evaluate(context):
            continue
        node._perform_substitutions(context)
        cmd = [perform_substitutions(context, normalize_to_list_of_substitutions(part))
               for part in node.cmd]
        files, params, remaps = [], {}, []
        for flag, value in itertools.pairwise(cmd):
            if flag == "--params-file":
                doc = yaml.safe_load(Path(value).read_text())
                if "/**" in doc:  # a file launch made of the node's name: value pairs
                    params.update({k: _text(v) for k, v in doc["/**"]["ros__parameters"].items()})
                else:
                    files.append(value)
            elif flag == "-r":
                remaps.append(tuple(value.split(":=")))
        remaps = [(a, b) for a, b in remaps if a != b]  # a remapping that applies only with `if`
        started[node.node_executable] = (files, params, remaps)
    return started


def _text(value: Any) -> str:
    return ("true" if value else "false") if isinstance(value, bool) else str(value)


@pytest.mark.parametrize("arguments", [
    {},
    {"scenario": "paper_experiment", "profile": "xbox"},
    {"scenario": "circle", "sim": "true", "real_time_factor": "0.5"},
    {"command_interface": "forward_command", "forward_command_interface": "effort",
     "controller": "leg_effort_controller", "frame_id": "world", "footprint_frame": ""},
])
def test_it_starts_the_walk_graph_as_walk_demo_does(arguments: dict[str, str]) -> None:
    from ament_index_python.packages import get_package_share_directory

    expected = {
        spec.executable: (list(spec.params_files), dict(spec.params), list(spec.remaps))
        for spec in load_graph().resolve(arguments, share=get_package_share_directory)
    }
    started = _started({**arguments, "use_joy": "false"})
    assert list(started) == list(expected)
    for exe, (files, params, remaps) in started.items():
        want_files, want_params, want_remaps = expected[exe]
        assert files == want_files, exe
        assert remaps == want_remaps, exe
        assert {k: yaml.safe_load(v) for k, v in params.items()} == {
            k: yaml.safe_load(v) for k, v in want_params.items()}, exe
