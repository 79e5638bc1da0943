"""The whole loop in one process: walk generator core -> stabilizer core -> simulated robot.

Every 5 ms (the pattern rate): the generator's sample becomes the stabilizer's target; with
``feedback`` on, the stabilizer first gets the simulated IMU and foot wrenches of that instant
(as the ROS graph delivers them); its joint command goes to the servo, and the physics runs to
the next tick. With feedback off the stabilizer never sees a sensor: pure feed-forward. The run
stops at the end of the schedule or when the robot falls. ``WalkLog`` keeps what the evaluation
needs, one row per tick.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from lipm_common.sides import SIDES, Side
from lipm_common.step_command import StepCommand
from lipm_stabilizer.params import StabilizerParams
from lipm_stabilizer.stabilizer import Stabilizer
from lipm_stabilizer.walk_target import Target
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import Footstep, PatternSample

from .params import SimParams
from .robot import make_simulation
from .sensors import GroundTruth
from .servo import JointCommand
from .simulation import Simulation

TimedCommand = tuple[float, StepCommand]
_NAN3 = np.full(3, np.nan)


@dataclass
class WalkLog:
    """Plan and ground truth per tick (lists of arrays; ``arrays`` stacks them)."""

    t: list[float] = field(default_factory=list)
    support: list[int] = field(default_factory=list)
    plan_com: list[np.ndarray] = field(default_factory=list)
    plan_zmp: list[np.ndarray] = field(default_factory=list)
    com: list[np.ndarray] = field(default_factory=list)
    zmp: list[np.ndarray] = field(default_factory=list)  # contact ZMP (nan: no contact)
    sensor_zmp: list[np.ndarray] = field(default_factory=list)  # the stabilizer's estimate
    base_rotation: list[np.ndarray] = field(default_factory=list)
    sole_position: dict[Side, list[np.ndarray]] = field(
        default_factory=lambda: {s: [] for s in SIDES}
    )
    sole_rotation: dict[Side, list[np.ndarray]] = field(
        default_factory=lambda: {s: [] for s in SIDES}
    )
    foot_force: dict[Side, list[np.ndarray]] = field(default_factory=lambda: {s: [] for s in SIDES})
    footsteps: list[Footstep] = field(default_factory=list)  # placed, from the generator
    fell_at: float | None = None
    wall_time: float = 0.0

    def add(
        self, sample: PatternSample, truth: GroundTruth, sensor_zmp: np.ndarray | None
    ) -> None:
        self.t.append(sample.t)
        self.support.append(sample.support)
        self.plan_com.append(sample.com)
        self.plan_zmp.append(sample.zmp)
        self.com.append(truth.com)
        self.zmp.append(_NAN3 if truth.zmp is None else truth.zmp)
        self.sensor_zmp.append(_NAN3 if sensor_zmp is None else sensor_zmp)
        x, y, z, w = truth.base_orientation
        self.base_rotation.append(_rotation(w, x, y, z))
        for side in SIDES:
            foot = truth.feet[side]
            self.sole_position[side].append(foot.sole_position)
            self.sole_rotation[side].append(foot.sole_rotation)
            self.foot_force[side].append(foot.force)

    def arrays(self, name: str) -> np.ndarray:
        return np.asarray(getattr(self, name))


def _rotation(w: float, x: float, y: float, z: float) -> np.ndarray:
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


class ClosedLoop:
    """Generator, stabilizer and simulation on one clock (the pattern's)."""

    def __init__(
        self,
        generator: WalkGenerator,
        stabilizer: Stabilizer,
        sim: Simulation,
        feedback: bool = True,
    ) -> None:
        self.gen, self.stab, self.sim, self.feedback = generator, stabilizer, sim, feedback
        self.dt = 1.0 / generator.params.rate
        names = stabilizer.robot.joint_names
        self._index = sim.order(names)
        self._frames = {
            Side.LEFT: stabilizer.params.left_foot_frame,
            Side.RIGHT: stabilizer.params.right_foot_frame,
        }

    def _command(self, stamp: float, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> None:
        n = len(self.sim.sm.joint_names)
        cmd = JointCommand(stamp, np.zeros(n), np.zeros(n), np.zeros(n))
        cmd.q[self._index], cmd.v[self._index], cmd.tau[self._index] = q, v, tau
        self.sim.command(cmd)

    def start(self) -> None:
        """Put the robot in the stabilizer's first posture, at rest, at pattern time 0."""
        out = self.stab.update(Target.of_sample(self.gen.sample(0.0)))
        q = self.sim.servo.targets(0.0)[0].copy()
        q[self._index] = out.q
        self.sim.reset(out.base_position, out.base_orientation, q)

    def _sense(self) -> None:
        sim, stab, stamp = self.sim, self.stab, self.sim.time
        imu = sim.imu()
        stab.set_imu(
            stamp, stab.params.imu_frame, imu.orientation, imu.angular_velocity,
            imu.linear_acceleration,
        )
        for side in SIDES:
            w = sim.foot_wrench(side)
            stab.set_wrench(side, stamp, self._frames[side], w.force, w.torque)

    def run(self, schedule: Sequence[TimedCommand], duration: float) -> WalkLog:
        """Walk the timed commands for ``duration`` s of pattern time (from ``start``)."""
        log = WalkLog()
        pending = sorted(schedule, key=lambda item: item[0])
        began = time.perf_counter()
        for k in range(round(duration / self.dt) + 1):
            t = k * self.dt
            while pending and pending[0][0] <= t:
                self.gen.set_command(pending.pop(0)[1])
            sample = self.gen.sample(t)
            if self.feedback:
                self._sense()
            out = self.stab.update(Target.of_sample(sample))
            self._command(t, out.q, out.v, out.tau)
            log.add(sample, self.sim.truth(), out.measured_zmp)
            if self.sim.fallen():
                log.fell_at = t
                break
            self.sim.step_until(t + self.dt)
        log.wall_time = time.perf_counter() - began
        log.footsteps = self.gen.footsteps()[0]
        return log


def build_loop(
    walk: WalkParams,
    stabilizer: StabilizerParams,
    sim: SimParams,
    feedback: bool = True,
) -> ClosedLoop:
    """A loop standing still at pattern time 0, ready to ``run``. The floor takes the walk's
    plane slopes; the robot starts in the stabilizer's first posture (no start blend)."""
    sim = SimParams.from_values(
        {
            **vars(sim),
            "floor_slope_x": walk.plane_slope_x,
            "floor_slope_y": walk.plane_slope_y,
            "start_blend_time": 0.0,
        }
    )
    loop = ClosedLoop(WalkGenerator(walk), Stabilizer(stabilizer), make_simulation(sim), feedback)
    loop.start()
    return loop
