# The walk's node graph: launch/walk.launch.py and walk_demo (make demo) both start it from here.
#
# arguments: the launch arguments (ros2 launch lipm_bringup walk.launch.py NAME:=VALUE; walk_demo
#   sets them from its options). Values are strings; switches are "true" or "false".
# nodes: started in this order, each as `ros2 run PACKAGE EXECUTABLE` would start it, with
#   `parameters` (parameter files, then name: value pairs, in that order) and `remappings`.
#   In a string, $(var NAME) is the value of an argument and $(find-pkg-share PACKAGE) that
#   package's share directory. `if: NAME` starts a node, or applies a remapping, only when the
#   argument NAME is true (a switch) or not empty.
arguments:
  profile:
    default: game_controller
    description: >-
      gamepad profile of teleop and the virtual gamepad: a name in lipm_teleop/config
      (game_controller, xbox, ps4, f710) or a path to a profile file
  scenario:
    default: ""
    description: >-
      play this scenario with virtual_gamepad instead of a gamepad: a name in
      lipm_teleop/config/scenarios (paper_experiment, circle) or a scenario file
  sim:
    default: "false"
    description: walk the MuJoCo simulation of the robot (lipm_sim's simulator), on its clock
  real_time_factor:
    default: "1.0"
    description: with sim, simulated seconds per wall-clock second

nodes:
  - package: lipm_stabilizer
    executable: stabilizer
    parameters:
      - $(find-pkg-share lipm_stabilizer)/config/stabilizer.yaml
      - use_sim_time: $(var sim)
    remappings:
      # With the simulator the joint targets go to its servo; joint_states is its measurement.
      - {from: joint_states, to: joint_command, if: sim}

  - package: lipm_walk_gen
    executable: walk_generator
    parameters:
      - $(find-pkg-share lipm_walk_gen)/config/walk_generator.yaml
      - use_sim_time: $(var sim)

  - package: lipm_teleop
    executable: teleop
    parameters:
      - profile: $(var profile)
        use_sim_time: $(var sim)

  # The clock source comes after the nodes that follow its clock: they are up when time starts.
  - package: lipm_sim
    executable: simulator
    if: sim
    parameters:
      - $(find-pkg-share lipm_sim)/config/simulator.yaml
      - real_time_factor: $(var real_time_factor)
        # Commands reach the servo through ROS with more jitter than the default 10 ms bridges,
        # and after each gap it blends from the held posture again, freezing the robot.
        command_extrapolation: 0.05

  - package: lipm_teleop
    executable: virtual_gamepad
    if: scenario
    parameters:
      - scenario: $(var scenario)
        profile: $(var profile)
        use_sim_time: $(var sim)
