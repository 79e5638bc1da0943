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
      lipm_teleop/config/scenarios (paper_experiment, circle, plans_and_goals) or a scenario file
  sim:
    default: "false"
    description: walk the MuJoCo simulation of the robot (lipm_sim's simulator), on its clock
  real_time_factor:
    default: "1.0"
    description: with sim, simulated seconds per wall-clock second
  frame_id:
    default: odom
    description: >-
      the walk's fixed frame (REP-105 odom): the walk generator's poses and markers, the
      parent of the base on /tf
  base_frame:
    default: base_link
    description: the base's frame on /tf and odom, the robot model's root link
  footprint_frame:
    default: base_footprint
    description: REP-120 frame on the floor under the base ("" = none)
  publish_tf:
    default: "true"
    description: >-
      the stabilizer publishes frame_id -> base_frame on /tf (false where a state estimator
      does)
  command_interface:
    default: joint_states
    description: >-
      the stabilizer's joint command: joint_states (JointState), joint_trajectory
      (JointTrajectory for a joint_trajectory_controller) or forward_command
      (Float64MultiArray for a forward_command_controller); not with sim, whose servo takes
      joint_states
  forward_command_interface:
    default: position
    description: with forward_command, send the positions or the efforts
  controller:
    default: ""
    description: >-
      the ros2_control controller that takes the command: its topic
      /CONTROLLER/joint_trajectory or /CONTROLLER/commands ("" = the stabilizer's own
      joint_trajectory or commands)
  controllers_file:
    default: $(find-pkg-share lipm_bringup)/config/controllers.yaml
    description: >-
      parameter file holding the stabilizer's joints, the controller's in its order (the
      example: Talos's legs)

nodes:
  - package: lipm_stabilizer
    executable: stabilizer
    parameters:
      - $(find-pkg-share lipm_stabilizer)/config/stabilizer.yaml
      - $(var controllers_file)
      - use_sim_time: $(var sim)
        command_interface: $(var command_interface)
        forward_command_interface: $(var forward_command_interface)
        publish_tf: $(var publish_tf)
        base_frame: $(var base_frame)
        footprint_frame: $(var footprint_frame)
    remappings:
      # With the simulator the joint targets go to its servo; joint_states is its measurement.
      - {from: joint_states, to: joint_command, if: sim}
      - {from: joint_trajectory, to: /$(var controller)/joint_trajectory, if: controller}
      - {from: commands, to: /$(var controller)/commands, if: controller}

  - package: lipm_walk_gen
    executable: walk_generator
    parameters:
      - $(find-pkg-share lipm_walk_gen)/config/walk_generator.yaml
      - use_sim_time: $(var sim)
        frame_id: $(var frame_id)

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
