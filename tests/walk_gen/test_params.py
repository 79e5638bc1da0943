"""Parameter specs, validation, cross-constraints and the YAML defaults."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from lipm_walk_gen.params import SPECS, WalkParams

pytestmark = pytest.mark.unit

CONTRACT = {
    "rate", "frame_id", "single_support_time", "double_support_time", "com_height",
    "step_width", "weight_position", "weight_velocity", "swing_height", "foot_length",
    "foot_width", "max_stride_x", "max_stride_y", "max_turn", "plane_slope_x", "plane_slope_y",
    "command_timeout", "gravity", "min_foot_separation",
}
YAML = Path(__file__).resolve().parents[2] / "src/lipm_walk_gen/config/walk_generator.yaml"


def test_specs_cover_the_design_contract_with_descriptions() -> None:
    names = {s.name for s in SPECS}
    assert names >= CONTRACT
    assert len(names - CONTRACT) <= 2
    assert all(s.description for s in SPECS)


def test_yaml_holds_exactly_the_defaults() -> None:
    values = yaml.safe_load(YAML.read_text())["walk_generator"]["ros__parameters"]
    assert values == {s.name: s.default for s in SPECS}


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"com_height": -1.0}, "com_height"),
        ({"rate": float("nan")}, "rate"),
        ({"weight_position": 0.0}, "weight_position"),
        ({"frame_id": 3}, "frame_id"),
        ({"bogus": 1.0}, "bogus"),
    ],
)
def test_invalid_values_are_refused_naming_the_parameter(change: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        WalkParams.from_values(change)


def test_feet_that_cannot_stand_side_by_side_are_refused() -> None:
    with pytest.raises(ValueError, match="min_foot_separation"):
        WalkParams.from_values({"step_width": 0.14})


def test_too_short_step_is_refused() -> None:
    with pytest.raises(ValueError, match="single_support_time"):
        WalkParams.from_values({"single_support_time": 0.3, "double_support_time": 0.1})
    WalkParams.from_values({"single_support_time": 0.4, "double_support_time": 0.1})
