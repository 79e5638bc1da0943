"""The stabilizer core: IK consistency, limits, feed-forward torques, feedback loops."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from stabilizer_walks import (
    DT,
    GRAVITY,
    Step,
    SyntheticWalk,
    paper_experiment_targets,
    paper_like_steps,
)

from lipm_common.sides import Side, Support
from lipm_stabilizer.feedforward import FeedForward, left_share
from lipm_stabilizer.params import SPECS, StabilizerParams
from lipm_stabilizer.stabilizer import Output, Stabilizer
from lipm_stabilizer.stepping import StepAdjustment, capture_point_error
from lipm_stabilizer.walk_target import Target

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[2]
IMU = "imu_link"
UP = np.array([0.0, 0.0, GRAVITY])  # an IMU at rest measures the specific force, 1 g up


def make(**values: object) -> Stabilizer:
    return Stabilizer(StabilizerParams.from_values(values))


def full_q(out: Output) -> np.ndarray:
    return np.concatenate([out.base_position, out.base_orientation, out.q])


WALKS = {
    "synthetic": lambda: SyntheticWalk(paper_like_steps()).targets(),
    "paper": paper_experiment_targets,
}


@cache
def walk_run(walk: str = "synthetic") -> tuple[list[Target], list[Output], Stabilizer]:
    """A walk through a stabilizer without sensors: the synthetic paper-like walk, or the
    paper's experiment from the walk generator core."""
    targets = WALKS[walk]()
    stab = make()
    return targets, [stab.update(t) for t in targets], stab


def _pose_errors(model: pin.Model, data: pin.Data, fid: int, pos, quat) -> tuple[float, float]:
    oMf = data.oMf[fid]
    x, y, z, w = quat
    rot = pin.Quaternion(w, x, y, z).toRotationMatrix()
    return (
        float(np.linalg.norm(oMf.translation - pos)),
        float(np.linalg.norm(pin.log3(oMf.rotation.T @ rot))),
    )


# ---- model ----------------------------------------------------------------------------------
def test_talos_model_half_sitting_on_the_ground() -> None:
    r = make().robot
    assert r.mass == pytest.approx(90.27, abs=0.01)
    data = r.full.createData()
    pin.framesForwardKinematics(r.full, data, r.q_ref_full)
    left, right = (data.oMf[f].translation for f in (r.left_frame_full, r.right_frame_full))
    assert left[2] == pytest.approx(0.0, abs=1e-6) and right[2] == pytest.approx(0.0, abs=1e-6)
    assert np.linalg.norm(left - right) == pytest.approx(0.17, abs=1e-3)
    assert pin.centerOfMass(r.full, data, r.q_ref_full)[2] == pytest.approx(0.877, abs=1e-3)
    assert len(r.joint_names) == r.full.nv - 6 == 32


def test_other_robot_from_explicit_paths(tmp_path: Path) -> None:
    """Any biped URDF works from urdf_path/srdf_path and the foot frame names."""
    base = make().robot
    from lipm_stabilizer.robot_model import resolve_robot_files

    urdf, srdf = resolve_robot_files("talos", "", "")
    stab = make(
        urdf_path=str(urdf),
        srdf_path=str(srdf),
        left_foot_frame="leg_left_6_link",
        right_foot_frame="leg_right_6_link",
    )
    assert stab.robot.joint_names == base.joint_names
    with pytest.raises(ValueError, match="six"):
        make(urdf_path=str(urdf), srdf_path=str(srdf), left_foot_frame="arm_left_7_link")


@pytest.mark.parametrize(
    ("values", "reason"),
    [
        ({"srdf_path": "/x.srdf"}, "only used with urdf_path"),
        ({"urdf_path": "/x.urdf"}, "needs srdf_path"),
        ({"left_foot_frame": "right_sole_link"}, "must differ"),
        ({"sensor_timeout": 0.001}, "at least one tick"),
        ({"ik_tolerance": 0.002}, "below ik_unreachable_threshold"),
        ({"inclination_gain": -1.0}, ">= 0.0"),
        ({"bogus": 1}, "unknown parameter"),
    ],
)
def test_invalid_parameters_are_refused(values: dict, reason: str) -> None:
    with pytest.raises(ValueError, match=reason):
        StabilizerParams.from_values(values)


