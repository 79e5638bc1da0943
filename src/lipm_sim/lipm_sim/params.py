"""Simulator parameters: one ``ParamSpec`` row each (the node declares these) and a validated,
frozen ``SimParams``. The robot rows have the stabilizer's names and defaults, so one set of
values serves both nodes; ``robot: talos`` loads example-robot-data's
``talos_reduced_box.urdf`` (the stabilizer's ``talos_reduced.urdf`` with box feet to stand on).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from lipm_common.param_spec import ParamSpec, validate
from lipm_stabilizer.params import FOOT_FRAME_SPECS, ROBOT_SPEC, check_robot_choice

FALL_HEIGHT = 0.8
"""[m] base height above the floor under which the robot has fallen (the default of fall_height)."""

#: parameters the node takes while running (a push); the others apply at start-up
LIVE_PARAMETERS = frozenset({"push_time", "push_impulse_x", "push_impulse_y", "push_duration"})

SPECS: tuple[ParamSpec, ...] = (
    ROBOT_SPEC,
    ParamSpec(
        "urdf_path", "", "URDF file of another biped, with collision boxes under the feet",
        read_only=True,
    ),
    ParamSpec(
        "srdf_path", "", "SRDF file holding reference_posture and rotor_params", read_only=True
    ),
    ParamSpec(
        "reference_posture",
        "half_sitting",
        "SRDF group state the robot starts in, soles on the floor ('' = URDF zero)",
        read_only=True,
    ),
    *FOOT_FRAME_SPECS,
    ParamSpec("imu_frame", "imu_link", "model frame the IMU is fixed to", read_only=True),
    ParamSpec(
        "frame_id", "odom",
        "world frame of the ground truth (the walk's odom frame: feet centred on its origin)",
        read_only=True,
    ),
    ParamSpec(
        "timestep", 0.001, "physics and joint servo period [s]", low=1e-4, high=0.005,
        read_only=True,
    ),
    ParamSpec(
        "rate", 200.0, "publishing rate of joint_states, imu, wrenches, ground truth [Hz]",
        low=1.0, high=1000.0, read_only=True,
    ),
    ParamSpec(
        "real_time_factor", 1.0, "simulated seconds per wall-clock second", low=0.01, high=100.0,
        read_only=True,
    ),
    ParamSpec("leg_kp", 3000.0, "servo stiffness of the leg joints [N m/rad]", low=0.0,
              high=1e5, read_only=True),
    ParamSpec("leg_kd", 100.0, "servo damping of the leg joints [N m s/rad]", low=0.0,
              high=1e3, read_only=True),
    ParamSpec("upper_body_kp", 1000.0, "servo stiffness of the other joints [N m/rad]",
              low=0.0, high=1e5, read_only=True),
    ParamSpec("upper_body_kd", 30.0, "servo damping of the other joints [N m s/rad]",
              low=0.0, high=1e3, read_only=True),
    ParamSpec(
        "command_extrapolation", 0.01,
        "how long the servo moves on at the last commanded velocity before holding [s]",
        low=0.0, high=1.0, read_only=True,
    ),
    ParamSpec(
        "start_blend_time", 1.0,
        "when commands (re)start, blend from the held posture to them over this time [s]",
        low=0.0, high=10.0, read_only=True,
    ),
    ParamSpec("floor_slope_x", 0.0, "floor z = slope_x x + slope_y y (the walk's plane_slope_x)",
              low=-0.5, high=0.5, read_only=True),
    ParamSpec("floor_slope_y", 0.0, "floor slope along y (the walk's plane_slope_y)",
              low=-0.5, high=0.5, read_only=True),
    ParamSpec("friction", 1.0, "sole-floor friction coefficient", low=0.05, high=3.0,
              read_only=True),
    ParamSpec(
        "fall_height", FALL_HEIGHT,
        "base height above the floor under which the robot has fallen [m]", low=0.0, high=3.0,
        read_only=True,
    ),
    ParamSpec("push_time", 0.0, "simulated time of the push (with a non-zero impulse) [s]",
              low=0.0, high=1e6),
    ParamSpec("push_impulse_x", 0.0, "push on the base along world x [N s]", low=-500.0,
              high=500.0),
    ParamSpec("push_impulse_y", 0.0, "push on the base along world y [N s]", low=-500.0,
              high=500.0),
    ParamSpec("push_duration", 0.1, "the push's constant force lasts this long [s]", low=0.001,
              high=2.0),
)


@dataclass(frozen=True)
class SimParams:
    robot: str
    urdf_path: str
    srdf_path: str
    reference_posture: str
    left_foot_frame: str
    right_foot_frame: str
    imu_frame: str
    frame_id: str
    timestep: float
    rate: float
    real_time_factor: float
    leg_kp: float
    leg_kd: float
    upper_body_kp: float
    upper_body_kd: float
    command_extrapolation: float
    start_blend_time: float
    floor_slope_x: float
    floor_slope_y: float
    friction: float
    fall_height: float
    push_time: float
    push_impulse_x: float
    push_impulse_y: float
    push_duration: float

    @classmethod
    def from_values(cls, values: dict[str, Any]) -> SimParams:
        """Validate ranges (``ParamSpec``) and cross-constraints; ``ValueError`` says why."""
        v = validate(SPECS, values)
        check_robot_choice(v)
        p = cls(**{f.name: v[f.name] for f in fields(cls)})  # type: ignore[arg-type]
        if 1.0 / p.rate < p.timestep:
            raise ValueError(f"rate ({p.rate} Hz) must not exceed 1 / timestep")
        return p

    @classmethod
    def defaults(cls) -> SimParams:
        return cls.from_values({})
