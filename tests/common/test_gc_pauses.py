"""The garbage collector's pauses as a node reports them, and the freeze after start-up."""

from __future__ import annotations

import gc

import pytest

from lipm_common import gc_pauses

pytestmark = pytest.mark.unit


def test_collections_and_their_longest_pause_per_window() -> None:
    pauses = gc_pauses.GcPauses()
    try:
        gc.collect()
        gc.collect(0)
        first = pauses.window()
        assert first["gc_collections_last_s"] == first["gc_collections"] >= 2
        assert first["gc_pause_ms_max_last_s"] == first["gc_pause_ms_max"] > 0.0
        assert 0.0 <= first["gc_pause_cpu_ms_max_last_s"] <= first["gc_pause_ms_max"] + 0.5
        gc.disable()  # no collection of its own in between
        try:
            second = pauses.window()
        finally:
            gc.enable()
        assert second["gc_collections_last_s"] == 0 and second["gc_pause_ms_max_last_s"] == 0.0
        assert second["gc_collections"] == first["gc_collections"]
        assert second["gc_pause_ms_max"] == first["gc_pause_ms_max"]
    finally:
        pauses.close()
    assert pauses._on_gc not in gc.callbacks


def test_freeze_leaves_what_exists_to_no_collection() -> None:
    kept = [[] for _ in range(1000)]  # tracked objects alive at the freeze
    pauses = gc_pauses.GcPauses()
    try:
        gc_pauses.freeze()
        assert pauses.window()["gc_collections"] == 0  # its own collection is start-up's
        assert gc.get_freeze_count() >= len(kept)
        collected = {id(x) for generation in range(3) for x in gc.get_objects(generation)}
        assert not collected & {id(x) for x in kept}
    finally:
        pauses.close()
        gc.unfreeze()
