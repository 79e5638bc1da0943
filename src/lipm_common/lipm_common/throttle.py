"""Throttled logging that costs nothing while throttled.

rclpy checks ``throttle_duration_sec`` inside the logger call, after it has identified its
caller: about half a millisecond per call, throttled or not. A node that logs a rejection per
message, as a sensor flooding it with garbage at 1 kHz makes it do, would spend all its time
there. ``Throttle`` decides before any of that, on a monotonic clock.
"""

from __future__ import annotations

import math
import time


class Throttle:
    """At most one ``ready`` per ``period`` seconds for each key."""

    def __init__(self, period: float) -> None:
        self._period = period
        self._next: dict[str, float] = {}

    def ready(self, key: str) -> bool:
        now = time.monotonic()
        if now < self._next.get(key, -math.inf):
            return False
        self._next[key] = now + self._period
        return True
