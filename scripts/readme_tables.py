"""The parameter tables of the package READMEs, made from the parameter specifications.

Each table sits between ``<!-- parameters: NODE -->`` and ``<!-- end parameters -->`` in the
README of the node's package; this script rewrites what is between the two lines from the
node's ``ParamSpec`` rows, and ``tests/test_readme.py`` checks that it is up to date.

Usage: python scripts/readme_tables.py [--check]   (--check: exit 1 where a table is stale)
"""

from __future__ import annotations

import re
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

#: node -> (the package whose README carries its table, its parameter specifications)
TABLES = {
    "walk_generator": ("lipm_walk_gen", WALK_GENERATOR),
    "teleop": ("lipm_teleop", TELEOP),
    "virtual_gamepad": ("lipm_teleop", VIRTUAL_GAMEPAD),
    "gamepad_bridge": ("lipm_teleop", GAMEPAD_BRIDGE),
    "stabilizer": ("lipm_stabilizer", STABILIZER),
    "simulator": ("lipm_sim", SIMULATOR),
}
_SECTION = re.compile(r"(<!-- parameters: (\w+) -->\n)(.*?)(<!-- end parameters -->)", re.S)


def readme(package: str) -> Path:
    return REPO / "src" / package / "README.md"


def updated(text: str) -> tuple[str, set[str]]:
    """``text`` with every parameter section rewritten, and the nodes it has sections for."""
    found: set[str] = set()

    def fill(match: re.Match[str]) -> str:
        node = match.group(2)
        found.add(node)
        return f"{match.group(1)}{table(TABLES[node][1])}\n{match.group(4)}"

    return _SECTION.sub(fill, text), found


def stale() -> list[str]:
    """What is out of date: a missing section or a table that differs from the specs."""
    problems = []
    for package in sorted({p for p, _ in TABLES.values()}):
        text = readme(package).read_text()
        new, found = updated(text)
        wanted = {node for node, (p, _) in TABLES.items() if p == package}
        problems += [f"{readme(package)}: no parameter section of {node}"
                     for node in sorted(wanted - found)]
        if new != text:
            problems.append(f"{readme(package)}: parameter table out of date")
    return problems


def main(argv: list[str]) -> int:
    if "--check" in argv:
        problems = stale()
        print("\n".join(problems) or "every parameter table is up to date")
        return 1 if problems else 0
    for package in sorted({p for p, _ in TABLES.values()}):
        path = readme(package)
        path.write_text(updated(path.read_text())[0])
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
