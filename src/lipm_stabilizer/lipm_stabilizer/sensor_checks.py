"""What the feedback may take as a measurement: physical plausibility of each sensor sample.

Finite is not enough. Two finite foot wrenches near the largest double overflow the ZMP
arithmetic to inf, and the feedback turns an inf into NaN (inf - inf). So each sample is held
to bounds that fit the robot (parameters): the magnitude of a force, a torque, an angular
velocity and a linear acceleration, the norm of an orientation, the frame it is expressed in,
and a stamp not ahead of the newest walk target by more than ``lead`` nor behind the sample it
would replace. An orientation must also follow from the one before within what the largest
angular velocity turns in between: one component corrupted inside the norm's tolerance tilts
it by tenths of a radian, a tilt the feedback would fight with all it has. A refused sample is
counted by sensor and reason (``Rejections``) and never reaches the feedback.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import pinocchio as pin

REASONS = (
    "non_finite",
    "frame",
    "quaternion",
    "force",
    "torque",
    "angular_velocity",
    "linear_acceleration",
    "future_stamp",
    "out_of_order",
    "orientation_jump",
)
"""Why a sample is refused (the keys of ``Rejections.counts`` beside the sensor)."""
SENSORS = ("imu", "wrench")
ORIENTATION_NOISE = 0.01
"""[rad] An orientation may differ from the one before by this beyond the turn the largest
angular velocity allows (sensor noise, stamps' jitter)."""


class ImplausibleError(ValueError):
    """A sample refused for ``reason`` (one of ``REASONS``)."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(f"{reason}: {detail}")
        self.reason = reason


@dataclass(frozen=True)
class SensorLimits:
    force: float  # [N] largest foot force magnitude
    torque: float  # [N m]
    angular_velocity: float  # [rad/s]
    linear_acceleration: float  # [m/s^2]
    quaternion_tolerance: float  # largest |norm - 1| of an orientation
    lead: float  # [s] largest stamp ahead of the newest target


def vector(value: Any, size: int, limit: float, reason: str) -> np.ndarray:
    """``value`` as ``size`` finite floats whose Euclidean norm is at most ``limit``.

    The magnitude is bounded by its largest component first, so that no square overflows."""
    try:
        values = [float(v) for v in value]
    except (TypeError, ValueError):
        raise ImplausibleError("non_finite", f"{reason} is not numeric ({value!r})") from None
    if len(values) != size:
        raise ImplausibleError("non_finite", f"{reason} needs {size} numbers (got {len(values)})")
    if not all(map(math.isfinite, values)):
        raise ImplausibleError("non_finite", f"{reason} {values}")
    if max(map(abs, values)) > limit or math.hypot(*values) > limit:
        raise ImplausibleError(reason, f"|{reason}| = {math.hypot(*values):.3g} above {limit:g}")
    return np.array(values)


def unit_quaternion(value: Any, tolerance: float) -> np.ndarray:
    """x, y, z, w normalised, if finite and of norm 1 within ``tolerance``."""
    q = vector(value, 4, 1.0 + tolerance, "quaternion")
    norm = math.hypot(*q.tolist())
    if abs(norm - 1.0) > tolerance:
        raise ImplausibleError("quaternion", f"norm {norm:.3g} is not 1 within {tolerance:g}")
    return q / norm


def stamp(value: float, newest_target: float | None, lead: float) -> float:
    """A finite stamp at most ``lead`` after the newest target's (when there is one)."""
    if not math.isfinite(value):
        raise ImplausibleError("non_finite", f"stamp {value}")
    if newest_target is not None and value - newest_target > lead:
        raise ImplausibleError(
            "future_stamp", f"stamp {value - newest_target:.3g} s after the newest target"
        )
    return float(value)


def after(value: float, previous: float | None) -> float:
    """A stamp not before ``previous``, the stamp of the sample it would replace."""
    if previous is not None and value < previous:
        raise ImplausibleError(
            "out_of_order", f"stamp {previous - value:.3g} s before the sample it would replace"
        )
    return value


def orientation_follows(
    rotation: np.ndarray, at: float, previous: np.ndarray | None, since: float, rate: float,
    timeout: float,
) -> None:
    """``rotation`` (at ``at``) within ``rate`` x elapsed time + ``ORIENTATION_NOISE`` of the
    ``previous`` one (at ``since``), unless that one is more than ``timeout`` old."""
    if previous is None or at - since > timeout:
        return
    angle = float(np.linalg.norm(pin.log3(previous.T @ rotation)))
    allowed = rate * (at - since) + ORIENTATION_NOISE
    if angle > allowed:
        raise ImplausibleError(
            "orientation_jump", f"turned {angle:.3g} rad in {at - since:.3g} s"
        )


class Rejections:
    """Refused samples by sensor and reason, for ``/diagnostics``."""

    def __init__(self) -> None:
        self.counts: Counter[tuple[str, str]] = Counter()
        self.last: str = ""  # the reason of the last refusal, in words
        self._diagnostics: Mapping[str, int] | None = None  # of the counts as they are

    def count(self, sensor: str, err: ImplausibleError) -> None:
        self.counts[(sensor, err.reason)] += 1
        self.last = str(err)
        self._diagnostics = None

    def total(self, sensor: str) -> int:
        return sum(n for (s, _), n in self.counts.items() if s == sensor)

    def diagnostics(self) -> Mapping[str, int]:
        """``rejected_<sensor>`` totals, and ``rejected_<sensor>_<reason>`` where non-zero; a
        read-only snapshot, made again only after a refusal (every tick reports it)."""
        if self._diagnostics is None:
            out = {f"rejected_{s}": self.total(s) for s in SENSORS}
            out.update((f"rejected_{s}_{r}", n) for (s, r), n in sorted(self.counts.items()))
            self._diagnostics = MappingProxyType(out)
        return self._diagnostics
