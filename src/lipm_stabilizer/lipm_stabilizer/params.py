"""Stabilizer parameters: one ``ParamSpec`` row each (the node declares these) and a validated,
frozen ``StabilizerParams`` the core uses."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from lipm_common.param_spec import ParamSpec, validate

#: The robot and its two sole frames, named alike wherever a node loads the robot (the
#: simulator too).
ROBOT_SPEC = ParamSpec(
    "robot",
    "talos",
    "robot model from example-robot-data (ignored if urdf_path is set)",
    choices=("talos",),
    read_only=True,
)
FOOT_FRAME_SPECS: tuple[ParamSpec, ...] = (
    ParamSpec(
        "left_foot_frame", "left_sole_link", "left sole frame (on the ground plane)", read_only=True
    ),
    ParamSpec(
        "right_foot_frame",
        "right_sole_link",
        "right sole frame (on the ground plane)",
        read_only=True,
    ),
)

COMMAND_INTERFACES = ("joint_states", "joint_trajectory", "forward_command")
"""What carries the joint command (``lipm_stabilizer.commands``): a JointState on joint_states,
a one-point JointTrajectory for ros2_control's joint_trajectory_controller, or a
Float64MultiArray for its forward_command_controller."""

OUTPUT_SPECS: tuple[ParamSpec, ...] = (
    ParamSpec(
        "command_interface",
        "joint_states",
        "output of the joint command: joint_states (JointState), joint_trajectory "
        "(JointTrajectory for joint_trajectory_controller) or forward_command "
        "(Float64MultiArray on commands for forward_command_controller)",
        choices=COMMAND_INTERFACES,
        read_only=True,
    ),
    ParamSpec(
        "forward_command_interface",
        "position",
        "what forward_command sends: the joints' positions or their efforts (the controller's "
        "interface_name)",
        choices=("position", "effort"),
        read_only=True,
    ),
    ParamSpec(
        "joints",
        [],
        "joint_trajectory / forward_command joints, in the controller's order ([] = every "
        "actuated joint, in the model's order); a name the model lacks stops the node",
        read_only=True,
    ),
    ParamSpec(
        "trajectory_time_from_start",
        0.01,
        "time_from_start of the JointTrajectory's point after its stamp, the target's [s] "
        "(joint_trajectory_controller refuses a trajectory that ends in the past)",
        low=0.0,
        high=1.0,
        low_open=True,
    ),
    ParamSpec(
        "trajectory_efforts",
        False,
        "fill the JointTrajectory point's efforts (only for a joint_trajectory_controller that "
        "commands efforts: it refuses a trajectory with efforts otherwise)",
        read_only=True,
    ),
    ParamSpec(
        "publish_tf",
        True,
        "publish odom -> base_frame (and base_footprint) on /tf from the commanded base pose "
        "(false where a state estimator publishes it)",
        read_only=True,
    ),
    ParamSpec(
        "base_frame",
        "base_link",
        "child frame of the base pose on /tf and odom: the model's root link (REP-120)",
        read_only=True,
    ),
    ParamSpec(
        "footprint_frame",
        "base_footprint",
        "REP-120 frame on the floor under base_frame, its yaw, published as base_frame's "
        "child ('' = none)",
        read_only=True,
    ),
)

SPECS: tuple[ParamSpec, ...] = (
    ROBOT_SPEC,
    ParamSpec("urdf_path", "", "URDF file of another biped (overrides robot)", read_only=True),
    ParamSpec(
        "srdf_path", "", "SRDF file holding reference_posture (with urdf_path)", read_only=True
    ),
    ParamSpec(
        "reference_posture",
        "half_sitting",
        "SRDF group state for the joints the IK does not move ('' = URDF zero)",
        read_only=True,
    ),
    *FOOT_FRAME_SPECS,
    ParamSpec(
        "imu_frame", "imu_link", "model frame whose orientation the IMU reports", read_only=True
    ),
    ParamSpec(
        "rate",
        200.0,
        "tick rate of the walk targets [Hz] (nominal dt = 1/rate)",
        low=1.0,
        high=2000.0,
        read_only=True,
    ),
    ParamSpec(
        "sensor_timeout",
        0.05,
        "IMU / wrench data older than this (vs the target stamp) is ignored [s]",
        low=0.0,
        high=10.0,
        low_open=True,
    ),
    ParamSpec(
        "max_sensor_lead",
        0.05,
        "IMU / wrench data stamped later than this after the newest target is rejected [s]",
        low=0.0,
        high=10.0,
        low_open=True,
    ),
    ParamSpec(
        "max_foot_force",
        5000.0,
        "a foot wrench whose force is larger is rejected as implausible [N]",
        low=0.0,
        high=1e6,
        low_open=True,
    ),
    ParamSpec(
        "max_foot_torque",
        1000.0,
        "a foot wrench whose torque is larger is rejected as implausible [N m]",
        low=0.0,
        high=1e6,
        low_open=True,
    ),
    ParamSpec(
        "max_angular_velocity",
        20.0,
        "an IMU sample whose angular velocity is larger is rejected as implausible [rad/s]",
        low=0.0,
        high=1e3,
        low_open=True,
    ),
    ParamSpec(
        "max_linear_acceleration",
        150.0,
        "an IMU sample whose linear acceleration is larger is rejected as implausible [m/s^2]",
        low=0.0,
        high=1e4,
        low_open=True,
    ),
    ParamSpec(
        "quaternion_tolerance",
        0.1,
        "an IMU orientation whose norm is off 1 by more is rejected (a closer one is normalised)",
        low=0.0,
        high=0.5,
        low_open=True,
    ),
    ParamSpec(
        "max_target_gap",
        0.15,
        "walk targets at most this far apart are joined over their stamps' interval; after a "
        "longer gap, a stamp going back or a failed tick the output resumes from the last "
        "posture by a blend [s]",
        low=0.0,
        high=1.0,
        low_open=True,
    ),
    ParamSpec(
        "resume_speed",
        0.1,
        "peak speed of a sole or the CoM in the blend that resumes from the last posture [m/s]",
        low=0.0,
        high=2.0,
        low_open=True,
    ),
    ParamSpec(
        "resume_angular_speed",
        0.5,
        "peak angular speed of a sole or the body in the resuming blend [rad/s]",
        low=0.0,
        high=10.0,
        low_open=True,
    ),
    ParamSpec(
        "resume_min_duration",
        0.2,
        "shortest resuming blend [s]",
        low=0.0,
        high=10.0,
    ),
    ParamSpec(
        "inclination_gain",
        0.3,
        "body inclination control: sole rotation per rad of base tilt (0 = off)",
        low=0.0,
        high=2.0,
    ),
    ParamSpec(
        "inclination_rate_gain",
        0.05,
        "body inclination control: sole rotation per rad/s of base tilt rate [s]",
        low=0.0,
        high=1.0,
    ),
    ParamSpec(
        "inclination_time_constant",
        0.05,
        "first-order lag of the sole correction; it leaks to zero with it [s]",
        low=0.001,
        high=10.0,
    ),
    ParamSpec(
        "inclination_limit", 0.1, "bound on the sole correction angle [rad]", low=0.0, high=0.5
    ),
    ParamSpec(
        "zmp_feedback_frequency",
        1.0,
        "ZMP feedback: closed-loop natural frequency of the CoM tracking error (0 = off) [rad/s]",
        low=0.0,
        high=10.0,
    ),
    ParamSpec(
        "zmp_feedback_damping", 1.0, "ZMP feedback: closed-loop damping ratio", low=0.1, high=5.0
    ),
    ParamSpec(
        "zmp_feedback_leak",
        0.1,
        "ZMP feedback: pull of the torso offset back to zero, relative to the error "
        "gain; a constant ZMP error is reduced to leak / (1 + leak) of itself",
        low=0.0,
        high=10.0,
    ),
    ParamSpec(
        "zmp_feedback_limit",
        0.04,
        "bound on the horizontal torso (CoM) offset [m]",
        low=0.0,
        high=0.2,
    ),
    ParamSpec(
        "zmp_feedback_time_constant",
        2.0,
        "ZMP feedback: time constant over which the measured ZMP corrects the CoM error "
        "estimated from the body tilt [s]",
        low=0.01,
        high=100.0,
    ),
    ParamSpec(
        "step_adjust_gain",
        1.5,
        "push recovery by stepping: outward landing offset of the swing foot per m of lateral "
        "capture-point error estimated from the body tilt and tilt rate (0 = off)",
        low=0.0,
        high=3.0,
    ),
    ParamSpec(
        "step_adjust_deadband",
        0.02,
        "lateral capture-point error [m] below which footholds stay where planned (the "
        "offset grows with the error beyond it)",
        low=0.0,
        high=0.5,
    ),
    ParamSpec(
        "step_adjust_limit",
        0.12,
        "bound on the outward landing offset of a foot [m]",
        low=0.0,
        high=0.3,
    ),
    ParamSpec(
        "step_adjust_frequency",
        20.0,
        "natural frequency of the landing offset's critically damped response while the "
        "foot swings [rad/s]",
        low=0.1,
        high=100.0,
    ),
    ParamSpec(
        "min_contact_force",
        50.0,
        "vertical force below which a foot (or both) gives no measured ZMP [N]",
        low=0.0,
        high=10000.0,
        low_open=True,
    ),
    ParamSpec("ik_max_iterations", 3, "Newton steps per tick (warm-started)", low=1, high=50),
    ParamSpec(
        "ik_initial_iterations",
        50,
        "Newton steps on the first tick, from the reference posture",
        low=1,
        high=500,
    ),
    ParamSpec(
        "ik_tolerance",
        1e-7,
        "IK convergence: largest task error [m, rad] (tight: the published velocities and "
        "feed-forward accelerations are finite differences of the solutions)",
        low=0.0,
        high=1e-2,
        low_open=True,
    ),
    ParamSpec(
        "ik_unreachable_threshold",
        1e-3,
        "a residual above this flags the target unreachable [m, rad]",
        low=0.0,
        high=1.0,
        low_open=True,
    ),
    ParamSpec(
        "ik_damping", 1e-6, "Levenberg-Marquardt damping floor", low=0.0, high=1.0, low_open=True
    ),
    ParamSpec("ik_com_weight", 1.0, "CoM task weight (soles: 1)", low=0.0, high=1e3, low_open=True),
    ParamSpec(
        "ik_base_orientation_weight",
        0.1,
        "base orientation task weight (soles: 1)",
        low=0.0,
        high=1e3,
        low_open=True,
    ),
    ParamSpec(
        "base_linear_velocity_limit",
        2.0,
        "bound on the floating base's speed between ticks, per axis [m/s]",
        low=0.0,
        high=100.0,
        low_open=True,
    ),
    ParamSpec(
        "base_angular_velocity_limit",
        4.0,
        "bound on the floating base's angular speed between ticks, per axis [rad/s]",
        low=0.0,
        high=100.0,
        low_open=True,
    ),
    *OUTPUT_SPECS,
)




def check_robot_choice(v: Mapping[str, Any]) -> None:
    """The robot parameters (shared with the simulator, which loads the same robot) agree."""
    if v["srdf_path"] and not v["urdf_path"]:
        raise ValueError("srdf_path is only used with urdf_path (set both, or neither)")
    if v["urdf_path"] and v["reference_posture"] and not v["srdf_path"]:
        raise ValueError(
            f"reference_posture {v['reference_posture']!r} needs srdf_path with urdf_path "
            "(or set reference_posture to '')"
        )
    if v["left_foot_frame"] == v["right_foot_frame"]:
        raise ValueError("left_foot_frame and right_foot_frame must differ")


@dataclass(frozen=True)
class StabilizerParams:
    robot: str
    urdf_path: str
    srdf_path: str
    reference_posture: str
    left_foot_frame: str
    right_foot_frame: str
    imu_frame: str
    rate: float
    sensor_timeout: float
    max_sensor_lead: float
    max_foot_force: float
    max_foot_torque: float
    max_angular_velocity: float
    max_linear_acceleration: float
    quaternion_tolerance: float
    max_target_gap: float
    resume_speed: float
    resume_angular_speed: float
    resume_min_duration: float
    inclination_gain: float
    inclination_rate_gain: float
    inclination_time_constant: float
    inclination_limit: float
    zmp_feedback_frequency: float
    zmp_feedback_damping: float
    zmp_feedback_leak: float
    zmp_feedback_limit: float
    zmp_feedback_time_constant: float
    step_adjust_gain: float
    step_adjust_deadband: float
    step_adjust_limit: float
    step_adjust_frequency: float
    min_contact_force: float
    ik_max_iterations: int
    ik_initial_iterations: int
    ik_tolerance: float
    ik_unreachable_threshold: float
    ik_damping: float
    ik_com_weight: float
    ik_base_orientation_weight: float
    base_linear_velocity_limit: float
    base_angular_velocity_limit: float
    command_interface: str
    forward_command_interface: str
    joints: list[str]
    trajectory_time_from_start: float
    trajectory_efforts: bool
    publish_tf: bool
    base_frame: str
    footprint_frame: str

    @property
    def dt(self) -> float:
        return 1.0 / self.rate

    @classmethod
    def from_values(cls, values: dict[str, Any]) -> StabilizerParams:
        """Validate ranges (``ParamSpec``) and cross-constraints; ``ValueError`` says why."""
        v = validate(SPECS, values)
        check_robot_choice(v)
        p = cls(**{f.name: v[f.name] for f in fields(cls)})  # type: ignore[arg-type]
        if p.sensor_timeout < p.dt:
            raise ValueError(
                f"sensor_timeout ({p.sensor_timeout} s) must be at least one tick "
                f"(1/rate = {p.dt:.4g} s)"
            )
        if p.max_target_gap < p.dt:
            raise ValueError(
                f"max_target_gap ({p.max_target_gap} s) must be at least one tick "
                f"(1/rate = {p.dt:.4g} s)"
            )
        if p.ik_tolerance >= p.ik_unreachable_threshold:
            raise ValueError("ik_tolerance must be below ik_unreachable_threshold")
        if p.zmp_feedback_frequency * p.zmp_feedback_damping * 2.0 * p.dt > 0.5:
            raise ValueError(
                "zmp_feedback_frequency x damping too high for the rate (2 zeta omega dt must "
                "stay below 0.5)"
            )
        if p.step_adjust_frequency * 2.0 * p.dt > 0.5:
            raise ValueError(
                "step_adjust_frequency too high for the rate (2 frequency / rate must stay "
                "below 0.5)"
            )
        if not all(isinstance(name, str) for name in p.joints):
            raise ValueError(f"joints must be a list of joint names (got {p.joints!r})")
        if p.base_frame in ("", p.footprint_frame):
            raise ValueError("base_frame must be a frame name other than footprint_frame")
        if p.inclination_time_constant < p.dt:
            raise ValueError("inclination_time_constant must be at least one tick (1/rate)")
        return p
