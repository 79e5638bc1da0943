"""config/walk.rviz shows what the walk publishes, through ROS: each display's topic carries
its type, every frame it names is on the TF tree rooted at its fixed frame (or is a link of the
robot, which robot_state_publisher puts there), and the walk's markers are in that tree, stamped
with the walk's time."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import pytest
import yaml
from lipm_msgs.msg import StepCommand, WalkTarget
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from lipm_stabilizer.robot_model import resolve_robot_files

pytestmark = pytest.mark.ros

CONFIG = Path(__file__).resolve().parents[2] / "src/lipm_bringup/config/walk.rviz"
DOC = yaml.safe_load(CONFIG.read_text())["Visualization Manager"]
DISPLAY_TYPES = {
    "rviz_default_plugins/MarkerArray": "visualization_msgs/msg/MarkerArray",
    "rviz_default_plugins/PointStamped": "geometry_msgs/msg/PointStamped",
    "rviz_default_plugins/Odometry": "nav_msgs/msg/Odometry",
}
"""The message type of each topic display walk.rviz uses (RobotModel's robot_description comes
from robot_state_publisher, not from the walk)."""


def _topics() -> dict[str, str]:
    topics = {}
    for display in DOC["Displays"]:
        if display["Class"] in DISPLAY_TYPES:
            topics[display["Topic"]["Value"]] = DISPLAY_TYPES[display["Class"]]
        else:
            assert display["Class"] in ("rviz_default_plugins/Grid",
                                        "rviz_default_plugins/RobotModel",
                                        "rviz_default_plugins/TF"), display["Class"]
    return topics


def _robot_links() -> set[str]:
    import xml.etree.ElementTree as ET

    urdf, _ = resolve_robot_files("talos", "", "")
    return {link.get("name") for link in ET.parse(urdf).getroot().findall("link")}


def _tree(tf: list[TFMessage], root: str) -> set[str]:
    parents = {t.child_frame_id: t.header.frame_id for m in tf for t in m.transforms}
    joined, frontier = {root}, deque([root])
    while frontier:
        frame = frontier.popleft()
        children = [c for c, p in parents.items() if p == frame and c not in joined]
        joined.update(children)
        frontier.extend(children)
    return joined


def test_walk_rviz_shows_what_the_walk_publishes(ros, nodes):
    tf = ros.subscribe(TFMessage, "/tf")
    markers = ros.subscribe(MarkerArray, "footstep_markers")
    targets = ros.subscribe(WalkTarget, "walk_target")
    started = [nodes.start("lipm_stabilizer", "stabilizer"),
               nodes.start("lipm_walk_gen", "walk_generator")]
    log = lambda: "\n".join(p.output() for p in started)  # noqa: E731
    command = ros.publisher(StepCommand, "step_command")
    assert ros.wait_for(lambda: len(tf) > 10 and len(markers) > 0, timeout=40.0), log()
    for _ in range(150):  # a few steps: placed and planned soles are drawn
        command.publish(StepCommand(walk=True, stride_x=0.1))
        ros.spin_for(0.02)

    published = dict(ros.node.get_topic_names_and_types())
    for topic, kind in _topics().items():
        assert kind in published.get(topic, []), f"{topic}: {published.get(topic)}"

    fixed = DOC["Global Options"]["Fixed Frame"]
    tree = _tree(tf.messages, fixed)
    assert {"odom", "base_link", "base_footprint"} <= tree
    shown = set(next(d for d in DOC["Displays"] if d["Class"].endswith("/TF"))["Frames"])
    shown.discard("All Enabled")
    assert shown <= tree | _robot_links(), shown - tree  # links hang under base_link

    arrays = [a for a in markers.messages if a.markers]
    assert {m.ns for a in arrays for m in a.markers} >= {"placed", "planned", "support_polygon"}
    frames = {m.header.frame_id for a in arrays for m in a.markers}
    assert frames and frames <= tree, f"marker frames {frames}, tree from {fixed}: {tree}"
    walk_time = {(t.header.stamp.sec, t.header.stamp.nanosec) for t in targets.messages}
    stamps = {(m.header.stamp.sec, m.header.stamp.nanosec) for a in arrays for m in a.markers}
    stamps = {s for s in stamps if s >= min(walk_time)}  # DDS may drop a new writer's first
    assert stamps and stamps <= walk_time  # the time of a sample of the walk
