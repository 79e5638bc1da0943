"""The per-sample checks catch what they are meant to catch (each one fails on a bad walk)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from lipm_analysis import walk_checks as wc
from lipm_analysis.recording import WalkRecording
from lipm_common.step_command import StepCommand
from lipm_walk_gen import scenarios
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams

pytestmark = pytest.mark.unit

P = WalkParams.defaults()


@pytest.fixture(scope="module")
def good() -> WalkRecording:
    gen = WalkGenerator(P)
    schedule = scenarios.per_step_commands(P, [StepCommand(True, 0.2, 0.0, 0.2)] * 4)
    return WalkRecording.from_samples(scenarios.run(gen, schedule, scenarios.walk_duration(P, 6)))


def _with(rec: WalkRecording, **arrays: np.ndarray) -> WalkRecording:
    return dataclasses.replace(rec, **arrays)


def test_good_walk_passes(good: WalkRecording) -> None:
    assert wc.violations(good, P) == []


def test_each_check_fails_on_a_broken_walk(good: WalkRecording) -> None:
    k = len(good.t) // 2
    after = (np.arange(len(good.t)) > k)[:, None]
    zmp = good.zmp.copy()
    zmp[k, 1] += 0.5
    broken = {
        "the ZMP leaves the support polygon": _with(good, zmp=zmp),
        "the CoM position jumps": _with(good, com=good.com + np.where(after, 1e-3, 0.0)),
        "the CoM velocity jumps": _with(
            good, com_velocity=good.com_velocity + np.where(after, 5e-3, 0.0)),
        "the soles come": _with(good, right=good.left.copy(), right_yaw=good.left_yaw.copy()),
        "below the ground": _with(good, left=good.left - np.array([0.0, 0.0, 0.01])),
        "the CoM leaves the LIPM": _with(good, com_acceleration=good.com_acceleration * 1.001),
    }
    for breach, rec in broken.items():
        found = wc.violations(rec, P)
        assert any(breach in v for v in found), (breach, found)


def test_touchdown_speed_check_sees_a_landing_foot_in_motion(good: WalkRecording) -> None:
    left = good.left.copy()
    left[:, 0] += 0.02 * np.sin(good.t)
    assert wc.touchdown_speeds(_with(good, left=left))[0] > 0.01
    assert wc.touchdown_speeds(good)[0] < 0.01
