"""Rate, jitter and compute-time statistics of a periodic loop, for ``/diagnostics``.

Pure: the node passes the wall time of each tick and how long its work took; ``summary``
reports the last window (by default since the previous summary) and the running totals.
"""

from __future__ import annotations

import numpy as np


class TickStats:
    """Accumulates one window of ticks; ``summary`` closes the window."""

    def __init__(self) -> None:
        self._stamps: list[float] = []
        self._compute: list[float] = []
        self._missed_window = 0
        self.ticks = 0
        self.deadline_misses = 0

    def tick(self, wall_time: float, compute_seconds: float) -> None:
        self._stamps.append(wall_time)
        self._compute.append(compute_seconds)
        self.ticks += 1

    def missed(self, count: int) -> None:
        self._missed_window += count
        self.deadline_misses += count

    def summary(self) -> dict[str, float | int]:
        stamps = np.asarray(self._stamps)
        compute = np.asarray(self._compute) * 1e6
        out: dict[str, float | int] = {
            "ticks": self.ticks,
            "deadline_misses": self.deadline_misses,
            "deadline_misses_last_s": self._missed_window,
        }
        if stamps.size >= 2:
            gaps = np.diff(stamps) * 1e3
            out["rate_hz"] = round(float((stamps.size - 1) / (stamps[-1] - stamps[0])), 2)
            out["period_ms_p50"] = round(float(np.median(gaps)), 3)
            out["period_ms_max"] = round(float(gaps.max()), 3)
        if compute.size:
            out["compute_us_p50"] = round(float(np.median(compute)), 1)
            out["compute_us_p99"] = round(float(np.percentile(compute, 99)), 1)
            out["compute_us_max"] = round(float(compute.max()), 1)
        # Keep the last stamp so the next window's first gap is measured too.
        self._stamps = self._stamps[-1:]
        self._compute = []
        self._missed_window = 0
        return out
