# Gamepad profile (default): the joy package's game_controller_node (ROS 2 Jazzy, joy 3.x).
#   ros2 run joy game_controller_node
# game_controller_node uses SDL2's game-controller database, so every supported pad (Xbox,
# PlayStation, Switch Pro, F710 ...) gets this one layout. Source: joy/README.md of
# ros-drivers/joystick_drivers (tables "Index | Button" and "Index | Axis"; also
# https://docs.ros.org/en/ros2_packages/jazzy/api/joy/standard_docs/README.html) and
# joy/src/game_controller.cpp (axes scaled by -1/32767, so stick up and left read +1;
# triggers read 0 released and -1 fully pressed).
#   buttons: A/CROSS 0, B/CIRCLE 1, X/SQUARE 2, Y/TRIANGLE 3, BACK 4, GUIDE 5, START 6,
#            LEFTSTICK 7, RIGHTSTICK 8, LEFTSHOULDER 9, RIGHTSHOULDER 10, DPAD up/down/left/right 11-14
#   axes:    LEFTX 0, LEFTY 1, RIGHTX 2, RIGHTY 3, TRIGGERLEFT 4, TRIGGERRIGHT 5
# Right stick pushed right reads -1 on RIGHTX, so scale_turn > 0 turns the robot right
# (negative turn).
# Usable directly as a ROS 2 parameters file: --params-file game_controller.yaml
teleop:
  ros__parameters:
    axis_stride_x: 1        # LEFTY: up = +1 = forward
    axis_stride_y: 0        # LEFTX: left = +1 = step left
    axis_turn: 2            # RIGHTX: left = +1 = counter-clockwise
    scale_stride_x: 0.25    # [m] per step (paper: -0.25 .. +0.25)
    scale_stride_y: 0.1     # [m] per step
    scale_turn: 0.34        # [rad] per step (paper: 0 .. 0.34)
    enable_button: 9        # LEFTSHOULDER (LB / L1), hold to walk
    require_enable_button: true
    walk_button: 0          # A / CROSS
    stop_button: 1          # B / CIRCLE
    deadzone: 0.05
    joy_timeout: 0.5        # [s]
    rate: 20.0              # [Hz]
