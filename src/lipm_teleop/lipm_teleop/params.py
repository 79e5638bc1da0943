"""Teleop parameters: specifications, gamepad profiles and the validated parameter set.

A profile is a ROS 2 parameters file (``teleop: ros__parameters: {...}``) in the package's
``config`` directory, chosen by the ``profile`` parameter (a name such as ``xbox`` or a path to
a YAML file). Parameters the user sets explicitly override the profile; the rest take the
profile's value, or the default below when the profile is silent.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import yaml

from lipm_common.param_spec import ParamSpec, Value, validate
from lipm_common.paths import share_dir

NODE_NAME = "teleop"
DEFAULT_PROFILE = "game_controller"
CONFIG_DIR = share_dir("lipm_teleop", __file__) / "config"

_MAX_INDEX = 63  # sensor_msgs/Joy arrays are unbounded; no real pad comes near this

SPECS: tuple[ParamSpec, ...] = (
    ParamSpec(
        "axis_stride_x", 1,
        "Joy axis index for stride_x (+1 = forward); -1 = unused (reads neutral)",
        low=-1, high=_MAX_INDEX,
    ),
    ParamSpec(
        "axis_stride_y", 0,
        "Joy axis index for stride_y (+1 = left); -1 = unused (reads neutral)",
        low=-1, high=_MAX_INDEX,
    ),
    ParamSpec(
        "axis_turn", 2,
        "Joy axis index for turn (+1 = counter-clockwise); -1 = unused (reads neutral)",
        low=-1, high=_MAX_INDEX,
    ),
    ParamSpec(
        "scale_stride_x", 0.25,
        "[m] stride_x at full deflection; a negative value flips an axis that reads inverted",
        low=-0.5, high=0.5,
    ),
    ParamSpec(
        "scale_stride_y", 0.1,
        "[m] stride_y at full deflection; a negative value flips an axis that reads inverted",
        low=-0.3, high=0.3,
    ),
    ParamSpec(
        "scale_turn", 0.34,
        "[rad] turn per step at full deflection; a negative value flips an inverted axis",
        low=-1.0, high=1.0,
    ),
    ParamSpec(
        "enable_button", 9,
        "Joy button index that must be held to walk (dead-man switch)",
        low=0, high=_MAX_INDEX,
    ),
    ParamSpec(
        "require_enable_button", True,
        "true: the robot walks only while enable_button is held",
    ),
    ParamSpec(
        "walk_button", 0,
        "Joy button index whose press starts walking (in place when the sticks are neutral)",
        low=0, high=_MAX_INDEX,
    ),
    ParamSpec(
        "stop_button", 1,
        "Joy button index that stops walking (the robot finishes its step and comes to rest)",
        low=0, high=_MAX_INDEX,
    ),
    ParamSpec(
        "deadzone", 0.05,
        "Stick deadzone as a fraction of full deflection, rescaled so output stays continuous",
        low=0.0, high=0.9,
    ),
    ParamSpec(
        "joy_timeout", 0.5,
        "[s] a Joy older than this stops the walk (walk=false, zero strides)",
        low=0.0, high=10.0, low_open=True,
    ),
    ParamSpec(
        "rate", 20.0,
        "[Hz] step_command publication rate while Joy input is alive",
        low=0.0, high=200.0, low_open=True,
    ),
    ParamSpec(
        "profile", DEFAULT_PROFILE,
        "Gamepad profile: a name in lipm_teleop's config directory or a path to a YAML file",
        read_only=True,
    ),
)

_AXES = ("axis_stride_x", "axis_stride_y", "axis_turn")
_BUTTONS = ("enable_button", "walk_button", "stop_button")


@dataclass(frozen=True)
class TeleopParams:
    """A validated, consistent teleop parameter set."""

    axis_stride_x: int
    axis_stride_y: int
    axis_turn: int
    scale_stride_x: float
    scale_stride_y: float
    scale_turn: float
    enable_button: int
    require_enable_button: bool
    walk_button: int
    stop_button: int
    deadzone: float
    joy_timeout: float
    rate: float
    profile: str

    @classmethod
    def from_values(cls, values: Mapping[str, Any]) -> TeleopParams:
        """Validate ranges (missing names default) and cross-constraints, or raise ValueError."""
        checked = validate(SPECS, values)
        _check_distinct(checked, [a for a in _AXES if checked[a] != -1], "axis")
        buttons = [b for b in _BUTTONS if b != "enable_button" or checked["require_enable_button"]]
        _check_distinct(checked, buttons, "button")
        return cls(**checked)  # type: ignore[arg-type]

    def values(self) -> dict[str, Value]:
        """The parameter values by name (the inverse of ``from_values``)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @property
    def axes_needed(self) -> int:
        """Length a Joy ``axes`` array must have to carry every mapped axis."""
        return max(getattr(self, a) for a in _AXES) + 1

    @property
    def buttons_needed(self) -> int:
        """Length a Joy ``buttons`` array must have to carry every mapped button."""
        used = _BUTTONS if self.require_enable_button else _BUTTONS[1:]
        return max(getattr(self, b) for b in used) + 1