def test_params_file_matches_specs() -> None:
    yaml = pytest.importorskip("yaml")
    path = REPO / "src/lipm_stabilizer/config/stabilizer.yaml"
    values = yaml.safe_load(path.read_text())["stabilizer"]["ros__parameters"]
    assert values == {s.name: s.default for s in SPECS}
    StabilizerParams.from_values(values)


# ---- inverse kinematics over a walk ---------------------------------------------------------
@pytest.mark.parametrize("walk", ["synthetic", "paper"])
def test_fk_of_published_posture_reproduces_targets(walk: str) -> None:
    targets, outputs, stab = walk_run(walk)
    m = stab.robot.full
    data = m.createData()
    worst = np.zeros(3)
    for t, out in zip(targets, outputs, strict=True):
        q = full_q(out)
        pin.framesForwardKinematics(m, data, q)
        for fid, (pos, quat) in (
            (stab.robot.left_frame_full, t.left_foot),
            (stab.robot.right_frame_full, t.right_foot),
        ):
            dp, dr = _pose_errors(m, data, fid, pos, quat)
            worst[:2] = np.maximum(worst[:2], (dp, dr))
        worst[2] = max(worst[2], np.linalg.norm(pin.centerOfMass(m, data, q) - t.com))
        assert not out.diagnostics["unreachable"]
    assert worst[0] < 1e-3 and worst[1] < 0.01 and worst[2] < 1e-3, worst
    assert out.joint_names == [m.names[j] for j in range(2, m.njoints)]


def test_velocities_agree_with_finite_differences_and_limits_hold() -> None:
    targets, outputs, stab = walk_run()
    m = stab.robot.full
    data = m.createData()
    lo, hi = m.lowerPositionLimit[7:], m.upperPositionLimit[7:]
    vmax = m.velocityLimit[6:]
    for k in range(1, len(outputs)):
        prev, out = outputs[k - 1], outputs[k]
        fd = pin.difference(m, full_q(prev), full_q(out)) / DT
        assert np.allclose(out.v, fd[6:], atol=1e-9)
        assert np.all(np.abs(out.v) <= vmax + 1e-9)
        assert np.all(out.q >= lo) and np.all(out.q <= hi)
        if k % 10 == 0:  # whole-body CoM velocity follows the plan's
            pin.centerOfMass(m, data, full_q(out), fd)
            assert np.linalg.norm(data.vcom[0] - targets[k].com_velocity) < 0.02


def test_unreachable_stride_is_finite_bounded_and_flagged() -> None:
    walk = SyntheticWalk([Step(0.6, 0.0)] * 3)
    stab = make()
    m = stab.robot.full
    vmax = m.velocityLimit[6:]
    flagged = 0
    prev = None
    for t in walk.targets():
        out = stab.update(t)
        for arr in (out.q, out.v, out.tau, out.base_position, out.base_orientation):
            assert np.all(np.isfinite(arr))
        assert np.all(out.q >= m.lowerPositionLimit[7:]) and np.all(
            out.q <= m.upperPositionLimit[7:]
        )
        if prev is not None:
            assert np.all(np.abs(out.q - prev.q) <= vmax * DT + 1e-9)
        flagged += out.diagnostics["unreachable"]
        prev = out
    assert flagged > 0
    assert stab.unreachable_ticks == flagged


def test_target_jump_is_rate_limited() -> None:
    walk = SyntheticWalk([])
    stab = make()
    t0 = walk.target(0.0)
    first = stab.update(t0)
    far = t0._replace(stamp=DT, com=t0.com + np.array([0.0, 0.0, -0.2]))
    out = stab.update(far)
    assert np.all(np.abs(out.q - first.q) <= stab.robot.full.velocityLimit[6:] * DT + 1e-12)
    assert out.diagnostics["velocity_limited"]


