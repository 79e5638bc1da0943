# Gamepad profile: Xbox 360 / Xbox One / Series pads on USB (Linux kernel driver xpad) as the
# joy package's joy_node (ROS 2 Jazzy, joy 3.x) numbers them.
#   ros2 run joy joy_node
# joy_node reads the pad through SDL2's joystick API: on Linux SDL numbers evdev buttons in key
# code order from BTN_JOYSTICK up and axes in ABS code order (hats excluded); joy_node appends
# each hat as two axes (left/up = +1) and scales every axis by -1/32767 (up and left read +1;
# triggers read +1 released and -1 fully pressed). Sources:
#  - Linux drivers/input/joystick/xpad.c: xpad_common_btn {BTN_A, BTN_B, BTN_X, BTN_Y,
#    BTN_START, BTN_SELECT, BTN_THUMBL, BTN_THUMBR}, xpad360_btn {BTN_TL, BTN_TR, BTN_MODE},
#    xpad_abs {ABS_X, ABS_Y, ABS_RX, ABS_RY}, xpad_abs_triggers {ABS_Z, ABS_RZ},
#    xpad_abs_pad {ABS_HAT0X, ABS_HAT0Y};
#  - ros-drivers/joystick_drivers joy/src/joy.cpp (scaling, hats appended to the axes).
#   buttons: A 0, B 1, X 2, Y 3, LB 4, RB 5, BACK 6, START 7, GUIDE 8, LEFT STICK 9, RIGHT STICK 10
#   axes:    left X 0, left Y 1, LT 2, right X 3, right Y 4, RT 5, d-pad X 6, d-pad Y 7
# (teleop_twist_joy's xbox.config.yaml uses axes 1/0 for the left stick as here; its
# enable_button 2 "Left trigger button" does not match xpad, where 2 is X.)
# Xbox pads over Bluetooth (hid-microsoft / xpadneo) number differently: use game_controller.yaml.
teleop:
  ros__parameters:
    axis_stride_x: 1        # left stick Y: up = +1 = forward
    axis_stride_y: 0        # left stick X: left = +1 = step left
    axis_turn: 3            # right stick X: left = +1, right = -1 = turn right
    scale_stride_x: 0.25
    scale_stride_y: 0.1
    scale_turn: 0.34
    enable_button: 4        # LB, hold to walk
    require_enable_button: true
    walk_button: 0          # A
    stop_button: 1          # B
    deadzone: 0.05
    joy_timeout: 0.5
    rate: 20.0
