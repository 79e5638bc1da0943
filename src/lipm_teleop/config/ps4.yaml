# Gamepad profile: Sony DualShock 4 and DualSense on Linux (kernel drivers hid-sony /
# hid-playstation) as the joy package's joy_node (ROS 2 Jazzy, joy 3.x) numbers them.
#   ros2 run joy joy_node
# joy_node reads the pad through SDL2's joystick API: on Linux SDL numbers evdev buttons in key
# code order from BTN_JOYSTICK up (BTN_SOUTH 0x130 < BTN_EAST < BTN_NORTH 0x133 < BTN_WEST <
# BTN_TL ...) and axes in ABS code order (hats excluded); joy_node appends the hat as two axes
# (left/up = +1) and scales every axis by -1/32767 (up and left read +1; L2/R2 read +1 released
# and -1 fully pressed). Sources:
#  - Linux drivers/hid/hid-playstation.c: ps_gamepad_buttons {BTN_WEST square, BTN_NORTH
#    triangle, BTN_EAST circle, BTN_SOUTH cross, BTN_TL L1, BTN_TR R1, BTN_TL2 L2, BTN_TR2 R2,
#    BTN_SELECT share/create, BTN_START options, BTN_THUMBL L3, BTN_THUMBR R3, BTN_MODE PS},
#    axes ABS_X, ABS_Y, ABS_Z (L2), ABS_RX, ABS_RY, ABS_RZ (R2), ABS_HAT0X/Y (hid-sony's DS4
#    mapping gives the same codes); the touchpad is a separate input device;
#  - ros-drivers/joystick_drivers joy/src/joy.cpp (scaling, hats appended to the axes);
#  - teleop_twist_joy config/ps4.config.yaml (L1 = 4, L2 = 6; left stick axes 1/0).
#   buttons: CROSS 0, CIRCLE 1, TRIANGLE 2, SQUARE 3, L1 4, R1 5, L2 6, R2 7, SHARE/CREATE 8,
#            OPTIONS 9, PS 10, L3 11, R3 12
#   axes:    left X 0, left Y 1, L2 2, right X 3, right Y 4, R2 5, d-pad X 6, d-pad Y 7
# Caveat: when SDL can open the pad's /dev/hidraw node (udev rules, e.g. from Steam), its HIDAPI
# driver takes over and joy_node then sees the game_controller.yaml layout instead; set
# SDL_JOYSTICK_HIDAPI=0 for joy_node, or run game_controller_node with game_controller.yaml.
teleop:
  ros__parameters:
    axis_stride_x: 1        # left stick Y: up = +1 = forward
    axis_stride_y: 0        # left stick X: left = +1 = step left
    axis_turn: 3            # right stick X: left = +1, right = -1 = turn right
    scale_stride_x: 0.25
    scale_stride_y: 0.1
    scale_turn: 0.34
    enable_button: 4        # L1, hold to walk
    require_enable_button: true
    walk_button: 0          # CROSS
    stop_button: 1          # CIRCLE
    deadzone: 0.05
    joy_timeout: 0.5
    rate: 20.0
