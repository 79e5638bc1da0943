"""The node graph ``walk_demo`` starts, as the command lines of installed executables.

The same executables and parameter files as ``launch/walk.launch.py`` names (a test checks
that they agree): ``<prefix>/lib/<package>/<executable>`` (what ``ros2 run`` executes) with
``--ros-args --params-file <share>/config/<file>``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ament_index_python.packages import get_package_prefix, get_package_share_directory

#: Domain ids the demo picks from (Linux: 0..101 are safe; 0 is everyone's default).
DOMAIN_IDS = range(1, 100)


@dataclass(frozen=True)
class NodeSpec:
    package: str
    executable: str
    config: str = ""  # parameters file in share/<package>/config ('' = none)
    params: tuple[tuple[str, str], ...] = ()  # -p name:=value overrides

    def argv(
        self,
        prefix: Callable[[str], str] = get_package_prefix,
        share: Callable[[str], str] = get_package_share_directory,
    ) -> list[str]:
        exe = Path(prefix(self.package)) / "lib" / self.package / self.executable
        ros_args = []
        if self.config:
            config = Path(share(self.package)) / "config" / self.config
            ros_args += ["--params-file", str(config)]
        for name, value in self.params:
            ros_args += ["-p", f"{name}:={value}"]
        return [str(exe), *(["--ros-args", *ros_args] if ros_args else [])]


def walk_nodes(profile: str) -> tuple[NodeSpec, ...]:
    """stabilizer, walk_generator and teleop (with the gamepad ``profile``), in start order."""
    return (
        NodeSpec("lipm_stabilizer", "stabilizer", "stabilizer.yaml"),
        NodeSpec("lipm_walk_gen", "walk_generator", "walk_generator.yaml"),
        NodeSpec("lipm_teleop", "teleop", f"{profile}.yaml", (("profile", profile),)),
    )


def virtual_gamepad(scenario: Path, profile: str, min_subscribers: int = 1) -> NodeSpec:
    """The scenario player; it starts once ``min_subscribers`` listen (teleop, a recorder)."""
    params = (("scenario", str(scenario)), ("profile", profile))
    if min_subscribers > 1:
        params += (("min_subscribers", str(min_subscribers)),)
    return NodeSpec("lipm_teleop", "virtual_gamepad", params=params)


def domain_id(pid: int) -> int:
    """A ROS domain of this run's own (from its PID), off the default domain 0."""
    return DOMAIN_IDS[pid % len(DOMAIN_IDS)]
