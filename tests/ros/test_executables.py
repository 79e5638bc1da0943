"""Each executable is a real installed console script (a setup.cfg entry point) that behaves as
a ROS 2 node should: it appears in the graph under its node name, refuses an invalid parameter
with a reason and a non-zero exit, and stops on SIGINT and SIGTERM with exit code 0 and no
traceback."""

from __future__ import annotations

import signal

import pytest

from ros_harness import executable

pytestmark = pytest.mark.ros

# (package, executable, node name, an invalid parameter, the word its refusal must name)
EXECUTABLES = [
    ("lipm_walk_gen", "walk_generator", "walk_generator", "single_support_time:=-1.0"),
    ("lipm_teleop", "teleop", "teleop", "joy_timeout:=-1.0"),
    ("lipm_teleop", "virtual_gamepad", "virtual_gamepad", "rate:=-5.0"),
    ("lipm_teleop", "gamepad_bridge", "gamepad_bridge", "deadzone:=2.0"),
    ("lipm_stabilizer", "stabilizer", "stabilizer", "sensor_timeout:=-1.0"),
    ("lipm_sim", "simulator", "simulator", "real_time_factor:=-1.0"),
]
IDS = [e[1] for e in EXECUTABLES]


@pytest.mark.parametrize(("package", "exe", "node_name", "bad"), EXECUTABLES, ids=IDS)
@pytest.mark.parametrize("stop_signal", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_starts_in_graph_and_stops_cleanly(ros, nodes, package, exe, node_name, bad, stop_signal):
    assert executable(package, exe).is_file()
    proc = nodes.start(package, exe)
    assert ros.wait_for_node(node_name, timeout=30.0), proc.output()
    assert proc.popen.poll() is None, proc.output()
    proc.signal(stop_signal)
    assert proc.wait(timeout=10.0) == 0, proc.output()
    assert "Traceback" not in proc.output()


@pytest.mark.parametrize(("package", "exe", "node_name", "bad"), EXECUTABLES, ids=IDS)
def test_invalid_parameter_is_refused(nodes, package, exe, node_name, bad):
    proc = nodes.start(package, exe, ros_args=("-p", bad))
    code = proc.wait(timeout=30.0)
    out = proc.output()
    name = bad.split(":=")[0]
    assert code not in (None, 0), out
    assert name in out and "must be" in out, out
    assert "Traceback" not in out, out
