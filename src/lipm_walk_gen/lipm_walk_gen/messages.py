"""Conversions between the pattern core's samples and lipm_msgs (the only ROS types here).

Pattern time t (seconds since the generator started) becomes a stamp as
``origin_ns + round(t * 1e9)``: integer nanoseconds, so 200 Hz samples are exactly 5 ms apart.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from builtin_interfaces.msg import Time as TimeMsg
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from lipm_msgs.msg import Footstep as FootstepMsg
from lipm_msgs.msg import FootstepPlan, WalkTarget
from std_msgs.msg import Header

from lipm_common.sides import Side
from lipm_walk_gen.footstep_plan import PlanError, PlannedStep
from lipm_walk_gen.pattern import FootPose, Footstep, PatternSample
from lipm_walk_gen.rotation import heading

QUATERNION_TOLERANCE = 1e-3
"""How far from unit length a foothold's quaternion may be."""

Vector = Sequence[float] | np.ndarray


def pattern_stamp(origin_ns: int, t: float) -> TimeMsg:
    """The stamp of pattern time ``t``."""
    sec, nanosec = divmod(origin_ns + round(t * 1e9), 1_000_000_000)
    return TimeMsg(sec=sec, nanosec=nanosec)


def _set_xyz(msg: Point | Vector3, v: Vector) -> None:
    msg.x, msg.y, msg.z = float(v[0]), float(v[1]), float(v[2])


def _set_xyzw(msg: Quaternion, q: Vector) -> None:
    """A (x, y, z, w) quaternion."""
    msg.x, msg.y, msg.z, msg.w = float(q[0]), float(q[1]), float(q[2]), float(q[3])


def _set_pose(msg: Pose, foot: FootPose) -> None:
    _set_xyz(msg.position, foot.position)
    _set_xyzw(msg.orientation, foot.quaternion)


def point(v: Vector) -> Point:
    msg = Point()
    _set_xyz(msg, v)
    return msg


def _fill_footstep(msg: FootstepMsg, f: Footstep, origin_ns: int) -> FootstepMsg:
    msg.index, msg.side = f.index, f.side
    _set_pose(msg.pose, f.pose)
    msg.touchdown = pattern_stamp(origin_ns, f.touchdown)
    return msg


def footstep_msg(f: Footstep, origin_ns: int) -> FootstepMsg:
    return _fill_footstep(FootstepMsg(), f, origin_ns)


def fill_walk_target(
    msg: WalkTarget, header: Header, s: PatternSample, origin_ns: int
) -> WalkTarget:
    """``msg`` set to one sample (``header``: its stamp and frame); the node reuses one message
    from tick to tick."""
    msg.header = header
    msg.step_index, msg.support, msg.phase = s.step_index, s.support, float(s.phase)
    _set_xyz(msg.com, s.com)
    _set_xyz(msg.com_velocity, s.com_velocity)
    _set_xyz(msg.com_acceleration, s.com_acceleration)
    _set_xyz(msg.zmp, s.zmp)
    _set_pose(msg.left_foot, s.left_foot)
    _set_pose(msg.right_foot, s.right_foot)
    _set_xyzw(msg.base_orientation, s.base_orientation)
    _fill_footstep(msg.next_footstep, s.next_footstep, origin_ns)
    return msg


def yaw_of(q: Quaternion) -> float:
    """The heading of a unit quaternion; ``ValueError`` if it is not finite or not unit."""
    values = (q.x, q.y, q.z, q.w)
    if not all(map(math.isfinite, values)):
        raise ValueError("orientation not finite")
    if abs(math.sqrt(sum(v * v for v in values)) - 1.0) > QUATERNION_TOLERANCE:
        raise ValueError("orientation is not a unit quaternion")
    return float(heading(np.array(values)))


def plan_from_msg(msg: FootstepPlan, frame_id: str) -> list[PlannedStep]:
    """The footholds of a plan in the walk frame ``frame_id``; ``PlanError`` at the first one
    that is not a foothold there (the reach and the step periods: ``footstep_plan.check_plan``;
    a duration of 0 is the walk's own)."""
    if not msg.footsteps:  # a stop, in whatever frame
        return []
    if msg.header.frame_id != frame_id:
        raise PlanError(None, f"frame '{msg.header.frame_id}' is not the walk frame '{frame_id}'")
    steps = []
    for i, f in enumerate(msg.footsteps):
        if f.side not in (Side.LEFT, Side.RIGHT):
            raise PlanError(i, f"side {f.side} is neither LEFT (1) nor RIGHT (2)")
        p = f.pose.position
        try:
            yaw = yaw_of(f.pose.orientation)
        except ValueError as err:
            raise PlanError(i, str(err)) from None
        if not (math.isfinite(p.x) and math.isfinite(p.y)):
            raise PlanError(i, "position not finite")
        steps.append(PlannedStep(Side(f.side), (p.x, p.y, yaw), f.duration or None))
    return steps
