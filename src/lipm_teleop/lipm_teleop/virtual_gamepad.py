"""Parameters of the virtual gamepad and where its scenario files are found."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lipm_common.param_spec import ParamSpec, validate

from .params import CONFIG_DIR, DEFAULT_PROFILE
from .scenario import RATE

NODE_NAME = "virtual_gamepad"
SCENARIO_DIR = CONFIG_DIR / "scenarios"
DEFAULT_SCENARIO = "paper_experiment"
RESULT_TIMEOUT = 60.0
"""[s] default wait for a goal's result after the scenario ends (walk_demo allows for it)."""

SPECS: tuple[ParamSpec, ...] = (
    ParamSpec(
        "scenario", DEFAULT_SCENARIO,
        "Scenario: a name in lipm_teleop's config/scenarios or a path to a scenario YAML",
        read_only=True,
    ),
    ParamSpec(
        "profile", DEFAULT_PROFILE,
        "Gamepad profile whose Joy layout is published (as teleop's profile parameter)",
        read_only=True,
    ),
    ParamSpec("rate", RATE, "[Hz] Joy publication rate", low=1.0, high=1000.0, read_only=True),
    ParamSpec(
        "wait_for_subscriber", 10.0,
        "[s] wait this long for the subscribers (min_subscribers) before playing "
        "(0: start at once)",
        low=0.0, high=600.0, read_only=True,
    ),
    ParamSpec(
        "min_subscribers", 1,
        "play once joy, and footstep_plan for a scenario with plans, has this many subscribers "
        "(e.g. 2: the walk's node and a recorder)",
        low=1, high=100, read_only=True,
    ),
    ParamSpec(
        "server_timeout", 10.0,
        "[s] a scenario with goals waits this long for the walk_to action server before playing; "
        "without one the node exits 1",
        low=0.0, high=600.0, read_only=True,
    ),
    ParamSpec(
        "result_timeout", RESULT_TIMEOUT,
        "[s] after the scenario, wait this long for the result of a goal still active, then "
        "cancel it and exit",
        low=0.0, high=3600.0, read_only=True,
    ),
)


@dataclass(frozen=True)
class VirtualGamepadParams:
    scenario: str
    profile: str
    rate: float
    wait_for_subscriber: float
    min_subscribers: int
    server_timeout: float
    result_timeout: float

    @classmethod
    def from_values(cls, values: Mapping[str, Any]) -> VirtualGamepadParams:
        return cls(**validate(SPECS, values))  # type: ignore[arg-type]


def scenario_path(scenario: str, scenario_dir: Path = SCENARIO_DIR) -> Path:
    """The file a ``scenario`` value names: ``<dir>/<name>.yaml``, or a path as given."""
    if "/" in scenario or scenario.endswith((".yaml", ".yml")):
        return Path(scenario).expanduser()
    return scenario_dir / f"{scenario}.yaml"
