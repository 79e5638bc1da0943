"""The walk's node graph (``config/walk_graph.yaml``) as the command lines of its executables.

``launch/walk.launch.py`` loads the file with ``load_graph`` and leaves its substitutions to ROS
2's launch; ``Graph.resolve`` is how ``walk_demo`` expands them where ``launch`` may be absent (a
workspace without a ROS install). It knows the two substitutions the file uses, ``$(var NAME)``
and ``$(find-pkg-share PACKAGE)``, and refuses any other.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from ament_index_python.packages import get_package_prefix, get_package_share_directory

from lipm_common.paths import share_dir

GRAPH_FILE = share_dir("lipm_bringup", __file__) / "config" / "walk_graph.yaml"
_SUBSTITUTION = re.compile(r"\$\((\S+) ([^()]*)\)")
_SWITCH_VALUES = ("true", "false")


@dataclass(frozen=True)
class Argument:
    name: str
    default: str
    description: str

    @property
    def is_switch(self) -> bool:
        """A true/false argument (an ``if:`` on it asks for true, on others for non-empty)."""
        return self.default.lower() in _SWITCH_VALUES


@dataclass(frozen=True)
class NodeSpec:
    """One executable to start: ``<prefix>/lib/<package>/<executable> --ros-args ...``."""

    package: str
    executable: str
    params_files: tuple[str, ...] = ()
    params: tuple[tuple[str, str], ...] = ()
    remaps: tuple[tuple[str, str], ...] = ()

    def argv(self, prefix: Callable[[str], str] = get_package_prefix) -> list[str]:
        exe = Path(prefix(self.package)) / "lib" / self.package / self.executable
        ros_args: list[str] = []
        for path in self.params_files:
            ros_args += ["--params-file", path]
        for name, value in self.params:
            value = value or "''"  # rcl refuses "name:=" for the empty string
            ros_args += ["-p", f"{name}:={value}"]
        for source, target in self.remaps:
            ros_args += ["-r", f"{source}:={target}"]
        return [str(exe), *(["--ros-args", *ros_args] if ros_args else [])]

    def with_params(self, *params: tuple[str, str]) -> NodeSpec:
        return NodeSpec(self.package, self.executable, self.params_files,
                        self.params + params, self.remaps)


@dataclass(frozen=True)
class Graph:
    arguments: dict[str, Argument]
    nodes: tuple[dict[str, Any], ...]

    def resolve(
        self,
        values: Mapping[str, str],
        share: Callable[[str], str] = get_package_share_directory,
    ) -> list[NodeSpec]:
        """The nodes that start with the arguments ``values`` (the others at their defaults)."""
        unknown = sorted(set(values) - set(self.arguments))
        if unknown:
            raise ValueError(f"unknown argument(s) of the walk graph: {', '.join(unknown)}")
        # a default may name a package's share directory, never another argument
        args = {name: values[name] if name in values else _substitute(a.default, {}, share)
                for name, a in self.arguments.items()}
        for name, value in args.items():
            if self.arguments[name].is_switch and value.lower() not in _SWITCH_VALUES:
                raise ValueError(f"argument {name} is true or false, not {value!r}")

        def text(value: Any) -> str:
            return _substitute(_scalar(value), args, share)

        def holds(entry: Mapping[str, Any]) -> bool:
            name = entry.get("if")
            if name is None:
                return True
            value = args[name]
            return value.lower() == "true" if self.arguments[name].is_switch else value != ""

        specs = []
        for node in self.nodes:
            if not holds(node):
                continue
            files, params = [], []
            for entry in node.get("parameters", []):
                if isinstance(entry, str):
                    files.append(text(entry))
                else:
                    params += [(name, text(value)) for name, value in entry.items()]
            remaps = [(text(r["from"]), text(r["to"])) for r in node.get("remappings", [])
                      if holds(r)]
            specs.append(NodeSpec(node["package"], node["executable"], tuple(files),
                                  tuple(params), tuple(remaps)))
        return specs


def load_graph(path: Path = GRAPH_FILE) -> Graph:
    doc = yaml.safe_load(path.read_text())
    arguments = {
        name: Argument(name, str(spec["default"]), " ".join(str(spec["description"]).split()))
        for name, spec in doc["arguments"].items()
    }
    for node in doc["nodes"]:
        for entry in (node, *node.get("remappings", [])):
            if entry.get("if") is not None and entry["if"] not in arguments:
                raise ValueError(f"{path}: 'if: {entry['if']}' names no argument")
    return Graph(arguments, tuple(doc["nodes"]))


def _scalar(value: Any) -> str:
    """A YAML value as it is written on a command line (``-p name:=value``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _substitute(value: str, args: Mapping[str, str], share: Callable[[str], str]) -> str:
    def replace(match: re.Match[str]) -> str:
        kind, operand = match.group(1), match.group(2).strip()
        if kind == "var":
            return args[operand]
        if kind == "find-pkg-share":
            return share(operand)
        raise ValueError(f"unsupported substitution $({kind} ...) in the walk graph")

    return _SUBSTITUTION.sub(replace, value)
