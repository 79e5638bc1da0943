"""Bags written with BagWriter read back as the arrays that went in."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from rosbags.highlevel import AnyReader
from walk_bags import COM_OFFSET, ORIGIN_NS, PLAN_TIME, RECEIVE_DELAY_NS, STEPS, STRIDES

from lipm_analysis.bag_io import (
    PLAN_TOPICS,
    SIM_TOPICS,
    WALK_TOPICS,
    bag_writer,
    read_bag,
    walk_since,
)
from lipm_common.sides import Side, Support

pytestmark = pytest.mark.unit


def test_bag_carries_types_and_definitions(walk_bag: Path):
    meta = yaml.safe_load((walk_bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["storage_identifier"] == "mcap"
    recorded = {t["topic_metadata"]["name"]: t["topic_metadata"]["type"]
                for t in meta["topics_with_message_count"]}
    assert recorded == {("/" + k).replace("//", "/"): v for k, v in WALK_TOPICS.items()}
    with AnyReader([walk_bag]) as reader:  # no default typestore: definitions from the bag
        defs = {c.topic: c.msgdef.data for c in reader.connections}
    assert "MSG: lipm_msgs/Footstep" in defs["/walk_target"]
    assert "float64 stride_x" in defs["/step_command"]


def test_walk_reads_back(walk_bag: Path):
    bag = read_bag(walk_bag)
    walk = bag.walk
    assert walk is not None and bag.walk_timing is not None
    assert bag.origin_ns == ORIGIN_NS + RECEIVE_DELAY_NS  # t = 0: the first Joy's arrival
    assert np.allclose(np.diff(walk.t), 0.005)
    assert np.isclose(walk.t[0], -1e-3)
    assert np.allclose(bag.walk_timing.receive - bag.walk_timing.stamp, 1e-3)
    assert walk.step_index.max() == STEPS
    assert set(np.unique(walk.support)) == set(Support)
    assert walk.com[-1, 0] > 0.4  # forward
    assert bag.foot_quaternions is not None and bag.foot_quaternions.shape == (len(walk.t), 2, 4)


def test_footholds_commands_and_joints(walk_bag: Path):
    bag = read_bag(walk_bag)
    assert [f.index for f in bag.footholds] == list(range(STEPS))
    assert [f.side for f in bag.footholds[:2]] in ([Side.LEFT, Side.RIGHT], [Side.RIGHT, Side.LEFT])
    fixed = [f.fixed_at for f in bag.footholds]
    assert fixed == sorted(fixed)
    assert all(f.fixed_at < f.touchdown for f in bag.footholds)
    assert bag.commands is not None
    assert sorted(set(bag.commands.values[:, 1])) == sorted({0.0, *STRIDES})
    assert bag.joints is not None and "leg_left_4_joint" in bag.joints.names
    assert bag.joints.position.shape == (len(bag.walk.t), len(bag.joints.names))
    assert bag.base is not None and bag.base.position.shape == (len(bag.walk.t), 3)


def test_missing_topics_are_none(tmp_path: Path, walk_bag: Path):
    bag = read_bag(walk_bag)
    assert bag.diagnostics == ()  # the fixture records no /diagnostics
    only = tmp_path / "only_joy"
    with bag_writer(only, {"joy": WALK_TOPICS["joy"]}):
        pass
    empty = read_bag(only)
    assert empty.walk is None and empty.joints is None and empty.footholds == ()


def test_walk_since_crops_samples(walk_bag: Path):
    walk = read_bag(walk_bag).walk
    assert walk is not None
    later = walk_since(walk, 1.0)
    assert later.t[0] >= 1.0 and len(later.t) == int(np.sum(walk.t >= 1.0))
    assert later.com.shape == (len(later.t), 3)


def test_a_simulated_run_reads_on_its_own_clock(sim_bag: Path, walk_bag: Path):
    bag, plain = read_bag(sim_bag), read_bag(walk_bag)
    assert bag.sim_clock and not plain.sim_clock
    assert bag.walk is not None and plain.walk is not None
    # stamps from the first Joy's stamp, receive times from its arrival: the same time axis
    assert np.allclose(bag.walk.t, plain.walk.t + 1e-3)
    assert bag.walk_timing is not None and np.isclose(bag.walk_timing.receive[0], 0.0)
    assert np.allclose([f.touchdown for f in bag.footholds],
                       [f.touchdown + 1e-3 for f in plain.footholds])
    for topic in SIM_TOPICS:
        assert bag.counts[f"/{topic}"] == len(bag.walk.t), topic
    assert bag.stabilizer_joints is bag.commanded and plain.stabilizer_joints is plain.joints
    assert bag.joints is not None and bag.commanded is not None
    assert bag.joints.names == bag.commanded.names[::-1]
    # ground_truth/base_pose and base_pose are told apart; the robot stands on the first
    assert bag.robot_base is bag.true_base and plain.robot_base is plain.base
    assert bag.base is not None and bag.true_base is not None and bag.true_com is not None
    assert np.allclose(bag.true_com.position - bag.walk.com, COM_OFFSET)
    assert bag.measured_zmp is not None and bag.true_zmp is not None
    assert plain.true_base is None and plain.measured_zmp is None and plain.commanded is None


def test_footstep_plans_read_back_as_rows_and_are_walked(plan_bag: Path, walk_bag: Path):
    bag = read_bag(plan_bag)
    assert read_bag(walk_bag).plans == ()  # no footstep_plan in the bag: no plans
    assert bag.counts[f"/{next(iter(PLAN_TOPICS))}"] == 1
    (plan,) = bag.plans
    assert plan.receive == pytest.approx(PLAN_TIME)  # from the first Joy, received with it
    rows = plan.footholds
    assert rows.shape == (5, 4) and list(rows[:, 3]) == [Side.LEFT, Side.RIGHT] * 2 + [Side.LEFT]
    # the generator walks a plan exactly: the footholds landed are the planned ones
    walked = np.array([(*f.position[:2], f.yaw, f.side) for f in bag.footholds])
    assert np.allclose(walked, rows, atol=1e-9)
    assert len(set(np.round(rows[:, 2], 6))) > 2  # it turns
