"""The simulator's raw CDR read and written as rclpy's middleware does: its outgoing messages
deserialise to the messages meant, for header frame ids of every length mod 8 (they move the
alignment of the values), and joint_command bytes serialised by rclpy read back as the message,
names kept or changed from one message to the next."""

from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import PointStamped, PoseStamped, WrenchStamped
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState

from lipm_sim.wire import (
    IMU_DOUBLES,
    POINT_DOUBLES,
    POSE_DOUBLES,
    WRENCH_DOUBLES,
    JointStateReader,
    StampedDoubles,
    clock,
)

pytestmark = pytest.mark.unit

ros_text = st.characters(codec="utf-8", exclude_categories=("Cs",), exclude_characters="\x00")
frame_ids = st.text(ros_text, max_size=9)
any_double = st.floats(allow_nan=True, allow_infinity=True)
stamps = st.tuples(st.integers(0, 2**31 - 1), st.integers(0, 999_999_999))


def _doubles(msg: object) -> list[float]:
    """The float64 values after the header of a message of those only, in order."""
    if isinstance(msg, Imu):
        o, w, a = msg.orientation, msg.angular_velocity, msg.linear_acceleration
        return [o.x, o.y, o.z, o.w, *msg.orientation_covariance, w.x, w.y, w.z,
                *msg.angular_velocity_covariance, a.x, a.y, a.z,
                *msg.linear_acceleration_covariance]
    if isinstance(msg, WrenchStamped):
        f, t = msg.wrench.force, msg.wrench.torque
        return [f.x, f.y, f.z, t.x, t.y, t.z]
    if isinstance(msg, PoseStamped):
        p, o = msg.pose.position, msg.pose.orientation
        return [p.x, p.y, p.z, o.x, o.y, o.z, o.w]
    assert isinstance(msg, PointStamped)
    return [msg.point.x, msg.point.y, msg.point.z]


@settings(max_examples=80, deadline=None)
@given(frame_ids, stamps, st.lists(any_double, min_size=IMU_DOUBLES, max_size=IMU_DOUBLES))
def test_stamped_doubles_read_back_as_their_messages(frame, stamp, x) -> None:
    for kind, count in ((Imu, IMU_DOUBLES), (WrenchStamped, WRENCH_DOUBLES),
                        (PoseStamped, POSE_DOUBLES), (PointStamped, POINT_DOUBLES)):
        values = np.array(x[:count])
        back = deserialize_message(StampedDoubles(frame, count).write(stamp, values), kind)
        assert (back.header.stamp.sec, back.header.stamp.nanosec) == stamp
        assert back.header.frame_id == frame
        np.testing.assert_array_equal(np.array(_doubles(back)), values)


@given(stamps)
def test_clock_reads_back(stamp) -> None:
    back = deserialize_message(clock(stamp), Clock)
    assert (back.clock.sec, back.clock.nanosec) == stamp


def test_stamped_doubles_refuse_a_wrong_number_of_values() -> None:
    with pytest.raises(ValueError, match="3 values"):
        StampedDoubles("odom", 3).write((0, 0), np.zeros(4))


finite = st.floats(-1e6, 1e6, allow_nan=False)


@st.composite
def joint_states(draw: st.DrawFn) -> JointState:
    names = draw(st.lists(st.text(ros_text, max_size=12), max_size=5))
    n = len(names)
    msg = JointState(name=names, position=draw(st.lists(finite, min_size=n, max_size=n)))
    msg.header.frame_id = draw(frame_ids)
    for field in ("velocity", "effort"):  # empty, or one per name (or not: the node refuses)
        setattr(msg, field, draw(st.lists(finite, max_size=n + 1)))
    return msg


@settings(max_examples=100, deadline=None)
@given(st.lists(joint_states(), min_size=1, max_size=4))
def test_joint_states_read_as_rclpy_writes_them(messages: list[JointState]) -> None:
    """One reader, a stream of messages whose names change or stay (the reader keeps the last
    ones' bytes)."""
    reader = JointStateReader()
    for msg in messages * 2:
        names, position, velocity, effort = reader.read(serialize_message(msg))
        assert list(names) == list(msg.name)
        for got, want in zip((position, velocity, effort),
                             (msg.position, msg.velocity, msg.effort), strict=True):
            np.testing.assert_array_equal(got, np.array(want, dtype=float))


def test_truncated_joint_states_are_value_errors() -> None:
    msg = JointState(name=["leg_left_1_joint", "torso_1_joint"], position=[0.1, 0.2],
                     velocity=[0.0, 1.0], effort=[3.0, 4.0])
    data = serialize_message(msg)
    JointStateReader().read(data)  # valid as it is
    for cut in (0, 3, 10, 20, 40, 60, len(data) - 1):
        with pytest.raises(ValueError):
            JointStateReader().read(data[:cut])
    reader = JointStateReader()
    reader.read(data)
    with pytest.raises(ValueError):  # the names as the last message's, then the values cut
        reader.read(data[:-8])
