"""Teleop parameters: specs, cross-constraints and profile resolution."""

import pytest

from lipm_teleop.params import (
    CONFIG_DIR,
    SPECS,
    TeleopParams,
    available_profiles,
    effective_values,
    load_params,
    profile_path,
)

pytestmark = pytest.mark.unit

PROFILES = ("game_controller", "xbox", "ps4", "f710")


def test_shipped_profiles_load_and_set_every_parameter() -> None:
    assert set(PROFILES) <= set(available_profiles())
    for name in PROFILES:
        text = profile_path(name).read_text()
        params = load_params({"profile": name})
        assert params.profile == name
        for spec in SPECS:
            if spec.name != "profile":
                assert f"    {spec.name}:" in text, (name, spec.name)


def test_override_beats_profile_and_profile_beats_default() -> None:
    params = load_params({"profile": "xbox", "scale_turn": 0.2})
    assert params.scale_turn == 0.2
    assert params.axis_turn == 3  # from xbox.yaml; the default is 2
    assert load_params({}).profile == "game_controller"


def test_profile_by_path(tmp_path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text("teleop:\n  ros__parameters:\n    walk_button: 5\n")
    params = load_params({"profile": str(path)})
    assert params.walk_button == 5 and params.stop_button == 1
    assert profile_path("mine", tmp_path) == path


def test_effective_values_ignores_other_nodes_sections() -> None:
    text = "other:\n  ros__parameters:\n    x: 1\nteleop:\n  ros__parameters:\n    deadzone: 0.2\n"
    assert effective_values(text, {"rate": 10.0}).deadzone == 0.2


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("teleop:\n  ros__parameters:\n    bogus: 1\n", "unknown teleop parameter(s): bogus"),
        ("teleop:\n  ros__parameters:\n    profile: xbox\n", "parameter(s): profile"),
        ("teleop: {}\n", "ros__parameters"),
        ("teleop: [\n", "not valid YAML"),
        ("teleop:\n  ros__parameters:\n    deadzone: 1.5\n", "deadzone must be <= 0.9"),
    ],
)
def test_bad_profile_is_refused_naming_the_file(text: str, fragment: str) -> None:
    with pytest.raises(ValueError, match=r"my\.yaml") as info:
        effective_values(text, {}, "my.yaml")
    assert fragment in str(info.value)


def test_missing_profile_lists_shipped_ones() -> None:
    with pytest.raises(ValueError, match=r"shipped profiles: .*xbox"):
        load_params({"profile": "nope"}, CONFIG_DIR)


@pytest.mark.parametrize(
    ("values", "fragment"),
    [
        ({"walk_button": 1}, "stop_button must differ from walk_button"),
        ({"enable_button": 0}, "walk_button must differ from enable_button"),
        ({"axis_turn": 1}, "axis_turn must differ from axis_stride_x"),
        ({"joy_timeout": 0.0}, "joy_timeout must be > 0.0"),
        ({"rate": -1.0}, "rate must be > 0.0"),
        ({"axis_turn": -2}, "axis_turn must be >= -1"),
        ({"require_enable_button": "yes"}, "require_enable_button must be a bool"),
    ],
)
def test_invalid_values_name_the_parameter(values: dict, fragment: str) -> None:
    with pytest.raises(ValueError, match=fragment):
        TeleopParams.from_values(values)


def test_enable_button_may_coincide_when_not_required() -> None:
    params = TeleopParams.from_values({"enable_button": 0, "require_enable_button": False})
    assert params.buttons_needed == 2
    unused = TeleopParams.from_values({"axis_stride_y": -1, "axis_turn": -1})
    assert unused.axes_needed == 2


def test_values_round_trip() -> None:
    params = load_params({"profile": "ps4"})
    assert TeleopParams.from_values(params.values()) == params
