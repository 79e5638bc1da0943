# Parameters of the simulator node (lipm_sim); ranges and meanings: params.py.
simulator:
  ros__parameters:
    robot: "talos"  # robot model from example-robot-data (ignored if urdf_path is set)
    urdf_path: ""  # URDF file of another biped, with collision boxes under the feet
    srdf_path: ""  # SRDF file holding reference_posture and rotor_params
    reference_posture: "half_sitting"  # SRDF group state the robot starts in, soles on the floor ('' = URDF zero)
    left_foot_frame: "left_sole_link"  # left sole frame (on the ground plane)
    right_foot_frame: "right_sole_link"  # right sole frame (on the ground plane)
    imu_frame: "imu_link"  # model frame the IMU is fixed to
    frame_id: "odom"  # world frame of the ground truth (the walk's odom frame: feet centred on its origin)
    timestep: 0.001  # physics and joint servo period [s]
    rate: 200.0  # publishing rate of joint_states, imu, wrenches, ground truth [Hz]
    real_time_factor: 1.0  # simulated seconds per wall-clock second
    leg_kp: 3000.0  # servo stiffness of the leg joints [N m/rad]
    leg_kd: 100.0  # servo damping of the leg joints [N m s/rad]
    upper_body_kp: 1000.0  # servo stiffness of the other joints [N m/rad]
    upper_body_kd: 30.0  # servo damping of the other joints [N m s/rad]
    command_extrapolation: 0.01  # how long the servo moves on at the last commanded velocity before holding [s]
    start_blend_time: 1.0  # when commands (re)start, blend from the held posture to them over this time [s]
    floor_slope_x: 0.0  # floor z = slope_x x + slope_y y (the walk's plane_slope_x)
    floor_slope_y: 0.0  # floor slope along y (the walk's plane_slope_y)
    friction: 1.0  # sole-floor friction coefficient
    fall_height: 0.8  # base height above the floor under which the robot has fallen [m]
    push_time: 0.0  # simulated time of the push (with a non-zero impulse) [s]
    push_impulse_x: 0.0  # push on the base along world x [N s]
    push_impulse_y: 0.0  # push on the base along world y [N s]
    push_duration: 0.1  # the push's constant force lasts this long [s]
