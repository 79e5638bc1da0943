# Gamepad profile: Logitech F710 wireless gamepad with its back switch on X (XInput mode), as
# the joy package's joy_node (ROS 2 Jazzy, joy 3.x) numbers it on Linux.
#   ros2 run joy joy_node
# In X mode the F710 (USB id 046d:c21f) is an Xbox 360 pad to the kernel's xpad driver, so it
# has the Xbox layout (see xbox.yaml for how SDL2 and joy_node number xpad's codes). Sources:
#  - Linux drivers/input/joystick/xpad.c (device table entry { 0x046d, 0xc21f, "Logitech
#    Gamepad F710", 0, XTYPE_XBOX360 }; button and axis lists as in xbox.yaml);
#  - teleop_twist_joy config/logitech-F710.config.yaml: left stick vertical 1, horizontal 0,
#    enable_button 4 "Left shoulder button", 5 "Right shoulder button".
#   buttons: A 0, B 1, X 2, Y 3, LB 4, RB 5, BACK 6, START 7, LOGITECH 8, LEFT STICK 9,
#            RIGHT STICK 10
#   axes:    left X 0, left Y 1, LT 2, right X 3, right Y 4, RT 5, d-pad X 6, d-pad Y 7
# In D mode (DirectInput, switch on D) the F710 is a HID joystick with a different layout:
# not covered by this profile.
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
