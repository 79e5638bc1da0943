"""One walk-target sample as the stabilizer takes it: lipm_msgs/WalkTarget without ROS types.

``FIELDS`` is the message's layout, written once: its fields in order with their ROS types (a
unit test compares it with the generated message). From it come the places of ``Target``'s
fields (written out in the class, checked against ``FIELDS`` by a test) in the flat list of
numbers that ``Target.of_values`` validates, and the raw-CDR reader's layout (``wire``).
``Target.of_values`` is the one way a target is made: from raw bytes, from a message, or from a
walk-generator sample.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from lipm_common.sides import Support

from .vec3 import finite

FIELDS: tuple[tuple[str, str], ...] = (
    ("header", "std_msgs/Header"),
    ("step_index", "uint32"),
    ("support", "uint8"),
    ("phase", "double"),
    ("com", "geometry_msgs/Point"),
    ("com_velocity", "geometry_msgs/Vector3"),
    ("com_acceleration", "geometry_msgs/Vector3"),
    ("zmp", "geometry_msgs/Point"),
    ("left_foot", "geometry_msgs/Pose"),
    ("right_foot", "geometry_msgs/Pose"),
    ("base_orientation", "geometry_msgs/Quaternion"),
    ("next_footstep", "lipm_msgs/Footstep"),
)
"""lipm_msgs/WalkTarget's fields in order, as ``WalkTarget.get_fields_and_field_types()``."""

FLOATS = {
    "double": 1,
    "geometry_msgs/Point": 3,
    "geometry_msgs/Vector3": 3,
    "geometry_msgs/Quaternion": 4,
    "geometry_msgs/Pose": 7,  # position, then orientation x, y, z, w
}
"""How many float64 a field of each of these types holds, in order."""

_NAMES = [name for name, _ in FIELDS]
VECTOR_FIELDS = tuple(_NAMES[_NAMES.index("com") : _NAMES.index("base_orientation") + 1])
"""The fields a ``Target`` holds beside stamp and support, in message order."""


def _spans() -> dict[str, slice]:
    spans, start = {}, 0
    for name, kind in FIELDS:
        if name in VECTOR_FIELDS:
            spans[name] = slice(start, start + FLOATS[kind])
            start += FLOATS[kind]
    return spans


SPANS = _spans()
"""Each vector field's place in ``Target.of_values``' numbers."""
SIZE = max(s.stop for s in SPANS.values())
_KINDS = dict(FIELDS)
_QUATERNIONS = tuple(
    (name, slice(s.stop - 4, s.stop)) for name, s in SPANS.items()
    if _KINDS[name] in ("geometry_msgs/Quaternion", "geometry_msgs/Pose")
)
_COM_Z, _ZMP_Z = SPANS["com"].start + 2, SPANS["zmp"].start + 2


def unit_quaternion(values: Sequence[float], name: str) -> list[float]:
    """``values`` (x, y, z, w) normalised; ``ValueError`` if their norm is not 1 within 0.1."""
    x, y, z, w = values
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if abs(norm - 1.0) > 0.1:
        raise ValueError(f"{name} must be a unit quaternion x, y, z, w (norm {norm:.3g})")
    return [x / norm, y / norm, z / norm, w / norm]


def _message_values(kind: str, field: Any) -> list[float]:
    """The numbers of one message field of ``kind`` (geometry_msgs, read by attribute)."""
    if kind == "geometry_msgs/Pose":
        return [*_message_values("geometry_msgs/Point", field.position),
                *_message_values("geometry_msgs/Quaternion", field.orientation)]
    if kind == "geometry_msgs/Quaternion":
        return [field.x, field.y, field.z, field.w]
    return [field.x, field.y, field.z]


def _sample_values(field: Any) -> list[float]:
    """The numbers of one ``PatternSample`` field: an array, or a FootPose (position, then
    quaternion x, y, z, w)."""
    if hasattr(field, "position"):
        return [*field.position, *field.quaternion]
    return [*field]


_SUPPORTS = {int(s): s for s in Support}
_COM, _COM_VELOCITY, _COM_ACCELERATION, _ZMP = (
    SPANS[n] for n in ("com", "com_velocity", "com_acceleration", "zmp"))
(_LEFT, _LEFT_Q), (_RIGHT, _RIGHT_Q) = (
    (slice(SPANS[n].start, SPANS[n].start + 3), slice(SPANS[n].start + 3, SPANS[n].stop))
    for n in ("left_foot", "right_foot"))
_BASE = SPANS["base_orientation"]


class Target(NamedTuple):
    """One walk-target sample, validated; made by ``of_values`` (``of_message``,
    ``of_sample``)."""

    stamp: float
    support: Support
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    zmp: np.ndarray
    left_foot: tuple[np.ndarray, np.ndarray]  # position, quaternion x, y, z, w
    right_foot: tuple[np.ndarray, np.ndarray]
    base_orientation: np.ndarray  # quaternion x, y, z, w

    @classmethod
    def of_values(cls, stamp: float, support: int, values: Sequence[float]) -> Target:
        """The target of the ``SIZE`` numbers of its vector fields in message order (``SPANS``).

        Every number must be finite, every quaternion of unit norm (within 0.1: it is then
        normalised) and the CoM at least 5 cm above the ZMP; ``ValueError`` says which is not.
        """
        if not math.isfinite(stamp):
            raise ValueError(f"stamp must be finite (got {stamp})")
        try:
            phase = _SUPPORTS[support]
        except (KeyError, TypeError):
            raise ValueError(f"support must be 0, 1 or 2 (got {support!r})") from None
        x = list(values)
        if len(x) != SIZE:
            raise ValueError(f"a target has {SIZE} numbers (got {len(x)})")
        if not finite(x):
            bad = next(n for n, s in SPANS.items() if not finite(x[s]))
            raise ValueError(f"{bad} must be finite (got {x[SPANS[bad]]!r})")
        for name, span in _QUATERNIONS:
            x[span] = unit_quaternion(x[span], name)
        if x[_COM_Z] - x[_ZMP_Z] < 0.05:
            raise ValueError("com must be at least 5 cm above the zmp")
        a = np.array(x)
        return cls(float(stamp), phase, a[_COM], a[_COM_VELOCITY], a[_COM_ACCELERATION],
                   a[_ZMP], (a[_LEFT], a[_LEFT_Q]), (a[_RIGHT], a[_RIGHT_Q]), a[_BASE])

    @classmethod
    def of_message(cls, stamp: float, msg: Any) -> Target:
        """The target of a lipm_msgs/WalkTarget message (read by attribute, per ``FIELDS``)."""
        return cls.of_values(stamp, msg.support, [
            v for name in VECTOR_FIELDS for v in _message_values(_KINDS[name], getattr(msg, name))
        ])

    @classmethod
    def of_sample(cls, sample: Any) -> Target:
        """The target of one walk-generator sample (``lipm_walk_gen.pattern.PatternSample``,
        read by attribute: this package does not depend on the generator)."""
        return cls.of_values(sample.t, sample.support, [
            v for name in VECTOR_FIELDS for v in _sample_values(getattr(sample, name))
        ])
