"""Workspace-wide pytest set-up: import paths, test tiers, hypothesis profiles, ROS fixtures.

- Core tests import the packages straight from ``src/`` so they run without a ROS install.
  One part exists only in the build: lipm_stabilizer's compiled kernels (``_native``, from
  ``src/lipm_stabilizer/cpp``), found in ``install/`` (``make test`` builds first), or in the
  install base that ``LIPM_INSTALL_BASE`` names (``scripts/check_pinocchio.sh``'s builds against
  other Pinocchio versions), while its Python modules still come from ``src/``.
- Tiers: every test module is marked ``unit`` (no ROS graph, no simulator; ``make test-unit``),
  ``ros`` (starts nodes or talks through DDS) and/or ``sim`` (runs the MuJoCo simulation);
  a test without a tier, or ``unit`` with another, is a collection error. launch_testing's
  tests are ``ros``.
- Hypothesis: the ``ci`` profile (``HYPOTHESIS_PROFILE=ci``, as ``.ci/run`` sets it) is
  derandomised, so CI runs the same examples every time.
- ROS: one DDS domain per test run (1..101, from the PID), discovery on this machine only over
  UDP (``lipm_bringup.dds``: Fast DDS's shared-memory transport stalls a publish for 333 ms
  after a process joins, and the tests start and kill processes), set before rclpy starts so
  the test process and every node it starts share it.
"""

from __future__ import annotations

import os
import sys
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("lipm_common", "lipm_walk_gen", "lipm_stabilizer", "lipm_teleop", "lipm_sim",
            "lipm_analysis", "lipm_bringup")
for _pkg in PACKAGES:
    _path = str(REPO / "src" / _pkg)
    if _path not in sys.path:
        sys.path.insert(0, _path)

import lipm_stabilizer  # noqa: E402  (from src/, as put first on sys.path above)

INSTALL_BASE = Path(os.environ.get("LIPM_INSTALL_BASE") or REPO / "install")
lipm_stabilizer.__path__.extend(
    str(p) for p in INSTALL_BASE.glob("lipm_stabilizer/lib/python*/site-packages/lipm_stabilizer")
)

from lipm_bringup.dds import localhost_env  # noqa: E402

os.environ.update(localhost_env(1 + os.getpid() % 101))

settings.register_profile("dev", deadline=None)
settings.register_profile(
    "ci", deadline=None, derandomize=True, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))

TIERS = ("unit", "ros", "sim")


@pytest.hookimpl(tryfirst=True)  # before -m selects by these marks
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if type(item).__name__ == "LaunchTestItem":  # launch_testing's: starts ROS processes
            item.add_marker(pytest.mark.ros)
        tiers = {m.name for m in item.iter_markers() if m.name in TIERS}
        if not tiers or ("unit" in tiers and len(tiers) > 1):
            raise pytest.UsageError(
                f"{item.nodeid}: mark the module with one tier (unit) or with ros and/or sim "
                f"(pytestmark = pytest.mark.unit); found {sorted(tiers) or 'none'}"
            )


@pytest.fixture
def ros() -> Iterator[object]:
    """The test's own node, in the test run's domain (``ros_harness.RosProbe``)."""
    from ros_harness import probe

    with probe(f"test_probe_{uuid.uuid4().hex[:8]}") as ros:
        yield ros


@pytest.fixture
def nodes(tmp_path: Path) -> Iterator[object]:
    """Start executables; whatever a test started is stopped when it ends, pass or fail."""
    from ros_harness import NodeProcesses

    started = NodeProcesses(env=dict(os.environ), log_dir=tmp_path)
    try:
        yield started
    finally:
        started.stop_all()
