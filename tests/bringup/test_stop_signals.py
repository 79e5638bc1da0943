"""walk_demo's stop request: a Ctrl-C while a process is being started waits for the start to
finish (so that the process is on the list that the clean-up ends), then stops the demo."""

from __future__ import annotations

import os
import signal

import pytest

from lipm_bringup.walk_demo import Interrupted, InterruptHandler

pytestmark = pytest.mark.unit


@pytest.fixture
def stop_signals():
    handler = InterruptHandler()
    previous = signal.signal(signal.SIGUSR1, handler)
    yield handler
    signal.signal(signal.SIGUSR1, previous)


def test_a_signal_outside_a_deferred_block_raises_at_once(stop_signals):
    with pytest.raises(Interrupted, match="SIGUSR1"):
        os.kill(os.getpid(), signal.SIGUSR1)


def test_a_signal_inside_a_deferred_block_is_raised_when_the_block_ends(stop_signals):
    done = []
    with pytest.raises(Interrupted, match="SIGUSR1"), stop_signals.deferred():
        os.kill(os.getpid(), signal.SIGUSR1)
        done.append("started")  # the block runs to its end first
        done.append("listed")
    assert done == ["started", "listed"]
    # and the handler is back to raising at once
    with pytest.raises(Interrupted):
        os.kill(os.getpid(), signal.SIGUSR1)


def test_a_deferred_block_without_a_signal_ends_normally(stop_signals):
    with stop_signals.deferred():
        pass
