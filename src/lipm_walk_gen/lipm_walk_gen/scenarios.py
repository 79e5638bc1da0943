"""Command schedules on the pattern clock, and a driver that samples the generator at ``rate``.

``paper_experiment_commands`` is the HRP-2L game-pad walk of section 4.3 / Fig. 12: nineteen
steps of 0.8 s, forward for the first 3, turning right (negative turn) from step 4 to step 11,
then backward to the end, the stride changing within -0.25..+0.25 m and the turn magnitude
within 0..0.34 rad while walking. Stabilizer tests and the docs plots reuse it.
"""

from __future__ import annotations

from collections.abc import Sequence

from lipm_common.step_command import STOP, StepCommand
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import PatternSample

TimedCommand = tuple[float, StepCommand]
"""(pattern time [s] at which the command is sent, command)."""

STOP_STEPS = 2
"""Footholds a stop adds after the last regular one: the capture step and the closing step."""

PAPER_STEPS: tuple[tuple[float, float], ...] = (
    (0.10, 0.0), (0.20, 0.0), (0.25, 0.0),
    (0.15, -0.10), (0.15, -0.20), (0.15, -0.34), (0.10, -0.34),
    (0.10, -0.34), (0.15, -0.34), (0.15, -0.20), (0.15, -0.10),
    (-0.10, 0.0), (-0.20, 0.0), (-0.25, 0.0), (-0.25, 0.0), (-0.20, 0.0), (-0.10, 0.0),
)
"""(stride_x, turn) of the 17 regular steps; the stop's capture and closing steps make 19."""


def fix_time(params: WalkParams, step: int, start: float = 0.0) -> float:
    """When foothold ``step`` gets fixed for a walk started at ``start`` (see ``generator``).

    Step 0 is fixed at the start; step k at the touch-down of step k - 1.
    """
    if step == 0:
        return start
    return start + params.weight_shift_time + params.single_support_time + (
        step - 1
    ) * params.step_period


def per_step_commands(
    params: WalkParams, steps: Sequence[StepCommand], start: float = 0.0
) -> tuple[TimedCommand, ...]:
    """Send command k half a step period before foothold k is fixed, then walk = false.

    Command 0 is sent at ``start``. The stop is sent before the foothold after the last
    regular one is fixed, so the walk has len(steps) + ``STOP_STEPS`` footholds.
    """
    half = 0.5 * params.step_period
    timed = [(start if k == 0 else fix_time(params, k, start) - half, c) for k, c in
             enumerate(steps)]
    timed.append((fix_time(params, len(steps), start) - half, STOP))
    return tuple(timed)


def paper_experiment_commands(params: WalkParams) -> tuple[TimedCommand, ...]:
    """The section 4.3 experiment as timed commands (19 footholds with ``params``' timing)."""
    steps = [StepCommand(True, stride, 0.0, turn) for stride, turn in PAPER_STEPS]
    return per_step_commands(params, steps)


def run(
    generator: WalkGenerator, schedule: Sequence[TimedCommand], duration: float
) -> list[PatternSample]:
    """Sample at ``rate`` for ``duration`` s, sending each command at its time (before the
    sample of that tick), as the node does between timer callbacks."""
    rate = generator.params.rate
    pending = sorted(schedule, key=lambda item: item[0])
    samples: list[PatternSample] = []
    for k in range(round(duration * rate) + 1):
        t = k / rate
        while pending and pending[0][0] <= t:
            generator.set_command(pending.pop(0)[1])
        samples.append(generator.sample(t))
    return samples


def walk_duration(params: WalkParams, footholds: int) -> float:
    """Time from the start until the CoM is back at rest after ``footholds`` steps, bounded
    above (the final weight shift is at most 3 x weight_shift_time)."""
    return fix_time(params, footholds) + params.single_support_time + 3.0 * (
        params.weight_shift_time
    )
