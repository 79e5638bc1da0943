"""The stabilizer's raw CDR paths read and write what rclpy's middleware does.

WalkTargets serialised by rclpy decode, in the stabilizer, to the very target rclpy's own
conversion gives; its JointStates deserialise to the message meant. Header frame ids of every
length mod 8 move the alignment of everything after them."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from geometry_msgs.msg import Wrench, WrenchStamped
from hypothesis import given, settings
from hypothesis import strategies as st
from lipm_msgs.msg import WalkTarget
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Header

from lipm_common import cdr
from lipm_stabilizer.stabilizer_node import take_imu, take_walk_target, take_wrench, target_from_msg
from lipm_stabilizer.walk_target import Target
from lipm_stabilizer.wire import IMU_FIELDS, WRENCH_FIELDS, JointStateWriter, walk_target

pytestmark = pytest.mark.unit

_FIELDS = ("com", "com_velocity", "com_acceleration", "zmp", "base_orientation")
finite = st.floats(-10.0, 10.0, allow_nan=False)
# what a ROS string can hold: UTF-8 without NUL (a C string on the way through rclpy)
ros_text = st.characters(codec="utf-8", exclude_categories=("Cs",), exclude_characters="\x00")
frame_ids = st.text(ros_text, max_size=9)


def _unit(values: list[float]) -> list[float]:
    q = np.array(values) + np.array([0.0, 0.0, 0.0, 2.0])  # away from zero
    return (q / np.linalg.norm(q)).tolist()


@st.composite
def walk_targets(draw: st.DrawFn) -> WalkTarget:
    msg = WalkTarget()
    msg.header.stamp.sec = draw(st.integers(0, 2**31 - 1))
    msg.header.stamp.nanosec = draw(st.integers(0, 999_999_999))
    msg.header.frame_id = draw(frame_ids)
    msg.step_index = draw(st.integers(0, 2**32 - 1))
    msg.support = draw(st.sampled_from((0, 1, 2)))
    msg.phase = draw(finite)
    for name in ("com", "com_velocity", "com_acceleration", "zmp"):
        v = getattr(msg, name)
        v.x, v.y, v.z = draw(st.lists(finite, min_size=3, max_size=3))
    msg.com.z = msg.zmp.z + 0.06 + abs(msg.com.z)  # a valid target: CoM above the ZMP
    for pose in (msg.left_foot, msg.right_foot):
        p, o = pose.position, pose.orientation
        p.x, p.y, p.z = draw(st.lists(finite, min_size=3, max_size=3))
        o.x, o.y, o.z, o.w = _unit(draw(st.lists(finite, min_size=4, max_size=4)))
    b = msg.base_orientation
    b.x, b.y, b.z, b.w = _unit(draw(st.lists(finite, min_size=4, max_size=4)))
    msg.next_footstep.index = draw(st.integers(0, 2**32 - 1))
    msg.next_footstep.pose.position.x = draw(finite)
    return msg


def _assert_same_target(a: Target, b: Target) -> None:
    assert (a.stamp, a.support) == (b.stamp, b.support)
    for name in _FIELDS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for side in ("left_foot", "right_foot"):
        for x, y in zip(getattr(a, side), getattr(b, side), strict=True):
            np.testing.assert_array_equal(x, y, err_msg=side)


@settings(max_examples=150, deadline=None)
@given(walk_targets())
def test_walk_target_bytes_decode_to_rclpys_target(msg: WalkTarget) -> None:
    data = serialize_message(msg)
    assert cdr.is_plain_little_endian(data)
    expected = target_from_msg(msg)
    target, stamp, frame_id = walk_target(data)
    _assert_same_target(target, expected)
    taken, taken_stamp, taken_frame = take_walk_target(data)
    _assert_same_target(taken, expected)
    assert (taken_stamp, taken_frame) == (stamp, frame_id)
    assert stamp == (msg.header.stamp.sec, msg.header.stamp.nanosec)
    assert frame_id == msg.header.frame_id


def _big_endian(msg: WalkTarget) -> bytes:
    """``msg`` as big-endian plain CDR (CDR_BE), written field by field."""
    out = bytearray(b"\x00\x00\x00\x00")

    def put(fmt: str, *values: float) -> None:
        size = struct.calcsize(">" + fmt.lstrip("0123456789")[0])
        out.extend(bytes(-(len(out) - 4) % size))
        out.extend(struct.pack(">" + fmt, *values))

    frame = msg.header.frame_id.encode() + b"\x00"
    put("iI", msg.header.stamp.sec, msg.header.stamp.nanosec)
    put("I", len(frame))
    out.extend(frame)
    put("I", msg.step_index)
    put("B", msg.support)
    p = lambda v: (v.x, v.y, v.z)  # noqa: E731
    q = lambda v: (v.x, v.y, v.z, v.w)  # noqa: E731
    doubles = [msg.phase, *p(msg.com), *p(msg.com_velocity), *p(msg.com_acceleration),
               *p(msg.zmp)]
    for pose in (msg.left_foot, msg.right_foot):
        doubles += [*p(pose.position), *q(pose.orientation)]
    doubles += q(msg.base_orientation)
    put("31d", *doubles)
    step = msg.next_footstep
    put("I", step.index)
    put("B", step.side)
    put("7d", *p(step.pose.position), *q(step.pose.orientation))
    put("iI", step.touchdown.sec, step.touchdown.nanosec)
    return bytes(out)


@settings(max_examples=30, deadline=None)
@given(walk_targets())
def test_other_encodings_go_through_rclpy(msg: WalkTarget) -> None:
    data = _big_endian(msg)
    assert not cdr.is_plain_little_endian(data)
    target, stamp, frame_id = take_walk_target(data)
    _assert_same_target(target, target_from_msg(msg))
    assert (stamp, frame_id) == ((msg.header.stamp.sec, msg.header.stamp.nanosec),
                                 msg.header.frame_id)


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.text(ros_text, max_size=12), max_size=6),
    st.lists(frame_ids, min_size=1, max_size=3),
    st.data(),
)
def test_joint_state_bytes_read_back_as_the_message(
    names: list[str], frames: list[str], data: st.DataObject
) -> None:
    """One writer, messages of one to three frame ids in turn (the writer keeps the fixed
    pieces of the last frame id): each reads back as the message intended."""
    writer = JointStateWriter(names)
    values = st.lists(finite, min_size=len(names), max_size=len(names))
    for frame_id in frames:
        stamp = (data.draw(st.integers(0, 2**31 - 1)), data.draw(st.integers(0, 999_999_999)))
        q, v, tau = (np.array(data.draw(values), dtype=float) for _ in range(3))
        back = deserialize_message(writer.write(stamp, frame_id, q, v, tau), JointState)
        assert (back.header.stamp.sec, back.header.stamp.nanosec) == stamp
        assert back.header.frame_id == frame_id
        assert back.name == names
        for got, want in zip((back.position, back.velocity, back.effort), (q, v, tau),
                             strict=True):
            np.testing.assert_array_equal(np.array(got), want)


def test_joint_state_writer_refuses_a_wrong_number_of_values() -> None:
    writer = JointStateWriter(["a", "b"])
    with pytest.raises(ValueError, match="2 values"):
        writer.write((0, 0), "odom", np.zeros(2), np.zeros(3), np.zeros(2))


def test_truncated_or_invalid_walk_targets_are_value_errors() -> None:
    msg = WalkTarget()
    msg.header.frame_id = "odom"
    msg.com.z = 0.8
    for pose in (msg.left_foot, msg.right_foot):
        pose.orientation.w = 1.0
    msg.base_orientation.w = 1.0
    data = serialize_message(msg)
    walk_target(data)  # valid as it is
    for cut in (0, 3, 10, 30, 100, 260):
        with pytest.raises(ValueError):
            take_walk_target(data[:cut])
    msg.com.y = float("nan")
    with pytest.raises(ValueError, match="com"):
        take_walk_target(serialize_message(msg))


def test_the_sensor_tables_are_the_messages() -> None:
    assert list(IMU_FIELDS) == list(Imu.get_fields_and_field_types().items())
    assert list(WRENCH_FIELDS) == list(WrenchStamped.get_fields_and_field_types().items())
    assert list(Wrench.get_fields_and_field_types().values()) == ["geometry_msgs/Vector3"] * 2


any_double = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=60, deadline=None)
@given(
    frame_ids,
    st.integers(0, 2**31 - 1),
    st.integers(0, 999_999_999),
    st.lists(any_double, min_size=37, max_size=37),
)
def test_raw_sensor_messages_read_as_rclpy_writes_them(frame, sec, nanosec, x) -> None:
    """Every double, NaN and infinities too, lands where the message has it."""
    header = Header(frame_id=frame)
    header.stamp.sec, header.stamp.nanosec = sec, nanosec
    msg = Imu(header=header)
    o, w, a = msg.orientation, msg.angular_velocity, msg.linear_acceleration
    o.x, o.y, o.z, o.w = x[0:4]
    msg.orientation_covariance = x[4:13]
    w.x, w.y, w.z = x[13:16]
    msg.angular_velocity_covariance = x[16:25]
    a.x, a.y, a.z = x[25:28]
    msg.linear_acceleration_covariance = x[28:37]
    stamp, frame_id, orientation, rate, acceleration = take_imu(serialize_message(msg))
    assert stamp == sec + nanosec * 1e-9 and frame_id == frame
    np.testing.assert_array_equal(np.array([*orientation, *rate, *acceleration]),
                                  np.array([*x[0:4], *x[13:16], *x[25:28]]))
    ws = WrenchStamped(header=header)
    f, t = ws.wrench.force, ws.wrench.torque
    f.x, f.y, f.z, t.x, t.y, t.z = x[:6]
    stamp, frame_id, force, torque = take_wrench(serialize_message(ws))
    assert stamp == sec + nanosec * 1e-9 and frame_id == frame
    np.testing.assert_array_equal(np.array([*force, *torque]), np.array(x[:6]))


def test_truncated_sensor_messages_are_refused() -> None:
    for data in (serialize_message(Imu()), serialize_message(WrenchStamped())):
        for cut in (3, 10, len(data) - 1):
            reader = take_imu if len(data) > 200 else take_wrench
            with pytest.raises(ValueError):
                reader(data[:cut])
