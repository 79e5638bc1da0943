"""The simulated experiments, as plain functions (tests and ``sim_eval`` use them).

- ``paper_walk``: the paper's experiment (section 4.3: 19 steps of 0.8 s, forward, turning
  right, backward), from ``lipm_walk_gen.scenarios``.
- ``straight_walk``: n steps of a fixed stride (also up a ramp: walk plane slope = floor slope).
- A push is a constant force on the base for ``PUSH_DURATION`` at mid-walk.

The stabilizer runs with its defaults (``config/stabilizer.yaml``: body inclination and ZMP
feedback), overridden by ``simulate``'s ``stabilizer`` values.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from lipm_common.step_command import StepCommand
from lipm_stabilizer.params import StabilizerParams
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.scenarios import (
    PAPER_STEPS,
    STOP_STEPS,
    TimedCommand,
    paper_experiment_commands,
    per_step_commands,
    walk_duration,
)

from .closed_loop import WalkLog, build_loop
from .evaluation import WalkMetrics, evaluate
from .params import SimParams
from .simulation import Push

PUSH_DURATION = 0.1  # [s]


@dataclass(frozen=True)
class Walk:
    params: WalkParams
    schedule: tuple[TimedCommand, ...]
    duration: float


def paper_walk(params: WalkParams | None = None) -> Walk:
    p = params or WalkParams.defaults()
    return Walk(
        p, paper_experiment_commands(p), walk_duration(p, len(PAPER_STEPS) + STOP_STEPS)
    )


def straight_walk(steps: int, stride: float, slope_x: float = 0.0) -> Walk:
    p = WalkParams.defaults().replace(plane_slope_x=slope_x)
    commands = [StepCommand(True, stride)] * steps
    return Walk(p, per_step_commands(p, commands), walk_duration(p, steps + STOP_STEPS))


def simulate(
    walk: Walk,
    feedback: bool,
    *,
    push_impulse: np.ndarray | None = None,
    stabilizer: Mapping[str, Any] | None = None,
    sim: Mapping[str, Any] | None = None,
) -> tuple[WalkLog, WalkMetrics]:
    """One closed-loop run and its metrics; a push (impulse [N s], world) at mid-walk."""
    loop = build_loop(
        walk.params,
        StabilizerParams.from_values(dict(stabilizer or {})),
        SimParams.from_values(dict(sim or {})),
        feedback,
    )
    if push_impulse is not None:
        loop.sim.push(
            Push(0.5 * walk.duration, PUSH_DURATION, np.asarray(push_impulse) / PUSH_DURATION)
        )
    log = loop.run(walk.schedule, walk.duration)
    sm = loop.sim.sm
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, sm.model.geom_quat[sm.floor_geom])
    weight = -sm.mass * float(sm.model.opt.gravity[2])
    return log, evaluate(log, walk.params, rotation.reshape(3, 3), weight)


def largest_push_survived(
    walk: Walk, feedback: bool, impulses: list[float]
) -> tuple[float, float | None]:
    """Lateral (+y) impulses tried in increasing order: (largest survived, smallest that
    fells it or None)."""
    survived = 0.0
    for impulse in impulses:
        _, metrics = simulate(walk, feedback, push_impulse=np.array([0.0, impulse, 0.0]))
        if metrics.fell:
            return survived, impulse
        survived = impulse
    return survived, None
