"""Plain CDR, read and written directly, for messages on a latency budget.

ROS 2 middlewares (rmw_fastrtps, rmw_cyclonedds) put a message on the wire as XCDR1 ("plain
CDR"): a 4-byte encapsulation header (0x00 0x01 = little-endian), then every field in
declaration order, each aligned to its own size (up to 8) counted from the end of that header;
a string is a uint32 length (with its terminating NUL), its bytes and the NUL; a sequence a
uint32 count and its elements. Padding bytes are unspecified (readers skip them).

rclpy's conversion between such bytes and Python message objects builds and type-checks every
nested message field by field, which costs more than a whole-body IK solve; a node on a latency
budget takes and publishes raw bytes instead (``rclpy`` subscriptions with ``raw=True``,
``publish`` of ``bytes``) with these helpers. They know no message: the layouts are the
caller's (``fixed_fields`` turns one into struct formats). Anything they do not recognise
(big-endian, XCDR2) is left to rclpy: ``is_plain_little_endian`` tells which.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass

ENCAPSULATION = b"\x00\x01\x00\x00"  # CDR_LE, no options
_ORIGIN = len(ENCAPSULATION)  # alignment is counted from here
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")  # builtin_interfaces/Time: int32 sec, uint32 nanosec



def is_plain_little_endian(data: bytes) -> bool:
    """Whether ``data`` is plain little-endian CDR (the layout these helpers read)."""
    return data[:2] == ENCAPSULATION[:2]


def align(offset: int, size: int) -> int:
    """``offset`` (into the serialised bytes) moved up to the next multiple of ``size`` from
    the end of the encapsulation header."""
    return offset + (-(offset - _ORIGIN) % size)


def pad(out: bytearray, size: int) -> None:
    """Zero padding, so that the next field written into ``out`` (a message that starts with
    the encapsulation header) is aligned to ``size``."""
    out += bytes(align(len(out), size) - len(out))


def header_stamp(data: bytes) -> tuple[int, int]:
    """(sec, nanosec) of the std_msgs/Header that starts a message."""
    return _STAMP.unpack_from(data, _ORIGIN)


def read_header(data: bytes) -> tuple[tuple[int, int], str, int]:
    """The std_msgs/Header that starts a message: its stamp (sec, nanosec), its ``frame_id``
    (uint32 length, bytes, NUL) and the offset just past it. ``struct.error`` if the bytes
    end first."""
    end = _ORIGIN + 12 + _U32.unpack_from(data, _ORIGIN + 8)[0]
    return header_stamp(data), data[_ORIGIN + 12 : end - 1].decode(), end


def stamp(time: tuple[int, int]) -> bytes:
    """A builtin_interfaces/Time of ``time`` (sec, nanosec) (4-aligned, as a Header's first
    field)."""
    return _STAMP.pack(*time)


def header(time: tuple[int, int], frame_id: str) -> bytes:
    """A std_msgs/Header of stamp ``time`` (sec, nanosec), as the first field of a message."""
    encoded = frame_id.encode() + b"\x00"
    return stamp(time) + _U32.pack(len(encoded)) + encoded


def string_sequence(strings: Sequence[str]) -> bytes:
    """A sequence<string> starting at a 4-aligned offset, without the padding after the last
    string (the next field aligns itself)."""
    out = bytearray(_U32.pack(len(strings)))
    for text in strings:
        out += bytes(-len(out) % 4)
        encoded = text.encode() + b"\x00"
        out += _U32.pack(len(encoded)) + encoded
    return bytes(out)


def start_float64_sequence(out: bytearray, count: int) -> None:
    """Append what precedes the values of a sequence<float64> of ``count`` (the count, then
    padding to 8) to a message being written in ``out`` (which starts with the encapsulation
    header)."""
    pad(out, 4)
    out += _U32.pack(count)
    pad(out, 8)


@dataclass(frozen=True)
class Run:
    """Consecutive fixed-size fields with no padding between them: read at an offset aligned to
    ``alignment`` (from the encapsulation header's end) with ``layout``."""

    alignment: int
    layout: struct.Struct


def fixed_fields(codes: Sequence[str]) -> tuple[Run, ...]:
    """The runs of consecutive fixed-size fields given by struct codes ("I", "B", "3d", ...).

    Each field is aligned to the size of its element; a field joins the run before it when
    that run's alignment and length already leave it aligned, else it starts a new run.
    """
    runs: list[tuple[int, str, int]] = []  # alignment, format, length
    for code in codes:
        size = struct.calcsize(code[-1])
        length = struct.calcsize(code)
        if runs and runs[-1][0] >= size and runs[-1][2] % size == 0:
            alignment, fmt, run_length = runs[-1]
            runs[-1] = (alignment, fmt + code, run_length + length)
        else:
            runs.append((size, code, length))
    return tuple(Run(alignment, struct.Struct("<" + fmt)) for alignment, fmt, _ in runs)


def read_fixed(data: bytes, offset: int, runs: Sequence[Run]) -> list[float | int]:
    """The values of ``runs`` read from ``offset`` on (``struct.error`` if the bytes end)."""
    values: list[float | int] = []
    for run in runs:
        offset = align(offset, run.alignment)
        values += run.layout.unpack_from(data, offset)
        offset += run.layout.size
    return values
