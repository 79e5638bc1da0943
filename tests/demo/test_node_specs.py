"""demo_graph: the command lines walk_demo starts, without and with the simulator."""

from __future__ import annotations

from pathlib import Path

from lipm_walk_gen.demo_graph import NodeSpec, virtual_gamepad, walk_nodes


def _argv(spec: NodeSpec) -> list[str]:
    return spec.argv(prefix=lambda p: f"/pre/{p}", share=lambda p: f"/share/{p}")


def test_argv_has_params_file_overrides_and_remaps():
    spec = NodeSpec("pkg", "exe", "exe.yaml", (("a", "1"),), (("from", "to"),))
    assert _argv(spec) == ["/pre/pkg/lib/pkg/exe", "--ros-args", "--params-file",
                           "/share/pkg/config/exe.yaml", "-p", "a:=1", "-r", "from:=to"]
    assert _argv(NodeSpec("pkg", "exe")) == ["/pre/pkg/lib/pkg/exe"]


def test_without_the_simulator_nothing_runs_on_sim_time():
    specs = [*walk_nodes("xbox"), virtual_gamepad(Path("s.yaml"), "xbox", 2)]
    assert [s.executable for s in specs] == ["stabilizer", "walk_generator", "teleop",
                                             "virtual_gamepad"]
    assert not any("use_sim_time" in dict(s.params) or s.remaps for s in specs)


def test_with_the_simulator_the_graph_runs_on_its_clock():
    nodes = walk_nodes("xbox", sim=True, real_time_factor=0.5)
    gamepad = virtual_gamepad(Path("s.yaml"), "xbox", 2, sim=True)
    assert [s.executable for s in nodes] == ["stabilizer", "walk_generator", "teleop",
                                             "simulator"]  # the clock source last
    stabilizer, simulator = nodes[0], nodes[-1]
    assert stabilizer.remaps == (("joint_states", "joint_command"),)
    for spec in (*nodes[:3], gamepad):
        assert dict(spec.params)["use_sim_time"] == "true", spec.executable
    assert "use_sim_time" not in dict(simulator.params)  # it paces itself on the wall clock
    assert dict(simulator.params)["real_time_factor"] == "0.5"
    assert simulator.config == "simulator.yaml"
    assert dict(gamepad.params)["min_subscribers"] == "2"
