"""Walk generator parameters: the design-contract names, their ranges, Talos defaults.

``SPECS`` is the single list the ROS node declares (with descriptors) and the core validates;
``WalkParams.from_values`` checks every value against its range and then the relations between
values that a single range cannot express (the feet must fit side by side, a step must not be
shorter than ``MIN_STEP_PERIOD``). Defaults: Talos (``talos_reduced_box.urdf`` of
example-robot-data: sole box 0.21 m x 0.13 m centred under the ankle; half-sitting CoM 0.877 m
above the soles, z_c = 0.85 m keeps the knees bent at full stride) with the paper's experiment
timing, 0.7 s single + 0.1 s double support (section 4.3).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from lipm_common.param_spec import ParamSpec, validate

MIN_STEP_PERIOD = 0.5
"""Shortest allowed step, T_s + T_dbl [s] (the Fig. 5 timing, 0.4 + 0.1 s)."""

SPECS: tuple[ParamSpec, ...] = (
    ParamSpec(
        "rate", 200.0, "Pattern sample rate [Hz] (paper 4.2: 200 Hz)", 1.0, 2000.0, read_only=True
    ),
    ParamSpec("frame_id", "odom", "Frame of all published poses (REP-105 odom)", read_only=True),
    ParamSpec("single_support_time", 0.7, "T_s: single support duration [s]", 0.2, 2.0),
    ParamSpec("double_support_time", 0.1, "T_dbl: double support duration [s]", 0.02, 1.0),
    ParamSpec("com_height", 0.85, "z_c: CoM height above the ground plane [m]", 0.2, 2.0),
    ParamSpec("step_width", 0.17, "Nominal lateral distance between the ankles [m]", 0.05, 0.6),
    ParamSpec(
        "weight_position", 10.0, "a in eq. 17: weight of the end position error", 0.0, 1e6,
        low_open=True,
    ),
    ParamSpec(
        "weight_velocity", 1.0, "b in eq. 17: weight of the end velocity error", 0.0, 1e6,
        low_open=True,
    ),
    ParamSpec("swing_height", 0.05, "Apex of the swing foot above the ground [m]", 0.005, 0.3),
    ParamSpec("foot_length", 0.21, "Sole rectangle length, centred on the ankle [m]", 0.02, 0.6),
    ParamSpec("foot_width", 0.13, "Sole rectangle width, centred on the ankle [m]", 0.02, 0.4),
    ParamSpec("max_stride_x", 0.25, "Clamp of the commanded forward stride [m/step]", 0.0, 0.6),
    ParamSpec("max_stride_y", 0.08, "Clamp of the commanded lateral stride [m/step]", 0.0, 0.3),
    ParamSpec("max_turn", 0.34, "Clamp of the commanded turn [rad/step]", 0.0, 0.8),
    ParamSpec("plane_slope_x", 0.0, "k_x of the constraint/ground plane (eq. 3)", -0.5, 0.5),
    ParamSpec("plane_slope_y", 0.0, "k_y of the constraint/ground plane (eq. 3)", -0.5, 0.5),
    ParamSpec(
        "command_timeout", 0.5, "No command for this long means walk=false [s]", 0.0, 60.0,
        low_open=True,
    ),
    ParamSpec("gravity", 9.81, "g [m/s^2]", 0.0, 30.0, low_open=True),
    ParamSpec(
        "min_foot_separation", 0.02,
        "Smallest distance between the sole rectangles seen from above [m]", 0.0, 0.3,
    ),
    ParamSpec(
        "weight_shift_time", 0.8,
        "Double support before the first step [s]; the one after the last step lasts 1, 1.5, 2 "
        "or 3 times this, the first that keeps the ZMP inside the feet", 0.2, 5.0,
    ),
    ParamSpec(
        "stance_wait", 3.0,
        "At start-up, wait this long for the soles on `stance` (a stabilizer already running) "
        "and start the pattern on them; none: at the origin (0 = do not wait). DDS discovery "
        "can take seconds [s]", 0.0, 30.0,
        read_only=True,
    ),
)


@dataclass(frozen=True)
class WalkParams:
    """Validated walk generator parameters (names and units as in ``SPECS``)."""

    rate: float
    frame_id: str
    single_support_time: float
    double_support_time: float
    com_height: float
    step_width: float
    weight_position: float
    weight_velocity: float
    swing_height: float
    foot_length: float
    foot_width: float
    max_stride_x: float
    max_stride_y: float
    max_turn: float
    plane_slope_x: float
    plane_slope_y: float
    command_timeout: float
    gravity: float
    min_foot_separation: float
    weight_shift_time: float
    stance_wait: float

    @classmethod
    def from_values(cls, values: Mapping[str, Any]) -> WalkParams:
        """Validate ``values`` (missing names take their defaults); raise ``ValueError``."""
        params = cls(**validate(SPECS, values))  # type: ignore[arg-type]
        params._check_relations()
        return params

    @classmethod
    def defaults(cls) -> WalkParams:
        """The Talos defaults of ``SPECS``."""
        return cls.from_values({})

    def replace(self, **changes: Any) -> WalkParams:
        """A validated copy with some values changed."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return WalkParams.from_values(values)

    def _check_relations(self) -> None:
        gap = self.step_width - self.foot_width
        if gap < self.min_foot_separation:
            raise ValueError(
                f"step_width ({self.step_width}) - foot_width ({self.foot_width}) = {gap:.4g} "
                f"must be >= min_foot_separation ({self.min_foot_separation}): the feet would "
                "collide standing side by side"
            )
        period = self.single_support_time + self.double_support_time
        if period < MIN_STEP_PERIOD - 1e-12:
            raise ValueError(
                f"single_support_time + double_support_time = {period:.4g} s must be >= "
                f"{MIN_STEP_PERIOD} s"
            )
        if self.double_support_time < 1.0 / self.rate:
            raise ValueError(
                f"double_support_time ({self.double_support_time}) must be >= one sample "
                f"period 1/rate ({1.0 / self.rate:.4g} s)"
            )

    @property
    def time_constant(self) -> float:
        """T_c = sqrt(z_c / g), the LIPM time constant (eq. 16)."""
        return math.sqrt(self.com_height / self.gravity)

    @property
    def step_period(self) -> float:
        """T_s + T_dbl [s]."""
        return self.single_support_time + self.double_support_time
