# Parameters of the stabilizer node (lipm_stabilizer); ranges and meanings: params.py / README.
stabilizer:
  ros__parameters:
    robot: "talos"  # robot model from example-robot-data (ignored if urdf_path is set)
    urdf_path: ""  # URDF file of another biped (overrides robot)
    srdf_path: ""  # SRDF file holding reference_posture (with urdf_path)
    reference_posture: "half_sitting"  # SRDF group state for the joints the IK does not move ('' = URDF zero)
    left_foot_frame: "left_sole_link"  # left sole frame (on the ground plane)
    right_foot_frame: "right_sole_link"  # right sole frame (on the ground plane)
    imu_frame: "imu_link"  # model frame whose orientation the IMU reports
    rate: 200.0  # tick rate of the walk targets [Hz] (nominal dt = 1/rate)
    sensor_timeout: 0.05  # IMU / wrench data older than this (vs the target stamp) is ignored [s]
    max_sensor_lead: 0.05  # IMU / wrench data stamped later than this after the newest target is rejected [s]
    max_foot_force: 5000.0  # a foot wrench whose force is larger is rejected as implausible [N]
    max_foot_torque: 1000.0  # a foot wrench whose torque is larger is rejected as implausible [N m]
    max_angular_velocity: 20.0  # an IMU sample whose angular velocity is larger is rejected as implausible [rad/s]
    max_linear_acceleration: 150.0  # an IMU sample whose linear acceleration is larger is rejected as implausible [m/s^2]
    quaternion_tolerance: 0.1  # an IMU orientation whose norm is off 1 by more is rejected (a closer one is normalised)
    max_target_gap: 0.15  # walk targets at most this far apart are joined over their stamps' interval; after a longer gap, a stamp going back or a failed tick the output resumes from the last posture by a blend [s]
    resume_speed: 0.1  # peak speed of a sole or the CoM in the blend that resumes from the last posture [m/s]
    resume_angular_speed: 0.5  # peak angular speed of a sole or the body in the resuming blend [rad/s]
    resume_min_duration: 0.2  # shortest resuming blend [s]
    inclination_gain: 0.3  # body inclination control: sole rotation per rad of base tilt (0 = off)
    inclination_rate_gain: 0.05  # body inclination control: sole rotation per rad/s of base tilt rate [s]
    inclination_time_constant: 0.05  # first-order lag of the sole correction; it leaks to zero with it [s]
    inclination_limit: 0.1  # bound on the sole correction angle [rad]
    zmp_feedback_frequency: 1.0  # ZMP feedback: closed-loop natural frequency of the CoM tracking error (0 = off) [rad/s]
    zmp_feedback_damping: 1.0  # ZMP feedback: closed-loop damping ratio
    zmp_feedback_leak: 0.1  # ZMP feedback: pull of the torso offset back to zero, relative to the error gain; a constant ZMP error is reduced to leak / (1 + leak) of itself
    zmp_feedback_limit: 0.04  # bound on the horizontal torso (CoM) offset [m]
    zmp_feedback_time_constant: 2.0  # ZMP feedback: time constant over which the measured ZMP corrects the CoM error estimated from the body tilt [s]
    step_adjust_gain: 1.5  # push recovery by stepping: outward landing offset of the swing foot per m of lateral capture-point error estimated from the body tilt and tilt rate (0 = off)
    step_adjust_deadband: 0.02  # lateral capture-point error [m] below which footholds stay where planned (the offset grows with the error beyond it)
    step_adjust_limit: 0.12  # bound on the outward landing offset of a foot [m]
    step_adjust_frequency: 20.0  # natural frequency of the landing offset's critically damped response while the foot swings [rad/s]
    min_contact_force: 50.0  # vertical force below which a foot (or both) gives no measured ZMP [N]
    ik_max_iterations: 3  # Newton steps per tick (warm-started)
    ik_initial_iterations: 50  # Newton steps on the first tick, from the reference posture
    ik_tolerance: 1.0e-07  # IK convergence: largest task error [m, rad] (tight: the published velocities and feed-forward accelerations are finite differences of the solutions)
    ik_unreachable_threshold: 0.001  # a residual above this flags the target unreachable [m, rad]
    ik_damping: 1.0e-06  # Levenberg-Marquardt damping floor
    ik_com_weight: 1.0  # CoM task weight (soles: 1)
    ik_base_orientation_weight: 0.1  # base orientation task weight (soles: 1)
    base_linear_velocity_limit: 2.0  # bound on the floating base's speed between ticks, per axis [m/s]
    base_angular_velocity_limit: 4.0  # bound on the floating base's angular speed between ticks, per axis [rad/s]
    command_interface: joint_states  # output of the joint command: joint_states (JointState), joint_trajectory (JointTrajectory for joint_trajectory_controller) or forward_command (Float64MultiArray on commands for forward_command_controller)
    forward_command_interface: position  # what forward_command sends: the joints' positions or their efforts (the controller's interface_name)
    joints: []  # joint_trajectory / forward_command joints, in the controller's order ([] = every actuated joint, in the model's order); a name the model lacks stops the node
    trajectory_time_from_start: 0.01  # time_from_start of the JointTrajectory's point after its stamp, the target's [s] (joint_trajectory_controller refuses a trajectory that ends in the past)
    trajectory_efforts: false  # fill the JointTrajectory point's efforts (only for a joint_trajectory_controller that commands efforts: it refuses a trajectory with efforts otherwise)
    publish_tf: true  # publish odom -> base_frame (and base_footprint) on /tf from the commanded base pose (false where a state estimator publishes it)
    base_frame: base_link  # child frame of the base pose on /tf and odom: the model's root link (REP-120)
    footprint_frame: base_footprint  # REP-120 frame on the floor under base_frame, its yaw, published as base_frame's child ('' = none)
