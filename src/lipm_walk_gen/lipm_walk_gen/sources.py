"""Who drives the walk: the priority between the gamepad (step_command), cmd_vel, footstep
plans and WalkTo goals, stated once.

- A footstep plan or a goal takes the walk from the next foothold not yet fixed, whatever
  drove it before; a new plan or goal replaces the one in progress (the old goal is aborted).
- While a plan or a goal owns the walk, a velocity command (step_command or cmd_vel) takes it
  back only when it says something new that concerns walking: a command different from the
  last one received that asks to walk, or that stops a walk the previous one asked for. A
  gamepad or a controller repeating the same command at its rate, or idle (walk = false, a
  zero twist), does not interrupt the plan; moving a stick or pressing walk or stop does, and
  the command then acts as it always does (a goal in progress is aborted).
- ``command_timeout`` stops a walk driven by velocity commands whose source fell silent. A plan
  or a goal needs no stream: it ends by itself, at rest on its last footholds, or on cancel.
"""

from __future__ import annotations

from lipm_common.step_command import StepCommand


class CommandFilter:
    """Decides which velocity commands reach the generator (see the module docstring)."""

    def __init__(self) -> None:
        self._last: StepCommand | None = None

    def admits(self, command: StepCommand, plan_in_progress: bool) -> bool:
        """Whether ``command`` drives the walk now; every command is remembered."""
        previous, self._last = self._last, command
        if not plan_in_progress:
            return True
        was_walking = previous is not None and previous.walk
        return command != previous and (command.walk or was_walking)
