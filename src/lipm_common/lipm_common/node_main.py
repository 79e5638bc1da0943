"""The one ``main`` of every executable: start rclpy, spin a node, stop cleanly.

SIGINT and SIGTERM shut the context down (rclpy's own signal handlers); spinning then ends
with ``ExternalShutdownException`` or ``KeyboardInterrupt``, which is a normal stop: exit 0, no
traceback. A signal can also land inside rclpy: rclpy's handler chains to Python's, whose
KeyboardInterrupt raised while a message is being converted surfaces as a RuntimeError of the
take, before rclpy's signal thread has shut the context down (it happens on a loaded machine).
So the Python-level handlers installed here note every stop signal, and any exception after
one is the requested stop too. An invalid parameter at start-up is reported in one line and
exits 2; a ``NodeFailure`` raised while spinning (the node cannot do its job: a server it needs
is missing) is reported in one line too and exits 1.

A node on a latency budget or a period (every node of the walk graph) asks for rclpy's
EventsExecutor: its wait and dispatch are C++, a shorter and cheaper way from a message or timer
to its callback than the SingleThreadedExecutor's Python loop. It is experimental in rclpy (an
rclpy without it gets the SingleThreadedExecutor), and its ``spin()`` does not return on
SIGINT, so it is spun in slices
of ``_SPIN_SLICE`` until the context shuts down.
"""

from __future__ import annotations

import signal
import sys
from collections.abc import Callable
from types import FrameType

import rclpy
import rclpy.logging
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from lipm_common import gc_pauses
from lipm_common.ros_params import ParameterError


class StopSignals:
    """Python-level SIGINT/SIGTERM handlers (rclpy's own chain to them) that remember a stop
    was asked. The first SIGINT raises KeyboardInterrupt, as Python's default handler does;
    later ones only count: Ctrl-C under ``ros2 launch`` reaches a node twice (from the terminal
    and forwarded by launch), and the second must not cut its clean-up short."""

    def __init__(self) -> None:
        self.received: list[int] = []
        for signum in (signal.SIGINT, signal.SIGTERM):
            signal.signal(signum, self._note)

    def _note(self, signum: int, _frame: FrameType | None) -> None:
        self.received.append(signum)
        if signum == signal.SIGINT and self.received.count(signal.SIGINT) == 1:
            raise KeyboardInterrupt


class NodeFailure(Exception):  # noqa: N818 (an outcome the node reports, as ParameterError)
    """The node cannot do its job (from a callback): ``run`` logs the message, exit code 1."""


_SPIN_SLICE = 0.1  # [s] longest wait of the EventsExecutor between checks for shutdown


def make_events_executor() -> Executor | None:
    """rclpy's EventsExecutor, or None where this rclpy has none (rclpy.init first)."""
    try:
        from rclpy.experimental import EventsExecutor
    except ImportError:
        return None
    return EventsExecutor()


def run(make_node: Callable[[], Node], name: str, *, events_executor: bool = False) -> int:
    """Create the node with ``make_node`` and spin it until shutdown; return the exit code.

    ``events_executor``: spin with rclpy's EventsExecutor where rclpy has it (see above)."""
    stop = StopSignals()  # before rclpy.init, so that rclpy's handlers chain to these
    rclpy.init(args=sys.argv)
    # The executor first: a signal during the node's construction then finds it complete.
    events = make_events_executor() if events_executor else None
    executor = events or SingleThreadedExecutor()
    node: Node | None = None
    code = 0
    try:
        node = make_node()
        executor.add_node(node)
        # What start-up made (modules, robot models, messages) lives as long as the process:
        # out of the collector's reach, a full collection walks only what was made since, not
        # a pause of milliseconds in whichever callback triggers it (``gc_pauses``).
        gc_pauses.freeze()
        if events is None:
            executor.spin()
        else:
            while rclpy.ok() and not stop.received:
                events.spin_once(timeout_sec=_SPIN_SLICE)
    except ParameterError as err:
        rclpy.logging.get_logger(name).fatal(str(err))
        code = 2
    except NodeFailure as err:
        rclpy.logging.get_logger(name).error(str(err))
        code = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # A stop signal landing inside rclpy (a message being taken, the node being created)
        # can surface as another exception. That is still the requested stop.
        if rclpy.ok() and not stop.received:
            raise
    finally:
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code
