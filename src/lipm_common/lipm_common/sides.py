"""The two feet and the support phases, numbered as lipm_msgs numbers them.

``Side`` is ``lipm_msgs/Footstep``'s LEFT / RIGHT, ``Support`` is ``lipm_msgs/WalkTarget``'s
SUPPORT_*: both are ``IntEnum``s, so they go into and come out of messages as the integers the
messages carry, and a side is never taken for a support phase by accident (``Side.LEFT`` and
``Support.LEFT`` are both 1 on the wire, but ``Support.of(side)`` names which one is meant).
"""

from __future__ import annotations

from enum import IntEnum


class Side(IntEnum):
    """A foot (lipm_msgs/Footstep LEFT = 1, RIGHT = 2)."""

    LEFT = 1
    RIGHT = 2

    @property
    def other(self) -> Side:
        return Side.RIGHT if self is Side.LEFT else Side.LEFT

    @property
    def sign(self) -> float:
        """+1 for the left foot (the +y side of the walking frame, REP-103), -1 for the right."""
        return 1.0 if self is Side.LEFT else -1.0

    @property
    def label(self) -> str:
        """"left" or "right": the name in topics, frames and dictionary keys."""
        return "left" if self is Side.LEFT else "right"


class Support(IntEnum):
    """The support phase of an instant (lipm_msgs/WalkTarget SUPPORT_*)."""

    DOUBLE = 0
    LEFT = 1
    RIGHT = 2

    @staticmethod
    def of(side: Side) -> Support:
        """Single support on ``side`` (the same number on the wire)."""
        return Support(int(side))

    def carries(self, side: Side) -> bool:
        """Whether ``side``'s foot is on the ground in this phase."""
        return self is Support.DOUBLE or int(self) == int(side)

    @property
    def swing(self) -> Side | None:
        """The foot in the air: the other one in single support, None in double support."""
        return None if self is Support.DOUBLE else Side(int(self)).other


SIDES = (Side.LEFT, Side.RIGHT)
