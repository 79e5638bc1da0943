"""launch/walk.launch.py: valid for ROS 2 Jazzy's launch where it is installed; everywhere, every
executable, parameter file and argument it names exists, and it starts what walk_demo starts."""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path

import pytest

from lipm_teleop.params import DEFAULT_PROFILE
from lipm_walk_gen.demo_graph import virtual_gamepad, walk_nodes

REPO = Path(__file__).resolve().parents[2]
LAUNCH = REPO / "src" / "lipm_walk_gen" / "launch" / "walk.launch.py"
OURS = ("lipm_stabilizer", "lipm_walk_gen", "lipm_teleop", "lipm_sim")
THEIRS = {("robot_state_publisher", "robot_state_publisher"), ("rviz2", "rviz2"), ("joy", None)}


def _tree() -> ast.Module:
    return ast.parse(LAUNCH.read_text())


def _calls(node: ast.AST, name: str) -> list[ast.Call]:
    return [c for c in ast.walk(node) if isinstance(c, ast.Call)
            and isinstance(c.func, ast.Name) and c.func.id == name]


def _keyword(call: ast.Call, name: str) -> str | None:
    for kw in call.keywords:
        if kw.arg == name:
            return kw.value.value if isinstance(kw.value, ast.Constant) else None
    raise AssertionError(f"Node(...) without {name}= at line {call.lineno}")


def _arguments() -> dict[str, str]:
    for node in _tree().body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "ARGUMENTS":
            return {name: default for name, default, _ in ast.literal_eval(node.value)}
    raise AssertionError("no ARGUMENTS in the launch file")


def _config_name(call: ast.Call, args: dict[str, str]) -> tuple[str, str]:
    """(package, file) of a _config(...) call; an f-string takes the arguments' defaults."""
    package, name = call.args
    assert isinstance(package, ast.Constant)
    if isinstance(name, ast.JoinedStr):
        text = ""
        for part in name.values:
            if isinstance(part, ast.Constant):
                text += part.value
            else:
                assert isinstance(part, ast.FormattedValue) and isinstance(part.value, ast.Name)
                text += args[part.value.id]
        return package.value, text
    assert isinstance(name, ast.Constant)
    return package.value, name.value


def _nodes() -> dict[tuple[str, str | None], ast.Call]:
    return {(_keyword(c, "package"), _keyword(c, "executable")): c
            for c in _calls(_tree(), "Node")}


def test_generate_launch_description_where_launch_is_installed():
    # (not just "launch": tests/conftest.py puts src/lipm_walk_gen, holding launch/, on the path)
    pytest.importorskip("launch_ros")
    pytest.importorskip("launch.actions")
    spec = importlib.util.spec_from_file_location("walk_launch", LAUNCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    names = {a.name for a in description.get_launch_arguments()}
    assert names == set(_arguments())


def test_every_executable_and_parameter_file_exists():
    args = _arguments()
    nodes = _nodes()
    assert set(nodes) - {(p, e) for p, e in nodes if p in OURS} == THEIRS
    for package, exe in nodes:
        if package in OURS:
            assert (REPO / "install" / package / "lib" / package / exe).is_file(), exe
    configs = [_config_name(c, args) for c in _calls(_tree(), "_config")]
    assert ("lipm_walk_gen", "walk.rviz") in configs
    for package, name in configs:
        assert (REPO / "src" / package / "config" / name).is_file(), (package, name)
        assert (REPO / "install" / package / "share" / package / "config" / name).is_file()


def test_every_argument_is_declared_and_used():
    declared = set(_arguments())
    tree = _tree()
    used = {c.args[0].value for name in ("arg", "flag") for c in _calls(tree, name)
            if isinstance(c.args[0], ast.Constant)}
    assert used == declared
    assert _arguments()["profile"] == DEFAULT_PROFILE


def _given(call: ast.Call) -> set[str]:
    """The parameter names of a Node(...) call's dict literals."""
    return {k.value for d in ast.walk(call) if isinstance(d, ast.Dict) for k in d.keys}


def _remaps(call: ast.Call, sim: bool) -> tuple[tuple[str, str], ...]:
    """A Node(...) call's remappings (``[...] if sim else [...]`` taken for ``sim``)."""
    for kw in call.keywords:
        if kw.arg == "remappings":
            value = kw.value
            if isinstance(value, ast.IfExp):
                value = value.body if sim else value.orelse
            return tuple(tuple(r) for r in ast.literal_eval(value))
    return ()


@pytest.mark.parametrize("sim", [False, True])
def test_it_starts_what_walk_demo_starts(sim: bool):
    args = _arguments()
    nodes = _nodes()
    specs = [*walk_nodes(args["profile"], sim), virtual_gamepad(Path("s.yaml"), args["profile"],
                                                                sim=sim)]
    for spec in specs:
        call = nodes[(spec.package, spec.executable)]
        if spec.config:
            assert (spec.package, spec.config) in [_config_name(c, args)
                                                   for c in _calls(call, "_config")]
        names, given = {name for name, _ in spec.params}, _given(call)
        # the launch file passes use_sim_time (sim's value) to each node that runs on sim time
        assert names - {"use_sim_time"} == given - {"use_sim_time"}, spec.executable
        if sim:
            assert ("use_sim_time" in names) == ("use_sim_time" in given), spec.executable
        assert _remaps(call, sim) == spec.remaps, spec.executable
