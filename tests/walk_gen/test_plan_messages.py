"""lipm_msgs/FootstepPlan to the core's plan: what is read, and what is refused where."""

from __future__ import annotations

import math

import pytest
from geometry_msgs.msg import Pose
from lipm_msgs.msg import FootstepPlan, PlannedFootstep
from std_msgs.msg import Header

from lipm_common.sides import Side
from lipm_walk_gen.footstep_plan import PlanError
from lipm_walk_gen.messages import plan_from_msg
from lipm_walk_gen.rotation import yaw_quaternion

pytestmark = pytest.mark.unit


def _foothold(side: int, x: float, y: float, yaw: float, duration: float = 0.0):
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = x, y, 0.3  # z: the plane's, ignored
    q = pose.orientation
    q.x, q.y, q.z, q.w = yaw_quaternion(yaw)
    return PlannedFootstep(side=side, pose=pose, duration=duration)


def _plan(*footholds, frame: str = "odom") -> FootstepPlan:
    return FootstepPlan(header=Header(frame_id=frame), footsteps=list(footholds))


def test_footholds_are_read_with_their_heading_and_period() -> None:
    steps = plan_from_msg(_plan(_foothold(1, 0.2, 0.085, 3.0), _foothold(2, 0.4, -0.1, -3.0, 0.9)),
                          "odom")
    assert [s.side for s in steps] == [Side.LEFT, Side.RIGHT]
    assert steps[0].pose == pytest.approx((0.2, 0.085, 3.0))
    assert steps[1].pose == pytest.approx((0.4, -0.1, -3.0))
    assert (steps[0].period, steps[1].period) == (None, 0.9)


def test_an_empty_plan_is_a_stop_in_any_frame() -> None:
    assert plan_from_msg(_plan(frame=""), "odom") == []


@pytest.mark.parametrize(("plan", "index", "words"), [
    (_plan(_foothold(1, 0.2, 0.1, 0.0), frame="map"), None, "frame 'map'"),
    (_plan(_foothold(1, 0.2, 0.1, 0.0), _foothold(3, 0.4, -0.1, 0.0)), 1, "side 3"),
    (_plan(_foothold(1, math.inf, 0.1, 0.0)), 0, "position not finite"),
])
def test_what_is_not_a_foothold_is_refused_where_it_is(plan, index, words) -> None:
    with pytest.raises(PlanError) as info:
        plan_from_msg(plan, "odom")
    assert info.value.index == index and words in str(info.value)


def test_an_orientation_that_is_not_a_rotation_is_refused() -> None:
    bad = _foothold(2, 0.2, -0.1, 0.0)
    bad.pose.orientation.w = 0.5
    with pytest.raises(PlanError) as info:
        plan_from_msg(_plan(_foothold(1, 0.2, 0.1, 0.0), bad), "odom")
    assert info.value.index == 1 and "unit quaternion" in str(info.value)
