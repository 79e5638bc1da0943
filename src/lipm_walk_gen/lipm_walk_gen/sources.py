"""Who drives the walk: the priority between the gamepad (step_command), cmd_vel, footstep
plans and WalkTo goals, stated once.

- A footstep plan or a goal takes the walk from the next foothold not yet fixed, whatever
  drove it before; a new plan or goal replaces the one in progress (the old goal is aborted).
- Once a plan or a goal has taken the walk, a velocity source (step_command, cmd_vel: each on
  its own) takes it back only with something new about walking: a command different from that
  source's last one that asks to walk, or that stops a walk its last one asked for. A gamepad
  or a controller repeating the same command at its rate, or idle (walk = false, a zero
  twist), interrupts neither the plan nor, once the plan is done, the rest it ends in; moving
  a stick or pressing walk or stop does, and the command then acts as it always does (a goal
  in progress is aborted).
- ``command_timeout`` stops a walk driven by velocity commands whose source fell silent. A plan
  or a goal needs no stream: it ends by itself, at rest on its last footholds, or on cancel.
"""

from __future__ import annotations

from lipm_common.step_command import StepCommand
from lipm_walk_gen.step_geometry import is_finite


class CommandFilter:
    """One velocity-command source: which of its commands reach the generator (see the module
    docstring)."""

    def __init__(self) -> None:
        self._last: StepCommand | None = None
        self._held = False

    def hold(self) -> None:
        """A plan or a goal took the walk."""
        self._held = True

    def admits(self, command: StepCommand) -> bool:
        """Whether ``command`` drives the walk now; a finite one is remembered (a non-finite one
        passes, for the generator to refuse and count)."""
        if not is_finite(command):
            return True
        previous, self._last = self._last, command
        if not self._held:
            return True
        was_walking = previous is not None and previous.walk
        if command != previous and (command.walk or was_walking):
            self._held = False
        return not self._held
