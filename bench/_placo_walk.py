"""PlaCo's walk of ``bench_walk_core.py``'s 20-step walk, timed per 200 Hz tick.

    PLACO_PYTHON bench/_placo_walk.py RUNS CLOCK   (CLOCK: wall or cpu)

Run by a Python that has ``placo`` (pip install placo; not a dependency of this workspace).
PlaCo's ``WalkPatternGenerator`` plans 20 steps of 0.1 m (``FootstepsPlannerRepetitive``) with
T_s 0.8 s, T_dbl 0.2 s and a CoM at 0.87 m on a minimal biped URDF written here (a trunk and
two legs, soles 0.21 x 0.13 m, 0.17 m apart); each tick of each run calls the four getters a
consumer needs (both soles, CoM, trunk orientation). Prints the cost of every tick [ns].
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import placo  # type: ignore[import-not-found]

_LINK = ('<link name="{0}"><inertial><origin xyz="0 0 {1}"/><mass value="{2}"/><inertia ixx="0.1" '
         'iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>')
_JOINT = ('<joint name="{0}" type="revolute"><parent link="{1}"/><child link="{2}"/>'
          '<origin xyz="0 {3} {4}"/><axis xyz="0 1 0"/>'
          '<limit lower="-1" upper="1" effort="100" velocity="10"/></joint>')
URDF = "".join((
    '<?xml version="1.0"?><robot name="biped">',
    _LINK.format("trunk", 0, 30), _LINK.format("left_leg", -0.4, 3),
    _LINK.format("right_leg", -0.4, 3), _LINK.format("left_foot", 0, 1),
    _LINK.format("right_foot", 0, 1),
    _JOINT.format("left_hip", "trunk", "left_leg", 0.085, 0),
    _JOINT.format("right_hip", "trunk", "right_leg", -0.085, 0),
    _JOINT.format("left_ankle", "left_leg", "left_foot", 0, -0.9),
    _JOINT.format("right_ankle", "right_leg", "right_foot", 0, -0.9),
    "</robot>",
))


def main() -> int:
    runs, clock_name = int(sys.argv[1]), sys.argv[2]
    clock = time.thread_time_ns if clock_name == "cpu" else time.perf_counter_ns
    with tempfile.TemporaryDirectory() as folder:
        urdf = Path(folder) / "robot.urdf"
        urdf.write_text(URDF)
        robot = placo.HumanoidRobot(str(urdf))
    p = placo.HumanoidParameters()
    p.single_support_duration = 0.8
    p.double_support_ratio = 0.2 / 0.8
    p.startend_double_support_ratio = 1.0
    p.planned_timesteps = 500
    p.walk_com_height = 0.87
    p.feet_spacing = 0.17
    p.foot_length, p.foot_width = 0.21, 0.13
    p.walk_foot_height = 0.05
    robot.update_kinematics()
    generator = placo.WalkPatternGenerator(robot, p)
    planner = placo.FootstepsPlannerRepetitive(p)
    planner.configure(0.1, 0.0, 0.0, 20)
    steps = planner.plan(placo.HumanoidRobot_Side.left, robot.get_T_world_left(),
                         robot.get_T_world_right())
    supports = placo.FootstepsPlanner.make_supports(steps, 0.0, True, p.has_double_support(),
                                                    True)
    walk = generator.plan(supports, robot.com_world(), 0.0)
    costs: list[int] = []
    for run in range(runs + 1):  # the first one warms up
        k = 0
        while (t := walk.t_start + k / 200.0) <= walk.t_end:
            start = clock()
            walk.get_T_world_left(t)
            walk.get_T_world_right(t)
            walk.get_p_world_CoM(t)
            walk.get_R_world_trunk(t)
            cost = clock() - start
            if run:
                costs.append(cost)
            k += 1
    print(" ".join(map(str, costs)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
