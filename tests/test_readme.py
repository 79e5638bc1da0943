"""The README tells the truth about the parameters: every spec's row, as the specs say."""

import runpy
from pathlib import Path

import pytest

from lipm_common.param_table import row

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[1]


def test_readme_carries_every_parameter_row_exactly() -> None:
    readme = (REPO / "README.md").read_text()
    tables = runpy.run_path(str(REPO / "scripts" / "readme_tables.py"))["TABLES"]
    missing = [row(s) for specs in tables.values() for s in specs if row(s) not in readme]
    hint = "README parameter rows out of date (run scripts/readme_tables.py):\n"
    assert not missing, hint + "\n".join(missing)
