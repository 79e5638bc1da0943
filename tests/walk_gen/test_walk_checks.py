"""The per-sample checks catch what they are meant to catch (each one fails on a bad walk)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import walk_checks as wc

from lipm_walk_gen import scenarios
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import StepCommand
from lipm_walk_gen.recording import WalkRecording

P = WalkParams.defaults()


@pytest.fixture(scope="module")
def good() -> WalkRecording:
    gen = WalkGenerator(P)
    schedule = scenarios.per_step_commands(P, [StepCommand(True, 0.2, 0.0, 0.2)] * 4)
    return WalkRecording.from_samples(scenarios.run(gen, schedule, scenarios.walk_duration(P, 6)))


def _with(rec: WalkRecording, **arrays: np.ndarray) -> WalkRecording:
    return dataclasses.replace(rec, **arrays)


def test_good_walk_passes(good: WalkRecording) -> None:
    wc.check_walk(good, P)


def test_each_check_fails_on_a_broken_walk(good: WalkRecording) -> None:
    k = len(good.t) // 2
    zmp = good.zmp.copy()
    zmp[k, 1] += 0.5
    broken = [
        _with(good, zmp=zmp),
        _with(good, com=good.com + np.where(np.arange(len(good.t)) > k, 1e-3, 0.0)[:, None]),
        _with(good, com_velocity=good.com_velocity
              + np.where(np.arange(len(good.t)) > k, 5e-3, 0.0)[:, None]),
        _with(good, right=good.left.copy(), right_yaw=good.left_yaw.copy()),
        _with(good, left=good.left - np.array([0.0, 0.0, 0.01])),
        _with(good, com_acceleration=good.com_acceleration * 1.001),
    ]
    for rec in broken:
        with pytest.raises(AssertionError):
            wc.check_walk(rec, P)


def test_touchdown_speed_check_sees_a_landing_foot_in_motion(good: WalkRecording) -> None:
    left = good.left.copy()
    left[:, 0] += 0.02 * np.sin(good.t)
    assert wc.touchdown_speeds(_with(good, left=left))[0] > 0.01
    assert wc.touchdown_speeds(good)[0] < 0.01