def _check_distinct(values: Mapping[str, Value], names: list[str], kind: str) -> None:
    for i, first in enumerate(names):
        for second in names[i + 1:]:
            if values[first] == values[second]:
                raise ValueError(
                    f"{second} must differ from {first} (both use {kind} {values[first]})"
                )


def profile_path(profile: str, config_dir: Path = CONFIG_DIR) -> Path:
    """The file a ``profile`` value names: ``<config_dir>/<name>.yaml``, or a path as given."""
    if "/" in profile or profile.endswith((".yaml", ".yml")):
        return Path(profile).expanduser()
    return config_dir / f"{profile}.yaml"


def available_profiles(config_dir: Path = CONFIG_DIR) -> list[str]:
    """Names of the profiles shipped in ``config_dir``."""
    return sorted(p.stem for p in config_dir.glob("*.yaml"))


def profile_values(text: str, source: str) -> dict[str, Any]:
    """The ``teleop: ros__parameters:`` mapping of a profile file's contents.

    Other top-level sections (parameters of other nodes) are ignored, as ``--params-file`` does.
    Raises ValueError naming ``source`` when the structure is wrong or a name is unknown.
    """
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError(f"{source}: not valid YAML: {exc}") from None
    section = doc.get(NODE_NAME) if isinstance(doc, dict) else None
    params = section.get("ros__parameters") if isinstance(section, dict) else None
    if not isinstance(params, dict):
        raise ValueError(f"{source}: expected '{NODE_NAME}:' then 'ros__parameters:' mapping")
    known = {s.name for s in SPECS} - {"profile"}
    unknown = sorted(set(params) - known)
    if unknown:
        raise ValueError(f"{source}: unknown teleop parameter(s): {', '.join(map(str, unknown))}")
    return params


def effective_values(
    profile_text: str, overrides: Mapping[str, Any], source: str = "<profile>"
) -> TeleopParams:
    """Parameters from a profile's contents with the explicitly set ``overrides`` on top."""
    merged = {**profile_values(profile_text, source), **overrides}
    try:
        return TeleopParams.from_values(merged)
    except ValueError as exc:
        raise ValueError(f"{exc} (profile {source})") from None


def load_params(overrides: Mapping[str, Any], config_dir: Path = CONFIG_DIR) -> TeleopParams:
    """Read the profile that ``overrides['profile']`` (or the default) names and apply overrides."""
    profile = str(overrides.get("profile", DEFAULT_PROFILE))
    path = profile_path(profile, config_dir)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        shipped = ", ".join(available_profiles(config_dir))
        raise ValueError(
            f"profile {profile!r}: cannot read {path} ({exc.strerror}); shipped profiles: {shipped}"
        ) from None
    return effective_values(text, {**overrides, "profile": profile}, str(path))
