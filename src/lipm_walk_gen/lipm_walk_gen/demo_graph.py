"""The node graph ``walk_demo`` starts, as the command lines of installed executables.

The same executables and parameter files as ``launch/walk.launch.py`` names (a test checks
that they agree): ``<prefix>/lib/<package>/<executable>`` (what ``ros2 run`` executes) with
``--ros-args --params-file <share>/config/<file>``, ``-p`` overrides and ``-r`` remaps.

With the simulator (``sim``): ``simulator`` publishes ``/clock`` and the measured
``joint_states``, so the stabilizer's output goes to ``joint_command`` (``-r
joint_states:=joint_command``), and the nodes that stamp or time anything (walk_generator,
stabilizer, teleop, virtual_gamepad) run on its clock (``use_sim_time``): pattern, sensor and
Joy stamps share one time axis even when the simulation runs slower than real time. Before the
first ``/clock`` their timers do not fire (nothing is due), and the event-driven stabilizer
waits for targets; the simulator paces itself on the wall clock, so nothing waits on a cycle.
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
    remaps: tuple[tuple[str, str], ...] = ()  # -r from:=to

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
        for source, target in self.remaps:
            ros_args += ["-r", f"{source}:={target}"]
        return [str(exe), *(["--ros-args", *ros_args] if ros_args else [])]


#: What the stabilizer gets with the simulator: its targets go to the simulator's servo.
SIM_REMAPS = (("joint_states", "joint_command"),)
SIM_TIME = (("use_sim_time", "true"),)
#: The simulator takes a command at the simulated instant it arrives and, after a gap longer
#: than command_extrapolation (its default 10 ms: two command periods), blends from the held
#: posture to the stream again over 1 s. Through ROS on two shared cores the commands arrive
#: with more jitter than that, and each re-blend freezes the robot for a good part of a second
#: (measured: the 5-step test walk stood still and fell at real_time_factor 0.5; with 50 ms it
#: walked at 0.5 and 1). 50 ms bridges the jitter.
SIM_COMMAND_EXTRAPOLATION = ("command_extrapolation", "0.05")


def walk_nodes(
    profile: str, sim: bool = False, real_time_factor: float = 1.0
) -> tuple[NodeSpec, ...]:
    """stabilizer, walk_generator and teleop (with the gamepad ``profile``), in start order;
    with ``sim``, on the clock of the simulator, which comes last (the clock source: the others
    are up when simulated time starts) and runs at ``real_time_factor``."""
    clock = SIM_TIME if sim else ()
    nodes = (
        NodeSpec("lipm_stabilizer", "stabilizer", "stabilizer.yaml", clock,
                 SIM_REMAPS if sim else ()),
        NodeSpec("lipm_walk_gen", "walk_generator", "walk_generator.yaml", clock),
        NodeSpec("lipm_teleop", "teleop", f"{profile}.yaml", (("profile", profile), *clock)),
    )
    if not sim:
        return nodes
    params = (("real_time_factor", f"{real_time_factor:g}"), SIM_COMMAND_EXTRAPOLATION)
    return (*nodes, NodeSpec("lipm_sim", "simulator", "simulator.yaml", params))


def virtual_gamepad(
    scenario: Path, profile: str, min_subscribers: int = 1, sim: bool = False
) -> NodeSpec:
    """The scenario player; it starts once ``min_subscribers`` listen (teleop, a recorder).
    With ``sim`` it plays on the simulator's clock, as teleop and the walk generator run."""
    params = (("scenario", str(scenario)), ("profile", profile))
    if min_subscribers > 1:
        params += (("min_subscribers", str(min_subscribers)),)
    return NodeSpec("lipm_teleop", "virtual_gamepad", params=params + (SIM_TIME if sim else ()))


def domain_id(pid: int) -> int:
    """A ROS domain of this run's own (from its PID), off the default domain 0."""
    return DOMAIN_IDS[pid % len(DOMAIN_IDS)]
