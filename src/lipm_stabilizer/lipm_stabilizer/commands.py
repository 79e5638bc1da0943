"""The joint command in the order a ros2_control controller takes it.

joint_trajectory_controller and forward_command_controller each command a list of joints of
their own (their ``joints`` parameter); a forward_command_controller's Float64MultiArray is one
value per joint in that order with no names, so a mismatch would drive the wrong joints. The
stabilizer is given the same list and refuses, at start-up, one that names a joint its model
lacks.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np


def joint_indices(model_joints: Sequence[str], joints: Sequence[str]) -> np.ndarray:
    """Where each of ``joints`` is among the model's actuated joints ``model_joints``, in the
    order of ``joints`` (every model joint, in order, when ``joints`` is empty).

    ``ValueError`` names the joints the model lacks and those listed twice."""
    if not joints:
        return np.arange(len(model_joints))
    index = {name: i for i, name in enumerate(model_joints)}
    missing = [name for name in joints if name not in index]
    twice = sorted(name for name, count in Counter(joints).items() if count > 1)
    problems = []
    if missing:
        problems.append(f"the robot model has no joint {', '.join(map(repr, missing))}")
    if twice:
        problems.append(f"listed twice: {', '.join(map(repr, twice))}")
    if problems:
        raise ValueError(f"joints: {'; '.join(problems)} (the model's actuated joints: "
                         f"{', '.join(model_joints)})")
    return np.array([index[name] for name in joints])
