"""The simulator's messages as raw CDR bytes: every topic it publishes, and joint_command in.

Why raw: see ``lipm_common.cdr``. The simulator publishes eight messages per period (200 Hz);
built as rclpy messages (nested objects, type-checked field by field) and converted by rclpy,
they cost the node more than the physics. Each outgoing message here has a fixed layout for
its topic: a std_msgs/Header of one frame_id followed by float64 fields only (Imu,
WrenchStamped, PoseStamped, PointStamped: ``StampedDoubles``), a bare builtin_interfaces/Time
(rosgraph_msgs/Clock: ``clock``), or a JointState of fixed names (lipm_stabilizer's
``JointStateWriter``). A joint_command (sensor_msgs/JointState) is read by ``JointStateReader``.
"""

from __future__ import annotations

import struct

import numpy as np

from lipm_common import cdr

IMU_DOUBLES = 37  # orientation 4, covariance 9, angular velocity 3, covariance 9, acceleration 3, 9
WRENCH_DOUBLES = 6  # force, torque
POSE_DOUBLES = 7  # position, orientation (x, y, z, w)
POINT_DOUBLES = 3
_U32 = struct.Struct("<I")


def clock(stamp: tuple[int, int]) -> bytes:
    """A rosgraph_msgs/Clock of ``stamp`` (sec, nanosec)."""
    return cdr.ENCAPSULATION + cdr.stamp(stamp)


class StampedDoubles:
    """Messages of a std_msgs/Header with a fixed ``frame_id``, then ``count`` float64 values
    (every field after the header), as plain little-endian CDR."""

    def __init__(self, frame_id: str, count: int) -> None:
        out = bytearray(cdr.ENCAPSULATION)
        out += cdr.header((0, 0), frame_id)
        cdr.pad(out, 8)
        self._frame = bytes(out[len(cdr.ENCAPSULATION) + len(cdr.stamp((0, 0))):])
        self.count = count

    def write(self, stamp: tuple[int, int], values: np.ndarray) -> bytes:
        """The message of header ``stamp`` (sec, nanosec) and these ``count`` values."""
        if values.size != self.count:
            raise ValueError(f"this message holds {self.count} values, not {values.size}")
        return b"".join((cdr.ENCAPSULATION, cdr.stamp(stamp), self._frame,
                         values.astype("<f8", copy=False).tobytes()))


class JointStateReader:
    """Names and values of plain little-endian CDR JointStates (``cdr.is_plain_little_endian``).

    The names are decoded when their bytes differ from the last message's: a command stream
    names the same joints in every message.
    """

    def __init__(self) -> None:
        self._names_bytes = b""
        self._names: tuple[str, ...] = ()

    def read(self, data: bytes) -> tuple[tuple[str, ...], np.ndarray, np.ndarray, np.ndarray]:
        """(name, position, velocity, effort); ``ValueError`` if the bytes end first or a name
        is not UTF-8."""
        try:
            _, _, offset = cdr.read_header(data)
            offset = cdr.align(offset, 4)
            if self._names_bytes and data.startswith(self._names_bytes, offset):
                offset += len(self._names_bytes)
            else:
                offset = self._read_names(data, offset)
            fields = []
            for _ in range(3):
                offset = cdr.align(offset, 4)
                (count,) = _U32.unpack_from(data, offset)
                offset += 4
                if count:
                    offset = cdr.align(offset, 8)
                end = offset + 8 * count
                if end > len(data):
                    raise struct.error("truncated")
                fields.append(np.frombuffer(data, "<f8", count, offset).astype(float))
                offset = end
        except (struct.error, UnicodeDecodeError):
            raise ValueError(
                f"a JointState of {len(data)} bytes is truncated or not UTF-8") from None
        return self._names, fields[0], fields[1], fields[2]

    def _read_names(self, data: bytes, start: int) -> int:
        (count,) = _U32.unpack_from(data, start)
        offset, names = start + 4, []
        for _ in range(count):
            offset = cdr.align(offset, 4)
            (size,) = _U32.unpack_from(data, offset)
            offset += 4
            if offset + size > len(data):
                raise struct.error("truncated")
            names.append(data[offset : offset + max(size - 1, 0)].decode())  # without the NUL
            offset += size
        self._names, self._names_bytes = tuple(names), bytes(data[start:offset])
        return offset
