"""interfaces/tf2_msgs, the pip-only set-up's TFMessage, is ROS 2 Jazzy's: the same definition,
hence the same type hash, so a real RViz or tf2 listener reads the /tf this workspace publishes.

The reference is any other tf2_msgs installed here (a ROS 2 install, or the development tools'
build of the upstream sources in .venv, which the set-up then prefers to ours): its definition,
and its type hash where ours is built too.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[1]
OURS = REPO / "interfaces" / "tf2_msgs"
BUILT = REPO / "install" / "tf2_msgs" / "share" / "tf2_msgs" / "msg" / "TFMessage.json"


def _type_hash(description: Path) -> str:
    """The RIHS01 type hash rosidl wrote for TFMessage (its first entry is the message's own)."""
    entry = json.loads(description.read_text())["type_hashes"][0]
    assert entry["type_name"] == "tf2_msgs/msg/TFMessage"
    return entry["hash_string"]


def _other_installs(name: str) -> list[Path]:
    """``name`` (TFMessage.msg, TFMessage.json) of every tf2_msgs on the ament prefix path but
    ours."""
    found = []
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        path = Path(prefix) / "share" / "tf2_msgs" / "msg" / name
        if prefix and path.is_file() and path.resolve().parent != BUILT.resolve().parent:
            found.append(path)
    return found


def _definition(msg_file: Path) -> list[str]:
    """The fields of a .msg file, without comments and blank lines."""
    lines = (line.split("#", 1)[0].strip() for line in msg_file.read_text().splitlines())
    return [line for line in lines if line]


def test_the_definition_is_the_transforms_array_alone() -> None:
    assert _definition(OURS / "msg" / "TFMessage.msg") == [
        "geometry_msgs/TransformStamped[] transforms"]


def test_the_definition_is_every_other_installed_tf2_msgs_one() -> None:
    others = _other_installs("TFMessage.msg")
    if not others:
        pytest.skip("no other tf2_msgs installed to compare with")
    ours = _definition(OURS / "msg" / "TFMessage.msg")
    assert {str(o): _definition(o) for o in others} == {str(o): ours for o in others}


def test_our_build_has_the_type_hash_of_every_other_installed_tf2_msgs() -> None:
    if not BUILT.is_file():
        pytest.skip("interfaces/tf2_msgs is not built here (another tf2_msgs is installed)")
    others = _other_installs("TFMessage.json")
    if not others:
        pytest.skip("no other tf2_msgs installed to compare with")
    ours = _type_hash(BUILT)
    assert {str(o): _type_hash(o) for o in others} == {str(o): ours for o in others}
