"""interfaces/tf2_msgs, the pip-only set-up's TFMessage, is ROS 2 Jazzy's: the same definition,
hence the same type hash, so a real RViz or tf2 listener reads the /tf this workspace publishes.

The reference is any other tf2_msgs installed here (a ROS 2 install, or the development tools'
build of the upstream sources in .venv); without one, only our own build is checked.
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


def _other_installs() -> list[Path]:
    """TFMessage.json of every tf2_msgs on the ament prefix path but ours."""
    found = []
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        json_file = Path(prefix) / "share" / "tf2_msgs" / "msg" / "TFMessage.json"
        if prefix and json_file.is_file() and json_file.resolve() != BUILT.resolve():
            found.append(json_file)
    return found


def test_the_definition_is_the_transforms_array_alone() -> None:
    assert (OURS / "msg" / "TFMessage.msg").read_text().strip() == (
        "geometry_msgs/TransformStamped[] transforms"
    )


def test_our_build_has_the_type_hash_of_every_other_installed_tf2_msgs() -> None:
    if not BUILT.is_file():
        pytest.skip("interfaces/tf2_msgs is not built here (another tf2_msgs is installed)")
    others = _other_installs()
    if not others:
        pytest.skip("no other tf2_msgs installed to compare with")
    ours = _type_hash(BUILT)
    assert {str(o): _type_hash(o) for o in others} == {str(o): ours for o in others}
