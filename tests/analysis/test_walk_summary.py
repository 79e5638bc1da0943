"""Summary statistics: rates and jitter, steps and shape, latencies, non-finite counts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from walk_bags import COM_OFFSET, STEPS, ZMP_OFFSET

from lipm_analysis.bag_io import Commands, Foothold, JoyInput, Timing, read_bag
from lipm_analysis.plot_walk import start_feet
from lipm_analysis.walk_summary import (
    format_summary,
    latencies,
    rate_stats,
    shape,
    sim_figures,
    steps,
)
from lipm_common.sides import Side

pytestmark = pytest.mark.unit


def test_rate_stats_of_an_exact_clock_with_one_sample_missing():
    stamp = np.delete(np.arange(401) * 0.005, 100)
    receive = stamp + 0.002
    s = rate_stats(Timing(receive, stamp), 200.0)
    assert s.count == 400 and s.missing == 1
    assert s.receive_rate == pytest.approx(399 / 2.0)
    assert s.max_gap_ms == pytest.approx(10.0)
    assert s.delay_ms_p50 == pytest.approx(2.0)
    assert s.jitter_p99_ms == pytest.approx(0.0, abs=1e-9)


def _foothold(index: int, side: int, x: float, y: float, yaw: float) -> Foothold:
    return Foothold(index, side, np.array([x, y, 0.0]), yaw, 0.0, 0.0)


def test_steps_and_shape_forward_turn_right_backward():
    start = (_foothold(-1, Side.LEFT, 0.0, 0.085, 0.0), _foothold(-1, Side.RIGHT, 0.0, -0.085, 0.0))
    holds = (
        _foothold(0, Side.LEFT, 0.25, 0.085, 0.0),
        _foothold(1, Side.RIGHT, 0.5, -0.085, 0.0),
        _foothold(2, Side.LEFT, 0.6, 0.085, -0.3),
        _foothold(3, Side.RIGHT, 0.6, -0.085, -0.6),
        _foothold(4, Side.LEFT, 0.45, 0.0, -0.6),
    )
    walk = steps(holds, start)
    assert [s.number for s in walk] == [1, 2, 3, 4, 5]
    assert walk[0].stride == pytest.approx(0.25) and walk[1].stride == pytest.approx(0.25)
    assert walk[3].turn == pytest.approx(-0.3)
    assert shape(walk) == [("forward", 1, 2), ("turn right", 3, 4), ("backward", 5, 5)]


def test_latency_from_joy_change_to_command_and_foothold():
    joy = JoyInput(Timing(np.array([0.0, 1.0, 2.0, 3.0]), np.zeros(4)),
                   axes=((0.0,), (0.5,), (0.5,), (1.0,)), buttons=((1,),) * 4)
    commands = Commands(Timing(np.array([0.5, 1.01, 2.5, 3.02]), np.zeros(4)),
                        np.array([[1, 0.0, 0, 0], [1, 0.1, 0, 0], [1, 0.1, 0, 0], [1, 0.2, 0, 0]]))
    holds = (Foothold(0, Side.LEFT, np.zeros(3), 0.0, 2.0, 1.5),)
    lat = latencies(joy, commands, holds)
    assert lat.joy_to_command == pytest.approx([0.01, 0.02])
    assert lat.joy_to_foothold == pytest.approx([0.5])  # the second change has no foothold after


def test_summary_of_a_recorded_walk(walk_bag: Path):
    bag = read_bag(walk_bag)
    text = format_summary(bag, 200.0, None, start_feet(bag))
    assert f"steps taken: {STEPS}" in text
    # three strides, the stop's capture step (forward here) and its closing step in place
    assert "shape: forward (steps 1-4), then in place (step 5)" in text
    assert "walk_target: 1661 messages; rate 200.00 Hz by receive time (+0.00 %" in text
    assert "0 samples missing" in text
    assert "non-finite values: 0" in text
    assert "IK residuals: not computed" in text


def test_figures_of_a_simulated_walk(sim_bag: Path, walk_bag: Path):
    bag = read_bag(sim_bag)
    fig = sim_figures(bag)
    assert fig is not None and sim_figures(read_bag(walk_bag)) is None
    assert not fig.fell and 0.95 < fig.min_base_height < 1.1  # the IK's base, half sitting
    assert fig.com_error_rms == pytest.approx(np.linalg.norm(COM_OFFSET[:2]))
    assert fig.com_error_max == pytest.approx(fig.com_error_rms)
    assert fig.zmp_error_rms == pytest.approx(np.linalg.norm(ZMP_OFFSET[:2]))
    assert fig.zmp_measured_share == 1.0 and fig.contact_zmp_error_rms == pytest.approx(0.0)
    assert fig.real_time_factor == pytest.approx(1.0)
    text = format_summary(bag, 200.0, None, start_feet(bag))
    assert "fell: no (ground-truth base height min" in text
    assert "CoM tracking error, ground_truth/com vs walk_target: rms 2.0 mm" in text
    assert "measured_zmp (stabilizer, foot wrenches) vs walk_target: rms 5.0 mm (100 %" in text
    assert "real-time factor: 1.000" in text
    assert "joint_command: 1661 messages" in text and "stamps on the simulated clock" in text
    assert f"steps taken: {STEPS}" in text and "non-finite values: 0" in text
