"""3-vector helpers on plain floats for the per-tick path.

numpy's ``cross`` and ``all(isfinite)`` on 3- and 4-vectors cost microseconds each (axis moves,
dispatch); these do the same arithmetic on Python floats.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

Vec = Sequence[float]


def cross(a: Vec, b: Vec) -> tuple[float, float, float]:
    """a x b."""
    ax, ay, az = a
    bx, by, bz = b
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


def finite(values: Vec) -> bool:
    """Every value finite."""
    return all(map(math.isfinite, values))