def test_compiled_kernels_refuse_models_and_settings_they_cannot_use() -> None:
    """The compiled IK reads q[7:] and v[6:] as the same joints (a free flyer, then 1-DoF
    joints) and indexes frames by id: anything else is a ValueError, never a solve out of
    bounds."""
    from lipm_stabilizer import _native

    ball = pin.Model()
    root = ball.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root")
    ball.addJoint(root, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    robot = make().robot
    m = robot.reduced
    settings = (1e-3, 1e-6, 1e-2, 1, 10)
    good = (robot.left_frame_reduced, robot.right_frame_reduced, robot.q_ref_reduced, np.ones(m.nv),
            np.ones(18))
    _native.WholeBodyIK(m, m.createData(), *good, *settings)
    with pytest.raises(ValueError, match="1-DoF"):
        _native.WholeBodyIK(ball, ball.createData(), 0, 0, pin.neutral(ball), np.ones(ball.nv),
                            np.ones(18), *settings)
    with pytest.raises(ValueError, match="mis-sized"):
        _native.WholeBodyIK(m, m.createData(), *good[:4], np.ones(17), *settings)
    with pytest.raises(ValueError, match="foot frame"):
        _native.WholeBodyIK(m, m.createData(), len(m.frames), *good[1:], *settings)
    full = robot.full
    with pytest.raises(ValueError, match="effort limit"):
        _native.FeedForward(full, full.createData(), robot.left_frame_full,
                            robot.right_frame_full, np.ones(3))
    with pytest.raises(ValueError, match="foot frame"):
        _native.FeedForward(full, full.createData(), len(full.frames), robot.right_frame_full,
                            np.ones(full.nv - 6))


# ---- feed-forward torques -------------------------------------------------------------------
def test_static_double_support_balances_gravity() -> None:
    stab = make()
    r = stab.robot
    m, data = r.full, r.full.createData()
    t0 = SyntheticWalk([]).target(0.0)
    out = stab.update(t0)
    q = full_q(out)
    pin.framesForwardKinematics(m, data, q)
    left, right = (data.oMf[f].translation for f in (r.left_frame_full, r.right_frame_full))
    zmp = t0.zmp
    share = left_share(zmp, left, right)
    weight = np.array([0.0, 0.0, r.mass * GRAVITY])
    offset = zmp - (share * left + (1 - share) * right)
    tau = pin.computeGeneralizedGravity(m, data, q).copy()
    total = np.zeros(3)
    for fid, s in ((r.left_frame_full, share), (r.right_frame_full, 1 - share)):
        f = s * weight
        total += f
        J = pin.computeFrameJacobian(m, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        tau -= J.T @ np.concatenate([f, np.cross(offset, f)])
    assert np.allclose(total, weight, atol=1e-9)
    assert np.allclose(out.tau, tau[6:], atol=1e-9)
    assert out.diagnostics["effort_clipped"] == 0


@pytest.mark.parametrize("walk", ["synthetic", "paper"])
def test_walk_torques_finite_and_within_effort_limits(walk: str) -> None:
    _, outputs, _ = walk_run(walk)
    worst = max(o.diagnostics["worst_effort_ratio"] for o in outputs)
    assert all(np.all(np.isfinite(o.tau)) for o in outputs)
    print(f"worst feed-forward torque / URDF effort limit over the walk: {worst:.3f}")
    assert worst <= 1.0


def test_feedforward_satisfies_the_floating_base_dynamics_on_the_paper_walk() -> None:
    """The LIPM wrench at the reference ZMP does not balance the whole body's motion (the
    first guess leaves a base residual); the corrected wrenches do, in all 6 + n rows, so the
    torques realise the planned motion (in simulation the uncorrected ones made the robot lean
    2 deg per step and fall on the paper walk)."""
    targets, outputs, stab = walk_run("paper")
    r = stab.robot
    m, data = r.full, r.full.createData()
    ff = FeedForward(r)
    first_guess = []
    for k in range(2, len(outputs), 25):
        qs = [full_q(o) for o in outputs[k - 2 : k + 1]]
        v = pin.difference(m, qs[1], qs[2]) / DT
        a = (v - pin.difference(m, qs[0], qs[1]) / DT) / DT
        t = targets[k]
        res = ff.compute(qs[2], v, a, t.support, t.zmp, t.com_acceleration)
        assert res.effort_clipped == 0
        generalized = np.concatenate([np.zeros(6), res.tau])
        pin.computeJointJacobians(m, data, qs[2])
        feet = ((r.left_frame_full, res.left_wrench), (r.right_frame_full, res.right_wrench))
        for fid, w in feet:
            generalized += pin.getFrameJacobian(m, data, fid, pin.LOCAL_WORLD_ALIGNED).T @ w
        assert np.allclose(pin.rnea(m, data, qs[2], v, a), generalized, atol=1e-6)
        first_guess.append(res.base_residual)
    assert max(first_guess) > 10.0  # [N, N m]: what the correction removes


# ---- feedback -------------------------------------------------------------------------------
def stand_with_zmp_disturbance(stab: Stabilizer, disturbance: np.ndarray, seconds: float):
    """Closed loop with the cart-table: the plant's CoM is the stabilizer's output CoM, its ZMP
    p = c - c_ddot / omega^2 + disturbance, fed back as the two sole wrenches."""
    r = stab.robot
    m, data = r.full, r.full.createData()
    walk = SyntheticWalk([])
    coms, errors = [], []
    for k in range(round(seconds / DT)):
        t = walk.target(k * DT)
        out = stab.update(t)
        q = full_q(out)
        coms.append(pin.centerOfMass(m, data, q).copy())
        acc = (coms[-1] - 2 * coms[-2] + coms[-3]) / DT**2 if k >= 2 else np.zeros(3)
        p = coms[-1] - acc * (t.com[2] - t.zmp[2]) / GRAVITY + disturbance
        p[2] = 0.0
        errors.append((p - t.zmp)[:2])
        pin.framesForwardKinematics(m, data, q)
        soles = {Side.LEFT: data.oMf[r.left_frame_full], Side.RIGHT: data.oMf[r.right_frame_full]}
        left, right = soles[Side.LEFT].translation, soles[Side.RIGHT].translation
        share = left_share(p, left, right)
        offset = p - (share * left + (1 - share) * right)
        for side, s in ((Side.LEFT, share), (Side.RIGHT, 1 - share)):
            f = np.array([0.0, 0.0, s * r.mass * GRAVITY])
            rot = soles[side].rotation
            assert stab.set_wrench(
                side, t.stamp, f"{side.label}_sole_link", rot.T @ f, rot.T @ np.cross(offset, f)
            )
    return np.array(errors)


ZMP_DISTURBANCE = np.array([0.02, -0.01, 0.0])
ZMP_SECONDS = 12.0


@cache
def _zmp_errors_without_feedback() -> np.ndarray:
    return stand_with_zmp_disturbance(
        make(zmp_feedback_frequency=0.0), ZMP_DISTURBANCE, ZMP_SECONDS
    )


@pytest.mark.parametrize(
    "gains",
    [
        {},
        {"zmp_feedback_frequency": 0.5},
        {"zmp_feedback_frequency": 3.0},
        {"zmp_feedback_damping": 0.7},
        {"zmp_feedback_leak": 0.0},
        {"zmp_feedback_time_constant": 0.2},
    ],
)
def test_zmp_feedback_halves_a_constant_zmp_error_and_is_stable(gains: dict) -> None:
    """A constant ZMP offset the tilt does not show (a CoM model error, no IMU): after the
    ZMP estimate (time constant T) and the offset's poles have settled, the torso offset has
    removed most of it."""
    off = _zmp_errors_without_feedback()
    on = stand_with_zmp_disturbance(make(**gains), ZMP_DISTURBANCE, ZMP_SECONDS)
    steady_off = np.abs(off[-200:]).mean(axis=0)
    steady_on = np.abs(on[-200:]).mean(axis=0)
    assert np.all(steady_on <= 0.5 * steady_off), (steady_on, steady_off)
    n = len(on)
    swing_mid = np.ptp(on[n // 2 : n // 2 + 200], axis=0)
    swing_end = np.ptp(on[-200:], axis=0)
    assert np.all(swing_end <= swing_mid + 1e-6)  # no growing oscillation


def _imu_quat(stab: Stabilizer, base_rotation: np.ndarray) -> np.ndarray:
    """Orientation the IMU would report for the base at ``base_rotation``."""
    return pin.Quaternion(base_rotation @ stab._imu_to_base.T).coeffs()


def test_imu_tilt_produces_an_opposing_correction() -> None:
    walk = SyntheticWalk([])
    plain, tilted = make(), make()
    r = plain.robot
    lean = pin.exp3(np.array([0.0, 0.05, 0.0]))  # leaning forward (about +y)
    for k in range(60):
        t = walk.target(k * DT)
        assert tilted.set_imu(t.stamp, IMU, _imu_quat(tilted, lean), np.zeros(3), UP)
        ref, out = plain.update(t), tilted.update(t)
    m, data = r.full, r.full.createData()
    rel = []
    for o in (ref, out):
        pin.framesForwardKinematics(m, data, full_q(o))
        rel.append(data.oMf[r.left_frame_full].rotation.T @ data.oMi[1].rotation)
    correction = pin.log3(rel[0].T @ rel[1])  # body relative to the sole, vs no feedback
    theta = out.diagnostics["inclination_correction"]
    assert theta[1] > 0.01 and correction[1] < -0.01  # the legs lean the body back
    assert abs(theta[1]) <= plain.params.inclination_limit
    # the lean puts the CoM ahead of the commanded one: the torso offset moves back
    offset = out.diagnostics["com_offset"]
    assert offset[0] < -1e-4 and abs(offset[1]) < 1e-9


def test_no_sensors_is_pure_ik_and_stale_sensors_fade_out() -> None:
    targets, outputs, _ = walk_run()
    zero_gain = make(inclination_gain=0.0, zmp_feedback_frequency=0.0)
    short = targets[:400]
    for t, ref in zip(short, outputs, strict=False):
        out = zero_gain.update(t)
        assert np.max(np.abs(out.q - ref.q)) <= 1e-12
        assert np.max(np.abs(out.tau - ref.tau)) <= 1e-9
    # IMU and wrenches for 0.5 s, then 9.5 s of silence: the corrections relax back smoothly
    # (the torso offset with the ZMP estimate's time constant, 2 s)
    stab = make()
    lean = pin.exp3(np.array([0.03, 0.03, 0.0]))
    offsets = []
    stand = SyntheticWalk([])
    for k in range(2000):
        t = stand.target(k * DT)
        if k < 100:
            stab.set_imu(t.stamp, IMU, _imu_quat(stab, lean), np.zeros(3), UP)
            f = np.array([0.0, 0.0, 400.0])
            stab.set_wrench(Side.LEFT, t.stamp, "left_sole_link", f, np.array([0.0, -20.0, 0.0]))
            stab.set_wrench(Side.RIGHT, t.stamp, "right_sole_link", f, np.array([0.0, -20.0, 0.0]))
        d = stab.update(t).diagnostics
        offsets.append(np.concatenate([d["inclination_correction"], d["com_offset"]]))
    offsets = np.array(offsets)
    assert np.abs(offsets[99]).max() > 1e-3
    assert np.abs(offsets[-1]).max() < 0.1 * np.abs(offsets).max()
    assert np.abs(np.diff(offsets, axis=0)).max() < 0.01  # no jumps


@pytest.mark.parametrize(
    ("call", "expected"),
    [
        (lambda s: s.set_wrench(Side.LEFT, 0.0, "left_sole_link", [np.nan, 0, 0], [0] * 3), False),
        (lambda s: s.set_wrench(Side.LEFT, 0.0, "right_sole_link", [0, 0, 500], [0, 0, 0]), False),
        (lambda s: s.set_wrench(Side.LEFT, 0.0, "no_such_frame", [0, 0, 500], [0, 0, 0]), False),
        (lambda s: s.set_wrench("middle", 0.0, "left_sole_link", [0, 0, 500], [0, 0, 0]), False),
        (lambda s: s.set_wrench(Side.LEFT, 0.0, "leg_left_6_link", [0, 0, 500], [0, 0, 0]), True),
        (lambda s: s.set_imu(0.0, IMU, [0, 0, 0, 2.0], [0, 0, 0], UP), False),
        (lambda s: s.set_imu(0.0, IMU, [0, 0, 0, 1.0], [np.inf, 0, 0], UP), False),
        (lambda s: s.set_imu(0.0, IMU, [0, 0, 0, 1.0], [0, 0], UP), False),
    ],
)
def test_bad_sensor_data_is_rejected_and_counted(call, expected: bool) -> None:
    stab = make()
    assert call(stab) is expected
    out = stab.update(SyntheticWalk([]).target(0.0))
    rejected = out.diagnostics["rejected_imu"] + out.diagnostics["rejected_wrench"]
    assert rejected == (0 if expected else 1)
    assert np.all(np.isfinite(out.q)) and np.all(np.isfinite(out.tau))


def test_measured_zmp_from_foot_wrenches() -> None:
    """A known CoP under each foot gives the force-weighted ZMP, in single and double support."""
    stab = make()
    t = SyntheticWalk([]).target(0.0)
    first = stab.update(t)
    f = np.array([0.0, 0.0, 450.0])
    # CoP 2 cm ahead of the left sole origin, 1 cm behind the right one: torque = r x f
    stab.set_wrench(Side.LEFT, DT, "left_sole_link", f, np.cross([0.02, 0.0, 0.0], f))
    stab.set_wrench(Side.RIGHT, DT, "right_sole_link", f, np.cross([-0.01, 0.0, 0.0], f))
    out = stab.update(t._replace(stamp=DT))
    r = stab.robot
    data = r.full.createData()
    pin.framesForwardKinematics(r.full, data, full_q(first))  # the ZMP uses the last output FK
    soles = [data.oMf[fid].translation for fid in (r.left_frame_full, r.right_frame_full)]
    expected = 0.5 * (soles[0] + soles[1]) + np.array([0.005, 0.0, 0.0])
    assert out.measured_zmp is not None
    assert np.allclose(out.measured_zmp[:2], expected[:2], atol=2e-4)


# ---- push recovery by stepping --------------------------------------------------------------
def test_capture_point_error_signs() -> None:
    h, g = 0.85, 9.81
    omega = np.sqrt(g / h)
    lean_left = capture_point_error(np.array([-0.02, 0.0]), np.array([-0.1, 0.0]), h, g)
    assert lean_left[1] == pytest.approx(h * (0.02 + 0.1 / omega)) and lean_left[0] == 0.0
    forward = capture_point_error(np.array([0.0, 0.03]), np.zeros(2), h, g)
    assert forward[0] == pytest.approx(h * 0.03) and forward[1] == 0.0


def _swing_left(law: StepAdjustment, tilt_x: float, seconds: float, yaw: float = 0.0,
                loaded: bool = False, tilt_y: float = 0.0) -> list[np.ndarray]:
    """Right support (the left foot swings) with the body leaning by (tilt_x, tilt_y)."""
    path = []
    for _ in range(round(seconds / DT)):
        offsets = law.update(Support.RIGHT, np.array([tilt_x, tilt_y]), np.zeros(2), 0.85, yaw,
                             {Side.LEFT: loaded, Side.RIGHT: True}, DT)
        path.append(offsets[Side.LEFT].copy())
        assert not offsets[Side.RIGHT].any()  # the support foot never moves
    return path


def test_swing_foot_steps_out_toward_the_capture_point_bounded_and_never_inward() -> None:
    gain, deadband, limit = 1.5, 0.02, 0.12
    law = StepAdjustment(gain, deadband, limit, 20.0, 9.81)
    # leaning 3 deg toward +y: e_y = 0.85 * 0.052 = 44 mm, goal 1.5 (44 - 20) mm outward (+y)
    path = np.array(_swing_left(law, -np.radians(3.0), 0.6))
    goal = gain * (0.85 * np.radians(3.0) - deadband)
    assert path[-1] == pytest.approx([0.0, goal], abs=1e-3)
    assert np.all(np.diff(path[:, 1]) >= -1e-12)  # critically damped: no overshoot
    assert np.abs(np.diff(path[:, 1])).max() < 0.02 * 20.0 * DT * 2  # starts at rest, smooth
    # a huge lean: bounded by the limit
    path = np.array(_swing_left(law, -0.3, 1.0))
    assert np.linalg.norm(path, axis=1).max() <= limit + 1e-9
    # leaning toward the support foot (-y): the left foot is never put inward; it goes back
    path = np.array(_swing_left(law, 0.3, 1.0))
    assert np.all(path[:, 1] >= -1e-12) and abs(path[-1, 1]) < 1e-3
    # inside the dead zone nothing moves
    quiet = StepAdjustment(gain, deadband, limit, 20.0, 9.81)
    assert not np.any(_swing_left(quiet, -0.01, 0.5))
    # outward is the support foot's lateral axis: a support sole turned by 90 deg (facing +y,
    # its left is -x): a lean toward +y is now sagittal and moves nothing, one toward -x does
    turned = StepAdjustment(gain, deadband, limit, 20.0, 9.81)
    assert not np.any(_swing_left(turned, -0.3, 0.5, yaw=np.pi / 2))
    path = np.array(_swing_left(turned, 0.0, 1.0, yaw=np.pi / 2, tilt_y=-0.3))
    assert path[-1] == pytest.approx([-limit, 0.0], abs=1e-3)


def test_landing_offset_is_held_in_contact_and_blended_out_in_the_next_swing() -> None:
    law = StepAdjustment(1.5, 0.02, 0.12, 20.0, 9.81)
    landed = _swing_left(law, -0.1, 0.6)[-1]
    assert landed[1] > 0.05
    # touch-down (measured load) and the left foot's support phase: held exactly
    held = _swing_left(law, -0.1, 0.2, loaded=True)
    for _ in range(100):
        law.update(Support.LEFT, np.zeros(2), np.zeros(2), 0.85, 0.0, {Side.LEFT: True}, DT)
    assert np.array_equal(held[-1], landed) and np.array_equal(law.offset[Side.LEFT], landed)
    # the next swing, upright again: back to the planned foothold
    back = np.array(_swing_left(law, 0.0, 0.7))
    assert np.linalg.norm(back[-1]) < 1e-3 and np.abs(np.diff(back[:, 1])).max() < 0.01


def test_stabilizer_moves_the_swing_sole_out_and_the_walk_with_it() -> None:
    """A lean toward the swing foot's side during its swing, in the full stabilizer: the swing
    sole target moves outward by the landing offset, the support sole stays put, the CoM
    target moves by its share; no sensors: no offset (pure IK)."""
    walk = SyntheticWalk(paper_like_steps())
    stab, plain = make(), make()
    r = stab.robot
    m, data = r.full, r.full.createData()
    lean = pin.exp3(np.array([-0.05, 0.0, 0.0]))  # toward +y
    seen = False
    for k in range(round(2.4 / DT)):
        t = walk.target(k * DT)
        if t.support != Support.DOUBLE:
            sign = t.support.swing.sign
            # lean toward the swinging foot's side
            tilt = pin.exp3(np.array([-0.05 * sign, 0.0, 0.0]))
        else:
            tilt = lean
        stab.set_imu(t.stamp, IMU, _imu_quat(stab, tilt), np.zeros(3), UP)
        out, ref = stab.update(t), plain.update(t)
        assert not ref.diagnostics["step_offset_left"].any()
        if t.support == Support.RIGHT and t.left_foot[0][2] > 0.02:  # the left foot in the air
            offset = out.diagnostics["step_offset_left"]
            pin.framesForwardKinematics(m, data, full_q(out))
            sole = data.oMf[r.left_frame_full].translation
            assert np.allclose(sole[:2], t.left_foot[0][:2] + offset, atol=2e-3)
            assert offset[1] >= 0.0 and np.linalg.norm(offset) <= stab.params.step_adjust_limit
            seen = seen or offset[1] > 0.01
    assert seen


# ---- odometry -------------------------------------------------------------------------------
def test_base_velocity_is_the_base_motion_since_the_last_output() -> None:
    """The odometry twist (base frame) integrates the published base poses: exp6(v dt) takes
    each base pose to the next, and its linear part, turned into odom, is the finite
    difference of the positions to second order in dt."""
    targets, outputs, _ = walk_run("paper")
    worst_twist = worst_position = 0.0
    for prev, cur, t0, t1 in zip(outputs, outputs[1:], targets, targets[1:], strict=False):
        dt = t1.stamp - t0.stamp
        m0, m1 = (pin.XYZQUATToSE3(np.r_[o.base_position, o.base_orientation])
                  for o in (prev, cur))
        moved = m0 * pin.exp6(pin.Motion(cur.base_velocity * dt))
        worst_twist = max(worst_twist, np.abs(pin.log6(moved.actInv(m1)).vector).max())
        world = m0.rotation @ cur.base_velocity[:3]
        finite = (cur.base_position - prev.base_position) / dt
        worst_position = max(worst_position, np.abs(world - finite).max())
    assert worst_twist < 1e-12
    assert 0.0 < worst_position < 2e-3  # m/s: the base does move, and turns and lurches
