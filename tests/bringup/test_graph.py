"""config/walk_graph.yaml read as walk_demo reads it: the command lines of each configuration."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from lipm_bringup.graph import GRAPH_FILE, NodeSpec, load_graph

pytestmark = pytest.mark.unit

SHARE = "/share/{}".format


def _specs(**values: str) -> dict[str, NodeSpec]:
    return {s.executable: s for s in load_graph().resolve(values, share=SHARE)}


def test_argv_is_the_ros2_run_command_line() -> None:
    spec = NodeSpec("pkg", "exe", ("/a.yaml",), (("a", "1"),), (("from", "to"),))
    assert spec.argv(prefix=lambda p: f"/pre/{p}") == [
        "/pre/pkg/lib/pkg/exe", "--ros-args", "--params-file", "/a.yaml", "-p", "a:=1",
        "-r", "from:=to"]
    assert NodeSpec("pkg", "exe").argv(prefix=lambda p: f"/pre/{p}") == ["/pre/pkg/lib/pkg/exe"]
    assert NodeSpec("pkg", "exe", (), (("frame", ""),)).argv(prefix=lambda p: p)[-1] == "frame:=''"


def test_by_default_the_three_nodes_on_the_wall_clock() -> None:
    specs = _specs()
    assert list(specs) == ["stabilizer", "walk_generator", "teleop"]
    for spec in specs.values():
        assert dict(spec.params)["use_sim_time"] == "false"
        assert not spec.remaps
    assert specs["stabilizer"].params_files == (
        "/share/lipm_stabilizer/config/stabilizer.yaml",
        "/share/lipm_bringup/config/controllers.yaml")
    stabilizer = dict(specs["stabilizer"].params)
    assert (stabilizer["command_interface"], stabilizer["publish_tf"]) == ("joint_states", "true")
    assert (stabilizer["base_frame"], stabilizer["footprint_frame"]) == ("base_link",
                                                                         "base_footprint")
    assert dict(specs["walk_generator"].params)["frame_id"] == "odom"
    assert dict(specs["teleop"].params)["profile"] == "game_controller"


@pytest.mark.parametrize(("interface", "topic"), [("joint_trajectory", "joint_trajectory"),
                                                  ("forward_command", "commands")])
def test_a_controller_takes_the_command_on_its_own_topic(interface: str, topic: str) -> None:
    specs = _specs(command_interface=interface, controller="leg_controller",
                   controllers_file="/my/controllers.yaml")
    stabilizer = specs["stabilizer"]
    assert dict(stabilizer.params)["command_interface"] == interface
    assert stabilizer.params_files[-1] == "/my/controllers.yaml"
    assert (topic, f"/leg_controller/{topic}") in stabilizer.remaps


def test_a_scenario_adds_the_virtual_gamepad_last_in_the_profiles_layout() -> None:
    specs = _specs(scenario="paper_experiment", profile="xbox")
    assert list(specs)[-1] == "virtual_gamepad"
    params = dict(specs["virtual_gamepad"].params)
    assert (params["scenario"], params["profile"]) == ("paper_experiment", "xbox")
    assert dict(specs["teleop"].params)["profile"] == "xbox"


def test_with_the_simulator_the_graph_runs_on_its_clock() -> None:
    specs = _specs(sim="true", real_time_factor="0.5", scenario="s.yaml")
    assert list(specs) == ["stabilizer", "walk_generator", "teleop", "simulator",
                           "virtual_gamepad"]  # the clock source after its followers
    assert specs["stabilizer"].remaps == (("joint_states", "joint_command"),)
    for name in ("stabilizer", "walk_generator", "teleop", "virtual_gamepad"):
        assert dict(specs[name].params)["use_sim_time"] == "true", name
    simulator = dict(specs["simulator"].params)
    assert "use_sim_time" not in simulator  # it paces itself on the wall clock
    assert simulator["real_time_factor"] == "0.5"
    assert float(simulator["command_extrapolation"]) > 0.0


def test_every_parameter_file_it_names_is_shipped() -> None:
    repo = Path(__file__).resolve().parents[2]
    for spec in load_graph().resolve({"sim": "true", "scenario": "x"},
                                     share=lambda p: str(repo / "src" / p)):
        for path in spec.params_files:
            assert Path(path).is_file(), path


def test_unknown_arguments_and_substitutions_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="unknown argument"):
        load_graph().resolve({"simulation": "true"})
    with pytest.raises(ValueError, match="true or false"):
        load_graph().resolve({"sim": "yes"})  # would silently mean false
    assert "simulator" in _specs(sim="True")
    doc = yaml.safe_load(GRAPH_FILE.read_text())
    doc["nodes"][0]["parameters"].append({"x": "$(env HOME)"})
    path = tmp_path / "graph.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ValueError, match="unsupported substitution"):
        load_graph(path).resolve({})
    doc["nodes"][0]["if"] = "nothing"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ValueError, match="names no argument"):
        load_graph(path)


def test_the_readme_lists_every_argument() -> None:
    readme = (Path(__file__).resolve().parents[2] / "src/lipm_bringup/README.md").read_text()
    missing = [name for name in load_graph().arguments if f"| `{name}` |" not in readme]
    assert not missing
