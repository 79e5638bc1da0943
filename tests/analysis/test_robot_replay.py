"""The robot replayed from joint states: FK matches the targets the stabilizer solved, with the
base from base_pose or from the support sole; the stick figure and the snapshot choice."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lipm_analysis.bag_io import read_bag
from lipm_analysis.plot_walk import snapshot_samples
from lipm_analysis.robot_replay import BODY, LEFT_LIMB, RIGHT_LIMB, RobotReplay, ik_residuals, load

pytestmark = pytest.mark.unit


@pytest.fixture(scope="module")
def robot():
    return load()


def test_ik_residuals_with_the_recorded_base(walk_bag: Path, robot):
    bag = read_bag(walk_bag)
    res = ik_residuals(bag, RobotReplay(robot, bag.joints.names))
    assert res.stamp.size == len(bag.walk.t) and not res.base_from_sole
    assert res.foot_position.max() < 1e-6
    assert res.foot_orientation.max() < 1e-6
    assert res.com.max() < 1e-6


def test_ik_residuals_with_the_base_from_the_support_sole(contract_bag: Path, robot):
    bag = read_bag(contract_bag)
    assert bag.base is None
    res = ik_residuals(bag, RobotReplay(robot, bag.joints.names))
    assert res.base_from_sole
    assert res.foot_position.max() < 1e-6 and res.com.max() < 1e-6


def test_unknown_joint_names_are_refused(robot):
    with pytest.raises(ValueError, match="not in the robot model"):
        RobotReplay(robot, ["leg_left_1_joint", "tail_joint"])


def test_stick_figure_stands_on_its_soles(walk_bag: Path, robot):
    bag = read_bag(walk_bag)
    replay = RobotReplay(robot, bag.joints.names)
    q = replay.configuration(bag.joints.position[0], bag.base.position[0],
                             bag.base.quaternion[0])
    kin = replay.kinematics(q)
    assert set(kin.limbs) == {BODY, LEFT_LIMB, RIGHT_LIMB}
    assert kin.segments.shape == (len(kin.limbs), 2, 3)
    assert kin.left_sole.translation[2] == pytest.approx(0.0, abs=1e-6)
    assert kin.head[2] > 1.2 and kin.com[2] == pytest.approx(bag.walk.com[0, 2], abs=1e-6)


def test_snapshots_at_mid_single_support_spread_over_the_walk(walk_bag: Path):
    w = read_bag(walk_bag).walk
    picks = snapshot_samples(w.support, w.phase, w.step_index, 3)
    assert len(picks) == 3 and picks == sorted(picks)
    assert all(w.support[k] != 0 and abs(w.phase[k] - 0.5) < 0.01 for k in picks)
    assert len({int(w.step_index[k]) for k in picks}) == 3
    standing = np.zeros(10, dtype=int)
    assert snapshot_samples(standing, np.zeros(10), standing, 3) == [0, 9]
