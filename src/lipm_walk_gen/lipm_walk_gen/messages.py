"""Conversions between the pattern core's samples and lipm_msgs (the only ROS types here).

Pattern time t (seconds since the generator started) becomes a stamp as
``origin_ns + round(t * 1e9)``: integer nanoseconds, so 200 Hz samples are exactly 5 ms apart.

The 200 Hz path writes each WalkTarget as raw CDR bytes (``walk_target_cdr``, published as
they are): rclpy's serialisation of the nested message, even filled in place, costs about twice
as much as the whole publication of the bytes (see ``lipm_common.cdr``).
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

from builtin_interfaces.msg import Time as TimeMsg
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from lipm_msgs.msg import Footstep as FootstepMsg
from lipm_msgs.msg import WalkTarget
from std_msgs.msg import Header

from lipm_common import cdr
from lipm_walk_gen.pattern import FootPose, Footstep, PatternSample

# WalkTarget after its header: uint32 step_index, uint8 support | float64 phase, com,
# com_velocity, com_acceleration, zmp, left_foot, right_foot, base_orientation |
# next_footstep: uint32 index, uint8 side | float64 pose (7) | builtin_interfaces/Time
_INDEX_BYTE = struct.Struct("<IB")
_TARGET_VALUES = struct.Struct("<31d")
_FOOTSTEP_VALUES = struct.Struct("<7diI")


def time_msg(nanoseconds: int) -> TimeMsg:
    return TimeMsg(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def pattern_stamp(origin_ns: int, t: float) -> TimeMsg:
    """The stamp of pattern time ``t``."""
    return time_msg(origin_ns + round(t * 1e9))


def _set_xyz(msg: Point | Vector3, v: Sequence[float]) -> None:
    msg.x, msg.y, msg.z = float(v[0]), float(v[1]), float(v[2])


def _set_xyzw(msg: Quaternion, q: Sequence[float]) -> None:
    """A (x, y, z, w) quaternion."""
    msg.x, msg.y, msg.z, msg.w = float(q[0]), float(q[1]), float(q[2]), float(q[3])


def _set_pose(msg: Pose, foot: FootPose) -> None:
    _set_xyz(msg.position, foot.position)
    _set_xyzw(msg.orientation, foot.quaternion)


def point(v: Sequence[float]) -> Point:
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


def walk_target_msg(header: Header, s: PatternSample, origin_ns: int) -> WalkTarget:
    """One sample as a WalkTarget; ``header``: stamp and frame."""
    msg = WalkTarget(header=header)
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


def _pose_values(foot: FootPose) -> list[float]:
    return [*foot.position.tolist(), *foot.quaternion.tolist()]


def walk_target_cdr(header: Header, s: PatternSample, origin_ns: int) -> bytes:
    """``walk_target_msg`` as plain little-endian CDR, the bytes rclpy would publish."""
    out = bytearray(cdr.ENCAPSULATION)
    out += cdr.header((header.stamp.sec, header.stamp.nanosec), header.frame_id)
    cdr.pad(out, 4)
    out += _INDEX_BYTE.pack(s.step_index, s.support)
    cdr.pad(out, 8)
    out += _TARGET_VALUES.pack(
        s.phase,
        *s.com.tolist(),
        *s.com_velocity.tolist(),
        *s.com_acceleration.tolist(),
        *s.zmp.tolist(),
        *_pose_values(s.left_foot),
        *_pose_values(s.right_foot),
        *s.base_orientation.tolist(),
    )
    step = s.next_footstep
    out += _INDEX_BYTE.pack(step.index, step.side)
    cdr.pad(out, 8)
    touchdown = pattern_stamp(origin_ns, step.touchdown)
    out += _FOOTSTEP_VALUES.pack(*_pose_values(step.pose), touchdown.sec, touchdown.nanosec)
    return bytes(out)
