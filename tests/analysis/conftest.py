"""A recorded short walk, shared by the analysis tests (written once per module that asks)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from walk_bags import write_walk_bag

from lipm_analysis.bag_io import SIM_TOPICS, WALK_TOPICS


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
