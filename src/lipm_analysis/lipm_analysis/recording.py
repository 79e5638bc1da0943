"""A walk as plain arrays: what the plots and the checks consume.

``WalkRecording`` holds one row per 200 Hz sample. It is built from core ``PatternSample``
objects here, and can just as well be filled from a rosbag of ``walk_target`` messages, which
is why the plotting functions take these arrays and never the generator.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lipm_walk_gen.pattern import PatternSample
from lipm_walk_gen.rotation import heading


@dataclass(frozen=True)
class WalkRecording:
    """Samples of a walk: times (N,), 3-vectors (N, 3), foot yaws (N,), support codes (N,)."""

    t: np.ndarray
    step_index: np.ndarray
    support: np.ndarray
    phase: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    zmp: np.ndarray
    left: np.ndarray
    right: np.ndarray
    left_yaw: np.ndarray
    right_yaw: np.ndarray
    base_yaw: np.ndarray

    @classmethod
    def from_samples(cls, samples: Sequence[PatternSample]) -> WalkRecording:
        """Stack generator samples."""

        def rows(get: Callable[[PatternSample], Any]) -> np.ndarray:
            return np.array([get(s) for s in samples])

        return cls(
            t=rows(lambda s: s.t),
            step_index=rows(lambda s: s.step_index),
            support=rows(lambda s: s.support),
            phase=rows(lambda s: s.phase),
            com=rows(lambda s: s.com),
            com_velocity=rows(lambda s: s.com_velocity),
            com_acceleration=rows(lambda s: s.com_acceleration),
            zmp=rows(lambda s: s.zmp),
            left=rows(lambda s: s.left_foot.position),
            right=rows(lambda s: s.right_foot.position),
            left_yaw=heading(rows(lambda s: s.left_foot.quaternion)),
            right_yaw=heading(rows(lambda s: s.right_foot.quaternion)),
            base_yaw=heading(rows(lambda s: s.base_orientation)),
        )
