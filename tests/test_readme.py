"""The documentation tells the truth about the shipped files: the parameter tables are the
specifications' rows, every relative link leads to a file, and the top README stays short."""

import re
import runpy
from pathlib import Path

import pytest

pytestmark = pytest.mark.unit

REPO = Path(__file__).resolve().parents[1]
DOCUMENTS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md")),
             *sorted((REPO / "src").glob("*/README.md"))]
_LINK = re.compile(r"\]\(([^)#\s]+)(#[^)\s]*)?\)")


def test_every_parameter_table_is_its_specs() -> None:
    stale = runpy.run_path(str(REPO / "scripts" / "readme_tables.py"))["stale"]
    problems = stale()
    assert not problems, "run python scripts/readme_tables.py:\n" + "\n".join(problems)


@pytest.mark.parametrize("document", DOCUMENTS, ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_leads_to_a_file(document: Path) -> None:
    targets = [m.group(1) for m in _LINK.finditer(document.read_text())]
    missing = [t for t in targets if "://" not in t and not (document.parent / t).exists()]
    assert not missing, missing


def test_the_top_readme_is_short_and_names_both_test_commands() -> None:
    text = (REPO / "README.md").read_text()
    assert len(text.splitlines()) <= 200
    assert re.search(r"\bmake test-unit\b", text) and re.search(r"\bmake test\b(?!-)", text)
