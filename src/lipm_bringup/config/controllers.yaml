# ros2_control controllers for Talos's legs, and the stabilizer's joint list that mirrors them.
#
# Load it into the controller_manager of the robot or its simulator (mujoco_ros2_control,
# gz_ros2_control) and spawn one command controller besides joint_state_broadcaster, then start
# the walk with its interface and name:
#
#   ros2 run controller_manager spawner joint_state_broadcaster leg_trajectory_controller
#   ros2 launch lipm_bringup walk.launch.py command_interface:=joint_trajectory \
#       controller:=leg_trajectory_controller
#
#   leg_trajectory_controller  command_interface:=joint_trajectory
#   leg_position_controller    command_interface:=forward_command
#   leg_effort_controller      command_interface:=forward_command forward_command_interface:=effort
#
# The launch gives this file to the stabilizer too: its joints (the stabilizer section) must be
# the controllers' joints in their order, which a test checks. joint_state_broadcaster then
# publishes the measured joint_states; the stabilizer publishes none in these modes.
controller_manager:
  ros__parameters:
    update_rate: 1000  # [Hz]
    joint_state_broadcaster:
      type: joint_state_broadcaster/JointStateBroadcaster
    leg_trajectory_controller:
      type: joint_trajectory_controller/JointTrajectoryController
    leg_position_controller:
      type: forward_command_controller/ForwardCommandController
    leg_effort_controller:
      type: forward_command_controller/ForwardCommandController

leg_trajectory_controller:
  ros__parameters:
    joints: [leg_left_1_joint, leg_left_2_joint, leg_left_3_joint, leg_left_4_joint, leg_left_5_joint, leg_left_6_joint,
             leg_right_1_joint, leg_right_2_joint, leg_right_3_joint, leg_right_4_joint, leg_right_5_joint, leg_right_6_joint]
    command_interfaces: [position]
    state_interfaces: [position, velocity]
    # each command is one point the stabilizer streams at 200 Hz, reached while still moving
    allow_nonzero_velocity_at_trajectory_end: true

leg_position_controller:
  ros__parameters:
    joints: [leg_left_1_joint, leg_left_2_joint, leg_left_3_joint, leg_left_4_joint, leg_left_5_joint, leg_left_6_joint,
             leg_right_1_joint, leg_right_2_joint, leg_right_3_joint, leg_right_4_joint, leg_right_5_joint, leg_right_6_joint]
    interface_name: position

leg_effort_controller:
  ros__parameters:
    joints: [leg_left_1_joint, leg_left_2_joint, leg_left_3_joint, leg_left_4_joint, leg_left_5_joint, leg_left_6_joint,
             leg_right_1_joint, leg_right_2_joint, leg_right_3_joint, leg_right_4_joint, leg_right_5_joint, leg_right_6_joint]
    interface_name: effort

stabilizer:
  ros__parameters:
    joints: [leg_left_1_joint, leg_left_2_joint, leg_left_3_joint, leg_left_4_joint, leg_left_5_joint, leg_left_6_joint,
             leg_right_1_joint, leg_right_2_joint, leg_right_3_joint, leg_right_4_joint, leg_right_5_joint, leg_right_6_joint]
