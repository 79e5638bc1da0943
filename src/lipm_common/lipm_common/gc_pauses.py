"""The garbage collector in a node on a period: frozen after start-up, its pauses reported.

CPython's cyclic collector stops the process while it runs. A full collection walks every
tracked object: tens of thousands in a node (rclpy, numpy, the message types), some 10 ms, two
200 Hz periods. ``freeze`` moves everything alive after start-up to the permanent generation,
which no collection walks, so later ones only see what the node made since. ``GcPauses``
measures each collection (``gc.callbacks``) for ``/diagnostics``. Pure: no rclpy.
"""

from __future__ import annotations

import gc
import time
from typing import Any

_freezing = False  # the collection of ``freeze``: start-up's, not counted by ``GcPauses``


def freeze() -> None:
    """Collect once, then freeze what is left (call when start-up is over, before the period
    starts: the collection itself is a full one)."""
    global _freezing
    _freezing = True
    try:
        gc.collect()
    finally:
        _freezing = False
    gc.freeze()


class GcPauses:
    """Collections and the longest pause (wall clock, and the collector's thread CPU time)
    since the last ``window``, and in all (``freeze``'s own collection left out)."""

    def __init__(self) -> None:
        self.collections = 0
        self.longest_ms = 0.0
        self._window_collections = 0
        self._window_longest_ms = 0.0
        self._window_longest_cpu_ms = 0.0
        self._began = self._began_cpu = 0.0
        gc.callbacks.append(self._on_gc)

    def close(self) -> None:
        """Stop measuring."""
        if self._on_gc in gc.callbacks:
            gc.callbacks.remove(self._on_gc)

    def _on_gc(self, phase: str, _info: dict[str, Any]) -> None:
        if _freezing:
            return
        if phase == "start":
            self._began, self._began_cpu = time.perf_counter(), time.thread_time()
            return
        pause = (time.perf_counter() - self._began) * 1e3
        self.collections += 1
        self._window_collections += 1
        self.longest_ms = max(self.longest_ms, pause)
        self._window_longest_ms = max(self._window_longest_ms, pause)
        # the collector's own work: a pause far longer came with a machine that ran others
        cpu = (time.thread_time() - self._began_cpu) * 1e3
        self._window_longest_cpu_ms = max(self._window_longest_cpu_ms, cpu)

    def window(self) -> dict[str, float | int]:
        """The window's figures (then a new window starts), with the totals."""
        out: dict[str, float | int] = {
            "gc_collections": self.collections,
            "gc_collections_last_s": self._window_collections,
            "gc_pause_ms_max_last_s": round(self._window_longest_ms, 3),
            "gc_pause_cpu_ms_max_last_s": round(self._window_longest_cpu_ms, 3),
            "gc_pause_ms_max": round(self.longest_ms, 3),
        }
        self._window_collections = 0
        self._window_longest_ms = self._window_longest_cpu_ms = 0.0
        return out
