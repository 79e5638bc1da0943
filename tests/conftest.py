"""Project-wide pytest set-up.

Core tests import the pure packages straight from ``src/`` so they run without ROS; tests
that need ROS use the fixtures of ``tests/ros_harness.py``. One part exists only in the build:
lipm_stabilizer's compiled kernels (``_native``, from ``src/lipm_stabilizer/cpp``), found in
``install/`` (``make test`` builds first) while its Python modules still come from ``src/``.
"""

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
for _pkg in ("lipm_common", "lipm_walk_gen", "lipm_stabilizer", "lipm_teleop", "lipm_sim"):
    _path = str(REPO / "src" / _pkg)
    if _path not in sys.path:
        sys.path.insert(0, _path)

import lipm_stabilizer  # noqa: E402  (from src/, as put first on sys.path above)

lipm_stabilizer.__path__.extend(
    str(p) for p in REPO.glob("install/lipm_stabilizer/lib/python*/site-packages/lipm_stabilizer")
)
