"""The stabilizer's frequent messages as raw CDR bytes: WalkTarget, Imu and WrenchStamped in,
JointState out.

Why raw: see ``lipm_common.cdr``; together the two conversions of the 200 Hz path cost the node
more than the whole-body IK, and a sensor message costs more to convert than to check, which
is what a sensor flooding the node at 1 kHz costs it. The WalkTarget layout is
``walk_target.FIELDS`` (read up to base_orientation; next_footstep is not used); the sensors'
are ``IMU_FIELDS`` and ``WRENCH_FIELDS``; a JointState is its header, then sequence<string>
name and sequence<float64> position, velocity, effort.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np

from lipm_common import cdr

from .walk_target import FIELDS, FLOATS, Target

_PRIMITIVES = {"uint8": "B", "uint32": "I"}


def _layout() -> list[tuple[str, int, str]]:
    """(field, number of values, struct code) of WalkTarget's fields after the header, through
    base_orientation (all of fixed size)."""
    layout = []
    for name, kind in FIELDS[1:]:
        count, code = (1, _PRIMITIVES[kind]) if kind in _PRIMITIVES else (FLOATS[kind], "d")
        layout.append((name, count, code))
        if name == "base_orientation":
            return layout
    raise AssertionError("WalkTarget has no base_orientation")


_LAYOUT = _layout()
_RUNS = cdr.fixed_fields([f"{count}{code}" for _, count, code in _LAYOUT])
_NAMES = [name for name, _, _ in _LAYOUT]
_SUPPORT = sum(count for _, count, _ in _LAYOUT[: _NAMES.index("support")])
_VALUES = sum(count for _, count, _ in _LAYOUT[: _NAMES.index("com")])
"""Where support and the target's numbers start in what ``cdr.read_fixed`` returns."""


IMU_FIELDS: tuple[tuple[str, str], ...] = (
    ("header", "std_msgs/Header"),
    ("orientation", "geometry_msgs/Quaternion"),
    ("orientation_covariance", "double[9]"),
    ("angular_velocity", "geometry_msgs/Vector3"),
    ("angular_velocity_covariance", "double[9]"),
    ("linear_acceleration", "geometry_msgs/Vector3"),
    ("linear_acceleration_covariance", "double[9]"),
)
"""sensor_msgs/Imu's fields in order, as ``Imu.get_fields_and_field_types()``."""
WRENCH_FIELDS: tuple[tuple[str, str], ...] = (
    ("header", "std_msgs/Header"),
    ("wrench", "geometry_msgs/Wrench"),  # force, then torque: two Vector3
)
"""geometry_msgs/WrenchStamped's fields in order."""
_DOUBLES = {**FLOATS, "double[9]": 9, "geometry_msgs/Wrench": 6}


def _doubles(fields: tuple[tuple[str, str], ...]) -> tuple[tuple[cdr.Run, ...], list[slice]]:
    """The runs after the header of a message of float64 fields only, and each field's slice
    of the values read."""
    counts = [_DOUBLES[kind] for _, kind in fields[1:]]
    starts = [sum(counts[:i]) for i in range(len(counts))]
    return cdr.fixed_fields([f"{n}d" for n in counts]), [
        slice(a, a + n) for a, n in zip(starts, counts, strict=True)
    ]


_IMU_RUNS, _IMU_SLICES = _doubles(IMU_FIELDS)
_WRENCH_RUNS, (_WRENCH,) = _doubles(WRENCH_FIELDS)


def _sensor(data: bytes, runs: tuple[cdr.Run, ...]) -> tuple[float, str, list[float]]:
    try:
        (sec, nanosec), frame_id, end = cdr.read_header(data)
        values = cdr.read_fixed(data, end, runs)
    except (struct.error, UnicodeDecodeError):
        raise ValueError(f"a sensor message of {len(data)} bytes is truncated") from None
    return sec + nanosec * 1e-9, frame_id, values  # type: ignore[return-value]


def imu(data: bytes) -> tuple[float, str, list[float], list[float], list[float]]:
    """Stamp [s], frame, orientation (x, y, z, w), angular velocity and linear acceleration of
    a plain little-endian CDR Imu; ``ValueError`` if truncated."""
    stamp, frame_id, values = _sensor(data, _IMU_RUNS)
    orientation, _, rate, _, acceleration, _ = (values[s] for s in _IMU_SLICES)
    return stamp, frame_id, orientation, rate, acceleration


def wrench(data: bytes) -> tuple[float, str, list[float], list[float]]:
    """Stamp [s], frame, force and torque of a plain little-endian CDR WrenchStamped;
    ``ValueError`` if truncated."""
    stamp, frame_id, values = _sensor(data, _WRENCH_RUNS)
    both = values[_WRENCH]
    return stamp, frame_id, both[:3], both[3:]


def walk_target(data: bytes) -> tuple[Target, tuple[int, int], str]:
    """The core's target, the header stamp (sec, nanosec) and frame of a plain little-endian
    CDR WalkTarget (``cdr.is_plain_little_endian``).

    ``ValueError`` as ``Target.of_values`` raises it, or when the bytes are too short."""
    try:
        (sec, nanosec), frame_id, end = cdr.read_header(data)
        values = cdr.read_fixed(data, end, _RUNS)
    except struct.error:
        raise ValueError(f"a WalkTarget of {len(data)} bytes is truncated") from None
    target = Target.of_values(sec + nanosec * 1e-9, int(values[_SUPPORT]), values[_VALUES:])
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
