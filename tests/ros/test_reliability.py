"""The walk graph's invariants under hostile sensors, crashed nodes and a gap in the targets.

Short runs of ``bench/reliability.py``'s scenarios, imported from there: one definition of
each scenario and of its checks (the long runs and their figures: that file). Limits are the
Talos URDF's: joint positions inside them; no joint moving further between two joint_states
than its velocity limit allows over their stamps; efforts strictly below the effort limits
(the stabilizer clips to them, so an effort at a limit is a clipped one).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
import reliability as rel

pytestmark = pytest.mark.ros

# The stabilizer takes a tick's dt from the stamps as float seconds: near 1.7e9 s they resolve
# 2.4e-7 s, 5e-5 of a 5 ms tick, so a joint moving at its velocity limit can be that much over
# the bound computed here from the integer stamps.
STEP_TOLERANCE = 1.0 + 1e-4
BASE_TOLERANCE = 0.05  # [m] how far the base may be from where it was when a node died


def violations(check: rel.JointCheck) -> list[str]:
    """The joint_states invariants of the module docstring that ``check`` breaks."""
    return [
        what for what, bad in (
            ("no messages", check.messages == 0),
            ("non-finite values", check.non_finite > 0),
            ("positions outside the limits", check.outside_limits > 0),
            ("stamps not increasing", check.stamps_not_increasing > 0),
            ("a step beyond velocity limit x d stamp", check.step_ratio > STEP_TOLERANCE),
            ("clipped efforts", check.efforts_at_limit > 0),
        ) if bad
    ]


def assert_bounded(check: rel.JointCheck) -> None:
    problems = violations(check)
    assert not problems, f"{', '.join(problems)}: {check.line()}"


def test_garbage_sensors_leave_joint_states_finite_bounded_and_flowing(ros, nodes):
    result = rel.garbage_sensors(ros, nodes, seconds=5.0, settle=1.0)
    assert int(result.rejected_imu) > 0 and int(result.rejected_wrench) > 0, "no garbage came"
    assert result.alive
    assert_bounded(result.joints)
    assert result.base.non_finite == 0
    assert result.joints.longest_silence < 1.0, result.joints.line()


def test_walk_generator_restart_keeps_the_joints_bounded_and_the_base_where_it_was(ros, nodes):
    result = rel.restart(ros, nodes, "walk_generator", walked=0.25, after=2.0)
    assert not math.isnan(result.resumed_after), "no joint_states after the restart"
    problems = violations(result.joints)
    if abs(result.x_first - result.x_before) > BASE_TOLERANCE:
        problems.append("the base jumped")
    if result.x_min < result.x_before - BASE_TOLERANCE:
        problems.append("the base was dragged back")
    report = "\n".join(result.lines())
    assert not problems, f"{', '.join(problems)}\n{report}"


def test_stabilizer_restart_keeps_the_joints_bounded(ros, nodes):
    result = rel.restart(ros, nodes, "stabilizer", walked=0.1, after=2.0)
    assert not math.isnan(result.resumed_after), "no joint_states after the restart"
    assert_bounded(result.joints)


def test_a_100_ms_target_gap_keeps_the_joints_bounded_and_efforts_unclipped(ros, nodes):
    result = rel.target_gap(ros, nodes, (100,), lead=2.0)
    assert result.alive
    assert_bounded(result.steady)
    assert_bounded(result.around[0])


def test_command_floods_leave_every_output_finite_and_in_range(ros, nodes):
    """Garbage step_command, cmd_vel and joy at 1 kHz: the walk's outputs stay finite and
    inside the joint limits, teleop's commands in range (efforts may clip when the walk
    generator falls behind the flood: reported by the suite, not asserted)."""
    result = rel.floods(ros, nodes, seconds=4.0)
    assert result.alive
    assert result.joints.messages > 0 and result.targets > 0
    assert result.joints.non_finite == 0 and result.joints.outside_limits == 0
    assert result.joints.step_ratio <= STEP_TOLERANCE, result.joints.line()
    assert result.targets_non_finite == 0 and result.teleop_out_of_range == 0


def test_parameter_fuzz_is_answered_and_leaves_the_walk_bounded(ros, nodes):
    result = rel.param_fuzz(ros, nodes, seconds=4.0)
    assert result.alive
    assert sum(result.refused.values()) > 0 and not any(result.unanswered.values())
    assert result.accepted["stabilizer"] == 0  # its parameters apply at start-up only
    assert_bounded(result.joints)
