"""The committed case-file reference is the one generated from the schema."""

from __future__ import annotations

from pathlib import Path

from aajet.config.reference import case_file_reference_markdown
from aajet.config.sections import SECTION_TYPES

DOC = Path(__file__).resolve().parents[3] / "docs" / "case_file.md"


def test_committed_reference_matches_the_schema():
    expected = case_file_reference_markdown()
    assert DOC.read_text(encoding="utf-8") == expected, (
        "docs/case_file.md is stale: run `python -m aajet.config.reference > docs/case_file.md`"
    )


def test_reference_lists_every_section_and_key():
    text = case_file_reference_markdown()
    for name, section_type in SECTION_TYPES.items():
        assert f"## [{name}]" in text
        for key in section_type.specs():
            assert f"| `{key}` |" in text
