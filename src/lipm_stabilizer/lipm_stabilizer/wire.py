"""The stabilizer's 200 Hz messages as raw CDR bytes: WalkTarget in, JointState out.

Why raw: see ``lipm_common.cdr``; together the two conversions cost the node more than the
whole-body IK. Layouts (lipm_msgs/WalkTarget, sensor_msgs/JointState) after the std_msgs/Header:

- WalkTarget: ``lipm_common.cdr.WALK_TARGET_*`` (next_footstep is not read).
- JointState: sequence<string> name, then sequence<float64> position, velocity, effort.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np

from lipm_common import cdr

from .stabilizer import Target


def walk_target(data: bytes) -> tuple[Target, tuple[int, int], str]:
    """The core's target, the header stamp (sec, nanosec) and frame of a plain little-endian
    CDR WalkTarget (``cdr.is_plain_little_endian``).

    ``ValueError`` as ``Target`` raises it, or when the bytes are too short."""
    try:
        (sec, nanosec), frame_id, end = cdr.read_header(data)
        offset = cdr.align(end, 4)
        _, support = cdr.WALK_TARGET_INDEX.unpack_from(data, offset)
        values = cdr.WALK_TARGET_VALUES.unpack_from(
            data, cdr.align(offset + cdr.WALK_TARGET_INDEX.size, 8)
        )
    except struct.error:
        raise ValueError(f"a WalkTarget of {len(data)} bytes is truncated") from None
    target = Target.of_values(sec + nanosec * 1e-9, support, values[1:])  # after the phase
    return target, (sec, nanosec), frame_id


class JointStateWriter:
    """JointStates of fixed joint names, written as plain little-endian CDR.

    Everything but the stamp and the values is fixed for a frame_id: written once, and each
    message is joined from those pieces (a third of writing it field by field).
    """

    def __init__(self, names: Sequence[str]) -> None:
        self._names = cdr.string_sequence(names)
        self._count = len(names)
        self._frame_id: str | None = None
        self._head = self._gap = b""

    def _lay_out(self, frame_id: str) -> None:
        """The fixed pieces for ``frame_id``: from the header's frame to the first position
        (frame, names, the positions' count), and between two sequences' values (their count:
        every sequence ends 8-aligned, 8 bytes a value)."""
        out = bytearray(cdr.ENCAPSULATION)
        out += cdr.header((0, 0), frame_id)
        cdr.pad(out, 4)
        out += self._names
        cdr.start_float64_sequence(out, self._count)
        gap = bytearray(cdr.ENCAPSULATION)
        cdr.start_float64_sequence(gap, self._count)
        stamp_end = len(cdr.ENCAPSULATION) + len(cdr.stamp((0, 0)))
        self._head, self._gap = bytes(out[stamp_end:]), bytes(gap[len(cdr.ENCAPSULATION):])
        self._frame_id = frame_id

    def write(
        self,
        stamp: tuple[int, int],
        frame_id: str,
        position: np.ndarray,
        velocity: np.ndarray,
        effort: np.ndarray,
    ) -> bytes:
        """The message of header ``stamp`` (sec, nanosec) and ``frame_id``; one value per
        joint name in each array (``ValueError`` otherwise)."""
        n = self._count
        if position.size != n or velocity.size != n or effort.size != n:
            raise ValueError(f"a JointState of {n} joints needs {n} values per field")
        if frame_id != self._frame_id:
            self._lay_out(frame_id)
        gap = self._gap
        return b"".join((
            cdr.ENCAPSULATION, cdr.stamp(stamp), self._head,
            position.astype("<f8", copy=False).tobytes(), gap,
            velocity.astype("<f8", copy=False).tobytes(), gap,
            effort.astype("<f8", copy=False).tobytes(),
        ))
