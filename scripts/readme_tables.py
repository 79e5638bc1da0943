"""Print the README's parameter tables from the parameter specifications (paste them in).

Usage: python scripts/readme_tables.py   (tests/test_readme.py checks the README carries them)
"""

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
for pkg in ("lipm_common", "lipm_walk_gen", "lipm_teleop", "lipm_stabilizer", "lipm_sim"):
    sys.path.insert(0, str(REPO / "src" / pkg))

from lipm_common.param_table import table  # noqa: E402
from lipm_sim.params import SPECS as SIMULATOR  # noqa: E402
from lipm_stabilizer.params import SPECS as STABILIZER  # noqa: E402
from lipm_teleop.params import SPECS as TELEOP  # noqa: E402
from lipm_teleop.pygame_events import SPECS as GAMEPAD_BRIDGE  # noqa: E402
from lipm_teleop.virtual_gamepad import SPECS as VIRTUAL_GAMEPAD  # noqa: E402
from lipm_walk_gen.params import SPECS as WALK_GENERATOR  # noqa: E402

TABLES = {
    "walk_generator": WALK_GENERATOR,
    "teleop": TELEOP,
    "virtual_gamepad": VIRTUAL_GAMEPAD,
    "gamepad_bridge": GAMEPAD_BRIDGE,
    "stabilizer": STABILIZER,
    "simulator": SIMULATOR,
}

if __name__ == "__main__":
    for name, specs in TABLES.items():
        print(f"### {name}\n\n{table(specs)}\n")
