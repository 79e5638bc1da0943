"""The simulator core: the MuJoCo model agrees with the stabilizer's Pinocchio model, the
sensors read out in the stabilizer's conventions, the servo interpolates, and the closed loop
walks (4 steps, must not fall)."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from lipm_common.sides import SIDES, Side
from lipm_sim.closed_loop import build_loop
from lipm_sim.experiments import simulate, straight_walk
from lipm_sim.params import SPECS, SimParams
from lipm_sim.robot import make_simulation
from lipm_sim.sensors import cross
from lipm_sim.servo import JointCommand, JointServo
from lipm_stabilizer.params import StabilizerParams
from lipm_stabilizer.stabilizer import Stabilizer
from lipm_stabilizer.walk_target import Target
from lipm_walk_gen.params import WalkParams

pytestmark = pytest.mark.sim

REPO = Path(__file__).resolve().parents[2]


@cache
def stabilizer() -> Stabilizer:
    return Stabilizer(StabilizerParams.from_values({}))


def test_model_matches_the_stabilizers_pinocchio_model() -> None:
    sim, robot = make_simulation(SimParams.defaults()), stabilizer().robot
    sm = sim.sm
    assert set(sm.joint_names) == set(robot.joint_names) and len(sm.joint_names) == 32
    assert sm.mass == pytest.approx(robot.mass, abs=1e-6)
    assert sm.leg.sum() == 12 and all(n.startswith("leg_") for n, leg in
                                      zip(sm.joint_names, sm.leg, strict=True) if leg)
    # same posture in both: CoM, soles and IMU frame coincide
    q = robot.q_ref_full
    index = sim.order(robot.joint_names)
    joints = np.zeros(len(sm.joint_names))
    joints[index] = q[7:]
    sim.reset(q[:3], q[3:7], joints)
    m, d = robot.full, robot.full.createData()
    pin.framesForwardKinematics(m, d, q)
    assert np.allclose(sim.data.subtree_com[sm.root_body], pin.centerOfMass(m, d, q), atol=1e-9)
    for side, fid in ((Side.LEFT, robot.left_frame_full), (Side.RIGHT, robot.right_frame_full)):
        sole = sim.data.xpos[sm.feet[side].sole]
        assert np.allclose(sole, d.oMf[fid].translation, atol=1e-9)
    imu = pin.Quaternion(d.oMf[robot.frame_id("imu_link")].rotation).coeffs()
    assert abs(abs(float(imu @ sim.imu().orientation)) - 1.0) < 1e-9
    # the soles stand on the floor: the foot boxes' undersides are sole_clearance below them
    assert sm.sole_clearance == pytest.approx(0.003, abs=1e-9)


def test_standing_sensors_read_out_in_the_stabilizers_conventions() -> None:
    loop = build_loop(
        WalkParams.defaults(), stabilizer().params, SimParams.defaults(), feedback=True
    )
    loop.run([], 1.0)
    sim, stab = loop.sim, loop.stab
    gravity = -float(sim.sm.model.opt.gravity[2])
    total = sum(sim.foot_wrench(s).force[2] for s in SIDES)
    assert total == pytest.approx(sim.sm.mass * gravity, rel=0.01)  # ground reaction, sole frames
    truth = sim.truth()
    for side in SIDES:
        sole_rot = truth.feet[side].sole_rotation
        assert np.allclose(sole_rot @ sim.foot_wrench(side).force, truth.feet[side].force,
                           atol=2.0)
    loop._sense()
    measured = stab.update(Target.of_sample(loop.gen.sample(1.0))).measured_zmp
    assert measured is not None
    assert np.linalg.norm((measured - truth.zmp)[:2]) < 0.003
    imu = sim.imu()
    assert imu.linear_acceleration @ imu.linear_acceleration == pytest.approx(gravity**2, rel=0.01)
    assert np.linalg.norm(imu.angular_velocity) < 0.01


def _servo(extrapolation: float = 0.01, blend: float = 0.0) -> JointServo:
    return JointServo(np.full(2, 100.0), np.full(2, 10.0), np.full(2, 50.0), extrapolation, blend)


def _cmd(t: float, q: float, v: float = 0.0, tau: float = 0.0) -> JointCommand:
    return JointCommand(t, np.full(2, q), np.full(2, v), np.full(2, tau))


def test_servo_interpolates_extrapolates_then_holds_and_clips() -> None:
    servo = _servo()
    servo.hold(np.full(2, 0.5))
    assert np.allclose(servo.targets(0.0)[0], 0.5)  # before any command
    servo.command(_cmd(0.0, 0.0))
    servo.command(_cmd(0.005, 1.0, v=2.0, tau=3.0))
    q, v, tau = servo.targets(0.002)
    assert np.allclose(q, 0.4) and np.allclose(v, 0.8) and np.allclose(tau, 1.2)
    assert np.allclose(servo.targets(0.01)[0], 1.01)  # on at the last velocity
    q, v, _ = servo.targets(1.0)  # then holds
    assert np.allclose(q, 1.02) and np.allclose(v, 0.0)
    servo.command(_cmd(0.004, 9.0))  # older than the newest: ignored
    assert np.allclose(servo.targets(0.005)[0], 1.0)
    servo.command(_cmd(0.005, 1.5, v=2.0, tau=3.0))  # same instant (a burst): the newest wins
    assert np.allclose(servo.targets(0.005)[0], 1.5)
    assert np.allclose(servo.targets(0.0025)[0], 0.75)  # still interpolated from the previous
    servo.command(_cmd(0.005, 1.0, v=2.0, tau=3.0))
    tau = servo.torque(0.005, np.full(2, -1.0), np.zeros(2))
    assert np.allclose(tau, 50.0)  # 100 * 2 + 10 * 2 + 3, clipped to the effort limit


def test_servo_blends_from_the_held_posture_when_commands_start() -> None:
    servo = _servo(blend=1.0)
    servo.hold(np.zeros(2))
    servo.command(_cmd(2.0, 1.0))
    assert np.allclose(servo.targets(2.0)[0], 0.0)
    assert np.allclose(servo.targets(2.5)[0], 0.5)
    assert np.allclose(servo.targets(3.0)[0], 1.0)


def test_servo_torque_is_the_servo_law_of_its_targets_bit_for_bit() -> None:
    """The per-step path (buffers, written into the simulator's ctrl) computes what the law
    says, in every phase: blend, interpolation, extrapolation, hold."""
    rng = np.random.default_rng(7)
    n = 6
    servo = JointServo(rng.uniform(0, 3000, n), rng.uniform(0, 100, n), np.full(n, 40.0),
                       0.01, 0.05)
    servo.hold(rng.normal(size=n))
    out = np.zeros(n)
    for k in range(200):
        t = 0.001 * k
        if k % 5 == 0 and k < 150:
            servo.command(JointCommand(t + 0.003, *(rng.normal(size=n) for _ in range(3))))
        q, v = rng.normal(size=n), rng.normal(size=n)
        q_d, v_d, tau_ff = servo.targets(t)
        law = np.clip(servo.kp * (q_d - q) + servo.kd * (v_d - v) + tau_ff, -40.0, 40.0)
        assert np.array_equal(servo.torque(t, q, v, out=out), law) and np.array_equal(out, law)
        assert np.array_equal(servo.torque(t, q, v), law)


def test_cross_is_numpys() -> None:
    a, b = np.random.default_rng(3).normal(size=(2, 3)) * 1e3
    assert np.array_equal(cross(a, b), np.cross(a, b))


def test_params_file_matches_specs_and_bad_values_are_refused() -> None:
    yaml = pytest.importorskip("yaml")
    path = REPO / "src/lipm_sim/config/simulator.yaml"
    values = yaml.safe_load(path.read_text())["simulator"]["ros__parameters"]
    assert values == {s.name: s.default for s in SPECS}
    with pytest.raises(ValueError, match="real_time_factor"):
        SimParams.from_values({"real_time_factor": 0.0})
    with pytest.raises(ValueError, match="rate"):
        SimParams.from_values({"rate": 1000.0, "timestep": 0.002})


def test_four_simulated_steps_do_not_fall_and_land_where_planned() -> None:
    _, m = simulate(straight_walk(4, 0.15), feedback=True)
    print(m)
    assert not m.fell and m.steps == 4 + 2  # with the stop's capture and closing steps
    assert m.foothold_error < 0.03 and m.slip < 0.01 and m.sole_tilt < np.radians(3.0)
    assert m.com_rms < 0.01 and m.zmp_margin_share >= 0.95
