"""The compiled whole-body tick (``_native.WholeBodyTick``) is an exact replacement of
``Stabilizer._whole_body_plain``: two stabilizers fed the same walk and sensors, one with each,
publish the same outputs, tick by tick, through every branch of the whole-body part (single and
double support, tilted soles, torso offset, push-recovery steps, a resume's blend, a stamp gap)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from stabilizer_walks import DT, GRAVITY, SyntheticWalk, paper_like_steps

from lipm_common.sides import Side, Support
from lipm_stabilizer.params import StabilizerParams
from lipm_stabilizer.stabilizer import Output, Stabilizer, WholeBody

pytestmark = pytest.mark.unit

IMU = "imu_link"
UP = np.array([0.0, 0.0, GRAVITY])
TOLERANCE = 1e-12


class _PlainTick:
    """Stands in for the compiled kernel: the Python definition of the same tick."""

    def __init__(self, stab: Stabilizer) -> None:
        self._stab = stab

    def tick(self, *args: object) -> tuple[object, ...]:
        return tuple(self._stab._whole_body_plain(*args))  # type: ignore[arg-type]


def _sensors(stab: Stabilizer, stamp: float, support: Support, k: int) -> None:
    """A body swaying about both axes and feet pressing off-centre: every feedback law and
    push recovery's stepping act."""
    lean = pin.exp3(np.array([0.06 * np.sin(k / 40.0), 0.04 * np.cos(k / 55.0), 0.0]))
    imu = pin.Quaternion(lean @ stab._imu_to_base.T).coeffs()
    assert stab.set_imu(stamp, IMU, imu, np.array([0.3, -0.2, 0.0]), UP)
    for side, frame in ((Side.LEFT, "left_sole_link"), (Side.RIGHT, "right_sole_link")):
        load = 800.0 if support.carries(side) else 0.0
        force = np.array([5.0, -3.0, load])
        assert stab.set_wrench(side, stamp, frame, force, np.cross([0.03, -0.02, 0.0], force))


def _compare(a: Output, b: Output) -> float:
    worst = 0.0
    for field in ("q", "v", "tau", "base_position", "base_orientation", "base_velocity"):
        worst = max(worst, float(np.max(np.abs(getattr(a, field) - getattr(b, field)))))
    worst = max(worst, abs(a.floor - b.floor))
    assert a.joint_names == b.joint_names and a.fault == b.fault == ""
    for key, value in a.diagnostics.items():
        if isinstance(value, str):
            assert value == b.diagnostics[key], key
        elif key not in ("compute_time", "ik_time"):
            assert np.allclose(value, b.diagnostics[key], rtol=0.0, atol=TOLERANCE), key
    return worst


def test_compiled_whole_body_tick_equals_its_plain_definition() -> None:
    params = StabilizerParams.from_values({})
    compiled, plain = Stabilizer(params), Stabilizer(params)
    plain._whole_body_kernel = _PlainTick(plain)  # type: ignore[assignment]
    walk = SyntheticWalk(paper_like_steps())
    seen = {"tilted": False, "offset": False, "step": False, "blend": False, "double": False}
    worst = 0.0
    for k in range(round(4.0 / DT)):
        stamp = k * DT + (0.5 if k >= 500 else 0.0)  # a gap of 0.5 s: resume by the blend
        target = walk.target(k * DT)._replace(stamp=stamp)
        if k != 500:  # the first target after the gap comes first: sensors then are not ahead
            for stab in (compiled, plain):
                _sensors(stab, stamp, target.support, k)
        a, b = compiled.update(target), plain.update(target)
        worst = max(worst, _compare(a, b))
        d = a.diagnostics
        seen["tilted"] |= bool(np.any(d["inclination_correction"]))
        seen["offset"] |= bool(np.any(d["com_offset"]))
        seen["step"] |= bool(np.any(d["step_offset_left"]) or np.any(d["step_offset_right"]))
        seen["blend"] |= bool(d["resuming"])
        seen["double"] |= target.support == Support.DOUBLE
    assert all(seen.values()), seen
    assert worst <= TOLERANCE, worst


def _kernel_arguments(stab: Stabilizer) -> list[object]:
    """A standing tick's arguments to ``WholeBodyTick.tick`` after one update."""
    target = SyntheticWalk([]).target(0.0)
    stab.update(target)
    return [target.left_foot[0], target.left_foot[1], target.right_foot[0], target.right_foot[1],
            target.zmp, np.zeros(2), 1.0, 1.0, target.com, target.base_orientation,
            target.com_acceleration, int(target.support), DT, stab._q_prev, None, DT]


def test_the_kernel_flags_what_is_not_finite_and_refuses_what_does_not_fit() -> None:
    stab = Stabilizer(StabilizerParams.from_values({}))
    args = _kernel_arguments(stab)
    assert WholeBody(*stab._whole_body_kernel.tick(*args)).finite
    nan_acceleration = list(args)
    nan_acceleration[10] = np.array([0.0, np.nan, 0.0])  # torques of a NaN CoM acceleration
    body = WholeBody(*stab._whole_body_kernel.tick(*nan_acceleration))
    plain = stab._whole_body_plain(*nan_acceleration)  # type: ignore[arg-type]
    assert not body.finite and not plain.finite
    for index, value, words in ((11, 7, "support"), (13, np.zeros(5), "q_prev"),
                                (14, np.zeros(5), "v_prev")):
        wrong = list(args)
        wrong[index] = value
        with pytest.raises(ValueError, match=words):
            stab._whole_body_kernel.tick(*wrong)
