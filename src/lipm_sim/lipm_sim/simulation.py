"""The simulated robot: MuJoCo stepping at its timestep with the joint servo in the loop.

``Simulation.step_until(t)`` runs physics steps (1 kHz by default), each one taking the servo's
torque for the measured joint state. A push is an external force on the base applied for a
while (impulse = force x duration). A fall is the base dropping below ``fall_height`` above the
floor: with only the feet colliding, a fallen robot sinks through the floor instead of lying on
it, so base height is the reliable sign.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from lipm_common.sides import Side

from .model import SimModel
from .sensors import FootWrench, GroundTruth, ImuReading, ground_truth, read_foot_wrench, read_imu
from .servo import JointCommand, JointServo


@dataclass(frozen=True)
class Push:
    start: float
    duration: float
    force: np.ndarray  # world [N]


class Simulation:
    """One robot on one floor."""

    def __init__(self, sm: SimModel, servo: JointServo, fall_height: float) -> None:
        self.sm = sm
        self.data = mujoco.MjData(sm.model)
        self.servo = servo
        self.fall_height = fall_height
        self._pushes: list[Push] = []
        self._index = {name: i for i, name in enumerate(sm.joint_names)}
        # indices of the actuated joints' positions and velocities (slices where consecutive:
        # views of the data instead of copies)
        self._q, self._v = _indices(sm.qpos_adr), _indices(sm.dof_adr)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def order(self, names: list[str] | tuple[str, ...]) -> np.ndarray:
        """Simulator joint index of each name (``KeyError`` names an unknown joint)."""
        return np.array([self._index[n] for n in names], dtype=int)

    def reset(
        self,
        base_position: np.ndarray,
        base_orientation_xyzw: np.ndarray,
        joint_q: np.ndarray,
        t: float = 0.0,
    ) -> None:
        """Place the robot at rest (joints in simulator order), the servo holding ``joint_q``."""
        d, sm = self.data, self.sm
        mujoco.mj_resetData(sm.model, d)
        d.time = t
        x, y, z, w = base_orientation_xyzw
        d.qpos[0:3] = base_position
        d.qpos[3:7] = (w, x, y, z)
        d.qpos[sm.qpos_adr] = joint_q
        mujoco.mj_forward(sm.model, d)
        self.servo.hold(joint_q)

    def joint_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Measured positions, velocities and applied torques, simulator order."""
        d, sm = self.data, self.sm
        return d.qpos[sm.qpos_adr].copy(), d.qvel[sm.dof_adr].copy(), d.ctrl.copy()

    def command(self, cmd: JointCommand) -> None:
        self.servo.command(cmd)

    def push(self, push: Push) -> None:
        self._pushes.append(push)

    def step_until(self, t: float) -> None:
        """Advance the physics to time ``t`` (whole timesteps)."""
        d, sm = self.data, self.sm
        m = sm.model
        root = sm.root_body
        half_step = 0.5 * m.opt.timestep
        ctrl, qpos, qvel = d.ctrl, d.qpos, d.qvel  # arrays on the data's own memory
        q, v = self._q, self._v
        torque, step = self.servo.torque, mujoco.mj_step
        while d.time + half_step < t:
            torque(d.time, qpos[q], qvel[v], out=ctrl)
            if self._pushes:  # without any, the applied force stays the zero of mj_resetData
                d.xfrc_applied[root, :3] = sum(
                    (p.force for p in self._pushes if p.start <= d.time < p.start + p.duration),
                    np.zeros(3),
                )
            step(m, d)

    def imu(self) -> ImuReading:
        return read_imu(self.sm, self.data)

    def foot_wrench(self, side: Side) -> FootWrench:
        return read_foot_wrench(self.sm, self.data, side)

    def truth(self, feet: bool = True) -> GroundTruth:
        """The ground truth (``feet=False``: without the per-foot contacts)."""
        return ground_truth(self.sm, self.data, feet)

    def base_height(self) -> float:
        """Height of the base above the floor plane, along its normal."""
        sm = self.sm
        floor = self.data.geom_xpos[sm.floor_geom]
        return float((self.data.xpos[sm.root_body] - floor) @ sm.floor_normal)

    def fallen(self) -> bool:
        return self.base_height() < self.fall_height


def _indices(address: np.ndarray) -> slice | np.ndarray:
    """``address`` as an index: a slice when its entries run on consecutively."""
    start = int(address[0]) if address.size else 0
    if np.array_equal(address, np.arange(start, start + address.size)):
        return slice(start, start + address.size)
    return address
