"""A recorded short walk, shared by the analysis tests (written once per module that asks)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from walk_bags import write_walk_bag

from lipm_analysis.bag_io import PLAN_TOPICS, SIM_TOPICS, WALK_TOPICS
from lipm_common.sides import Side
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.walk_to import plan_to

PLAN_GOAL = (0.45, 0.12, 0.4)
"""Where the plan bag's plan takes the walking frame: a few steps turning left and sidestepping."""


@pytest.fixture(scope="package")
def walk_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("bags") / "walk"
    write_walk_bag(path)
    return path


@pytest.fixture(scope="package")
def contract_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The same walk with only the design contract's topics (no base_pose), as a plain
    ``ros2 bag record`` of them would hold."""
    path = tmp_path_factory.mktemp("bags") / "contract"
    write_walk_bag(path, {k: v for k, v in WALK_TOPICS.items() if k != "base_pose"})
    return path


@pytest.fixture(scope="package")
def sim_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The same walk as ``walk_demo --sim`` records it (stamps on a simulated clock)."""
    path = tmp_path_factory.mktemp("bags") / "sim"
    write_walk_bag(path, {**WALK_TOPICS, **SIM_TOPICS}, sim=True)
    return path


@pytest.fixture(scope="package")
def plan_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A walk of a footstep plan from the start stance, the plan on footstep_plan."""
    path = tmp_path_factory.mktemp("bags") / "plan"
    params = WalkParams.defaults()
    half = 0.5 * params.step_width
    stance = {Side.LEFT: (0.0, half, 0.0), Side.RIGHT: (0.0, -half, 0.0)}
    write_walk_bag(path, {**WALK_TOPICS, **PLAN_TOPICS},
                   plan=plan_to(PLAN_GOAL, stance, None, params))
    return path
