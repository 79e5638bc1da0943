"""Conversions between the pattern core's samples and lipm_msgs (the only ROS types here).

Pattern time t (seconds since the generator started) becomes a stamp as
``origin_ns + round(t * 1e9)``: integer nanoseconds, so 200 Hz samples are exactly 5 ms apart.
"""

from __future__ import annotations

from collections.abc import Sequence

from builtin_interfaces.msg import Time as TimeMsg
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from lipm_msgs.msg import Footstep as FootstepMsg
from lipm_msgs.msg import WalkTarget
from std_msgs.msg import Header

from lipm_walk_gen.pattern import FootPose, Footstep, PatternSample


def time_msg(nanoseconds: int) -> TimeMsg:
    return TimeMsg(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def pattern_stamp(origin_ns: int, t: float) -> TimeMsg:
    """The stamp of pattern time ``t``."""
    return time_msg(origin_ns + round(t * 1e9))


def point(v: Sequence[float]) -> Point:
    return Point(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def vector(v: Sequence[float]) -> Vector3:
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def quaternion(q: Sequence[float]) -> Quaternion:
    """A (x, y, z, w) quaternion."""
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def pose(foot: FootPose) -> Pose:
    return Pose(position=point(foot.position), orientation=quaternion(foot.quaternion))


def footstep_msg(f: Footstep, origin_ns: int) -> FootstepMsg:
    return FootstepMsg(
        index=f.index,
        side=f.side,
        pose=pose(f.pose),
        touchdown=pattern_stamp(origin_ns, f.touchdown),
    )


def walk_target_msg(header: Header, s: PatternSample, origin_ns: int) -> WalkTarget:
    """One sample as a WalkTarget; ``header`` carries its stamp and frame."""
    return WalkTarget(
        header=header,
        step_index=s.step_index,
        support=s.support,
        phase=float(s.phase),
        com=point(s.com),
        com_velocity=vector(s.com_velocity),
        com_acceleration=vector(s.com_acceleration),
        zmp=point(s.zmp),
        left_foot=pose(s.left_foot),
        right_foot=pose(s.right_foot),
        base_orientation=quaternion(s.base_orientation),
        next_footstep=footstep_msg(s.next_footstep, origin_ns),
    )
