"""Project-wide pytest set-up.

Core tests import the pure packages straight from ``src/`` so they run without ROS and
without a build; tests that need ROS use the fixtures of ``tests/ros_harness.py``.
"""

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
for _pkg in ("lipm_common", "lipm_walk_gen", "lipm_stabilizer", "lipm_teleop", "lipm_sim"):
    _path = str(REPO / "src" / _pkg)
    if _path not in sys.path:
        sys.path.insert(0, _path)
