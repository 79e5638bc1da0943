"""Command schedules on the pattern clock, and a driver that samples the generator at ``rate``.

``paper_experiment_commands`` is the HRP-2L game-pad walk of section 4.3 / Fig. 12: nineteen
steps of 0.8 s, forward for the first 3, turning right (negative turn) from step 4 to step 11,
then backward to the end, the stride changing within -0.25..+0.25 m and the turn magnitude
within 0..0.34 rad while walking. Stabilizer tests and the docs plots reuse it.

``TWELVE_FOOTHOLD_PLAN`` is a footstep plan from the rest stance (feet at +-0.085 m about the
origin): a left curve, a sidestep to the left while turning back, a straight walk, and the
closing step beside the last foothold.
"""

from __future__ import annotations

from collections.abc import Sequence

from lipm_common.sides import Side
from lipm_common.step_command import STOP, StepCommand
from lipm_walk_gen.footstep_plan import PlannedStep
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


_L, _R = Side.LEFT, Side.RIGHT
TWELVE_FOOTHOLD_PLAN: tuple[PlannedStep, ...] = tuple(PlannedStep(side, pose) for side, pose in (
    (_L, (0.1310, 0.0948, 0.15)), (_R, (0.3115, -0.0478, 0.30)),
    (_L, (0.3834, 0.1628, 0.45)), (_R, (0.5980, 0.0798, 0.60)),
    (_L, (0.4802, 0.3537, 0.525)), (_R, (0.6007, 0.2253, 0.45)),
    (_L, (0.5251, 0.5137, 0.375)), (_R, (0.6251, 0.3688, 0.30)),
    (_L, (0.7457, 0.5748, 0.20)), (_R, (0.9409, 0.4070, 0.10)),
    (_L, (1.1000, 0.5850, 0.0)), (_R, (1.1000, 0.4150, 0.0)),
))
"""(side, (x, y, yaw)) in the walk frame, next first."""


def run_plan(generator: WalkGenerator, steps: Sequence[PlannedStep], limit: float = 60.0,
             start: float = 0.0) -> list[PatternSample]:
    """Take ``steps`` at pattern time ``start`` and sample at ``rate`` until the walk is at
    rest again (at most ``limit`` s)."""
    rate = generator.params.rate
    samples = [generator.sample(start)]
    generator.set_plan(list(steps))
    k = round(start * rate)
    while not generator.is_at_rest and k < (start + limit) * rate:
        k += 1
        samples.append(generator.sample(k / rate))
    return samples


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
