"""walk_demo end to end: a short scenario through the whole graph (the installed executables,
as `make demo` runs them), then its recording; the same with the simulator in the loop (`make
demo SIM=1`); and a clean stop when interrupted mid-walk."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path

import numpy as np
import pytest

from lipm_analysis.bag_io import SIM_TOPICS, WALK_TOPICS, WalkBag, qualified, read_bag
from lipm_analysis.walk_summary import non_finite, sim_figures
from lipm_bringup.walk_demo import BAG_NAME
from lipm_sim.params import FALL_HEIGHT
from ros_harness import executable

pytestmark = pytest.mark.ros

# Walk pressed at 1.0 s, 0.2 m strides, stop at 3.7 s: a few regular steps and the stop's two.
SCENARIO = """\
description: test - 5 steps forward
duration: 9.0
frames:
  - {time: 0.0, buttons: [enable], sticks: {stride_x: 0.0}}
  - {time: 1.0, buttons: [enable, walk], sticks: {stride_x: 0.8}}
  - {time: 1.3, buttons: [enable]}
  - {time: 3.7, buttons: [enable, stop]}
  - {time: 4.0, buttons: [enable]}
"""
OUTPUTS = ("walk_topview.png", "walk_timeseries.png", "walk_robot.png", "summary.txt")


@contextmanager
def _demo(tmp_path: Path, scenario: str, *options: str) -> Iterator[subprocess.Popen[str]]:
    """walk_demo running the scenario; killed (its whole session) if a test leaves it running."""
    path = tmp_path / "scenario.yaml"
    path.write_text(scenario)
    argv = [str(executable("lipm_bringup", "walk_demo")), "--scenario", str(path),
            "--output", str(tmp_path / "out"), "--domain-id", os.environ["ROS_DOMAIN_ID"],
            *options]
    demo = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        yield demo
    finally:
        if demo.poll() is None:
            os.killpg(demo.pid, signal.SIGKILL)
            demo.wait(10)


def _our_processes() -> list[int]:
    """PIDs of installed lipm executables running in this test run's ROS domain."""
    domain = f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}".encode()
    found = []
    for proc in Path("/proc").iterdir():
        try:
            cmdline = (proc / "cmdline").read_bytes()
            environ = (proc / "environ").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"/install/lipm_" in cmdline and domain in environ and int(proc.name) != os.getpid():
            found.append(int(proc.name))
    return found


@pytest.fixture(autouse=True)
def _no_leftovers() -> Iterator[None]:
    """A test that fails with processes of the demo left running kills them, so that they do
    not publish into the tests after it (they share this run's ROS domain)."""
    yield
    for pid in _our_processes():
        with suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)


def test_short_scenario_through_the_graph(tmp_path: Path):
    with _demo(tmp_path, SCENARIO) as demo:
        out, _ = demo.communicate(timeout=120)
    assert demo.returncode == 0, out
    assert "[walk_demo] done" in out and "summary.txt" in out
    assert not _our_processes()
    for name in OUTPUTS:
        assert (tmp_path / "out" / name).is_file(), out

    bag = read_bag(tmp_path / "out" / BAG_NAME)
    for topic in WALK_TOPICS:
        assert bag.counts.get(qualified(topic), 0) > 0, (topic, bag.counts)
    assert bag.walk is not None and bag.joints is not None and bag.walk_timing is not None
    _assert_walked_and_rested(bag)
    # Once up, the stabilizer answered every walk target with its joint states (the last ones
    # may still have been on their way when the recording stopped).
    targets, answered = bag.walk_timing.stamp, bag.joints.timing.stamp
    assert np.all(np.diff(np.round(targets * 1e9).astype(np.int64)) % 5_000_000 == 0)
    since_up = targets[targets >= answered.min()]
    assert len(np.setdiff1d(np.round(since_up, 6), np.round(answered, 6))) <= 2
    assert not any(non_finite(bag).values())
    summary = (tmp_path / "out" / "summary.txt").read_text()
    assert f"steps taken: {len(bag.footholds)}" in summary and "non-finite values: 0" in summary


def _assert_walked_and_rested(bag: WalkBag) -> None:
    """The scenario's walk, whatever the machine's timing: footholds fixed in order, forward
    strides, at rest at the end on two feet side by side."""
    assert bag.walk is not None
    assert len(bag.footholds) >= 3
    assert [f.index for f in bag.footholds] == list(range(len(bag.footholds)))
    assert int(bag.walk.step_index.max()) == len(bag.footholds)
    assert bag.walk.com[-1, 0] > 0.3  # it went forward
    last, other = bag.footholds[-1], bag.footholds[-2]
    assert abs(last.position[0] - other.position[0]) < 1e-9  # closed alongside
    assert np.allclose(bag.walk.com_velocity[-1], 0.0, atol=1e-9)


def test_short_scenario_with_the_simulator(tmp_path: Path):
    # Half real time: the loop through ROS keeps its 5 ms periods on two shared cores (the
    # nodes run on the simulated clock, so the walk is the same; 9 s take 18 s).
    with _demo(tmp_path, SCENARIO, "--sim", "--real-time-factor", "0.5") as demo:
        out, _ = demo.communicate(timeout=90)
    assert demo.returncode == 0, out
    assert not _our_processes()
    for name in OUTPUTS:
        assert (tmp_path / "out" / name).is_file(), out
    bag = read_bag(tmp_path / "out" / BAG_NAME)
    for topic in (*WALK_TOPICS, *SIM_TOPICS):
        assert bag.counts.get(qualified(topic), 0) > 0, (topic, bag.counts)
    assert bag.sim_clock and bag.walk is not None and bag.true_base is not None
    _assert_walked_and_rested(bag)
    assert bag.true_base.position[:, 2].min() > FALL_HEIGHT  # the robot did not fall
    assert not any(non_finite(bag).values())
    figures = sim_figures(bag)
    assert figures is not None and not figures.fell
    assert figures.com_error_rms < 0.03, figures  # it walked along (a standing robot: ~0.4 m)
    summary = (tmp_path / "out" / "summary.txt").read_text()
    assert "fell: no" in summary and "non-finite values: 0" in summary


def test_interrupt_stops_every_process(tmp_path: Path):
    with _demo(tmp_path, SCENARIO.replace("duration: 9.0", "duration: 60.0")) as demo:
        deadline = time.monotonic() + 60
        assert demo.stdout is not None
        for line in demo.stdout:
            if "playing" in line or time.monotonic() > deadline:
                break
        assert len(_our_processes()) >= 4
        os.kill(demo.pid, signal.SIGINT)
        out, _ = demo.communicate(timeout=20)
    assert demo.returncode == 130, out
    assert "every started process is stopped" in out
    assert not _our_processes()
    assert read_bag(tmp_path / "out" / BAG_NAME).walk is not None  # the partial bag is closed
