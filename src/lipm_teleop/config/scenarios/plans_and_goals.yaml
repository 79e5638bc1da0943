# A footstep plan and two WalkTo goals, the gamepad idle throughout (no button, sticks neutral):
# teleop keeps repeating the same standing command, which does not take the walk back from a
# plan or a goal (see the walk generator's sources of commands).
#
# The plan starts from rest on the walk generator's start stance, the feet at (0, +-0.085, 0)
# in odom (as walk_demo starts it: the stabilizer has no stance to give yet), either foot first.
# Its 12 footholds were laid out with lipm_walk_gen.walk_to.plan_to for the shipped limits
# (step width 0.17 m, max_stride_x 0.25 m, max_stride_y 0.08 m, max_turn 0.34 rad): six steps
# forward turning left by 0.1 rad each, to the walking frame (0.8, 0.3, 0.6); then, from the
# left foot on, five turning back right by 0.12 rad each while the right foot sidesteps out by
# up to 0.14 m beyond the step width; the closing step sets the left foot beside the right at
# 0.17 m, the walking frame at rest on (1.1, 0.1, 0). tests/teleop/test_teleop_scenario.py
# checks the plan with footstep_plan.check_plan and that each event finds the walk at rest.
#
# Timeline (0.8 s per step, about 1.5 s for the start's weight shift and the final one): the
# plan at 1 s is walked by about 12 s; the goal 1 m ahead (base_link: the walking frame when
# it arrives) at 14 s takes 5 footholds, at rest by about 20 s; the goal 1 m behind it, turned
# by 180 degrees, at 22 s takes 21 footholds, at rest by about 40.5 s. The scenario ends at 44 s;
# the virtual gamepad then still waits for a goal's result (result_timeout) before it exits.
description: a 12-foothold plan with turns and a sidestep, then WalkTo 1 m ahead, then 1 m behind turned by 180 degrees
duration: 44.0
frames:
  - time: 0.0
    note: idle gamepad, the robot standing on its start stance
  - time: 1.0
    plan:
      - {side: left, x: 0.1343, y: 0.1087, yaw: 0.1000}
      - {side: right, x: 0.3019, y: -0.0377, yaw: 0.2000}
      - {side: left, x: 0.3950, y: 0.1789, yaw: 0.3000}
      - {side: right, x: 0.5884, y: 0.0687, yaw: 0.4000}
      - {side: left, x: 0.6366, y: 0.2994, yaw: 0.5000}
      - {side: right, x: 0.8480, y: 0.2298, yaw: 0.6000}
      - {side: left, x: 0.8003, y: 0.3991, yaw: 0.4800}
      - {side: right, x: 0.9691, y: 0.1344, yaw: 0.3600}
      - {side: left, x: 0.9631, y: 0.3101, yaw: 0.2400}
      - {side: right, x: 1.0641, y: 0.0128, yaw: 0.1200}
      - {side: left, x: 1.1000, y: 0.1850, yaw: 0.0000}
      - {side: right, x: 1.1000, y: 0.0150, yaw: 0.0000}
    note: left turn, then a right turn with a sidestep to the right; at rest on (1.1, 0.1, 0)
  - time: 14.0
    goal: {x: 1.0, y: 0.0, yaw: 0.0, frame: base_link}
    note: 1 m straight ahead of where the plan left the robot
  - time: 22.0
    goal: {x: -1.0, y: 0.0, yaw: 3.14159265, frame: base_link, position_tolerance: 0.02, yaw_tolerance: 0.035}
    note: 1 m behind, facing back; the tolerances as the action's defaults, given explicitly
