# Walk generator defaults: Talos (example-robot-data talos_reduced_box: sole 0.21 x 0.13 m),
# paper experiment timing 0.7 + 0.1 s per step (section 4.3).
walk_generator:
  ros__parameters:
    rate: 200.0
    frame_id: odom
    single_support_time: 0.7
    double_support_time: 0.1
    com_height: 0.85
    step_width: 0.17
    weight_position: 10.0
    weight_velocity: 1.0
    swing_height: 0.05
    foot_length: 0.21
    foot_width: 0.13
    max_stride_x: 0.25
    max_stride_y: 0.08
    max_turn: 0.34
    plane_slope_x: 0.0
    plane_slope_y: 0.0
    command_timeout: 0.5
    gravity: 9.81
    min_foot_separation: 0.02
    weight_shift_time: 0.8
    stance_wait: 3.0
