"""The documentation stands alone: every file it, the bundled case files and the command output
refer to is shipped; the code's section citations of docs/physics.md exist; the glossary's code
names exist in the code."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]
CASES = sorted((ROOT / "src" / "aajet" / "cases").rglob("*.toml"))
SRC = sorted((ROOT / "src" / "aajet").rglob("*.py"))
#: Files that are not shipped, which nothing shipped may cite.
UNSHIPPED = ("spec/physics.md", "DESIGN.md", "shared/")
#: Markdown files that runs write (outputs, not documentation).
OUTPUTS = ("report.md", "comparison.md")


@pytest.mark.parametrize("path", DOCS + CASES, ids=lambda p: p.name)
def test_docs_and_case_files_cite_only_shipped_files(path):
    text = path.read_text(encoding="utf-8")
    for name in UNSHIPPED:
        assert name not in text, f"{path.name} cites {name}, which the package does not ship"
    for ref in re.findall(r"[`(\[]((?:docs/)?[A-Za-z_]+\.md)\b", text):
        if ref in OUTPUTS:
            continue
        shipped = (ROOT / ref).is_file() or (ROOT / "docs" / ref).is_file()
        assert shipped, f"{path.name} cites {ref}, which does not exist"
    for ref in re.findall(r"\b((?:examples|benchmarks)/[\w.]+\.py)\b", text):
        assert (ROOT / ref).is_file(), f"{path.name} cites {ref}, which does not exist"
    for ref in re.findall(r"\b(tests/[\w/]+(?:\.py)?)", text):
        assert (ROOT / ref).exists(), f"{path.name} cites {ref}, which does not exist"


@pytest.mark.parametrize("path", SRC, ids=lambda p: str(p.relative_to(ROOT / "src")))
def test_docstrings_cite_only_shipped_files(path):
    """The package's own docstrings and messages cite docs/physics.md, never the unshipped
    specification, the design notes or the project's issue tracker."""
    text = path.read_text(encoding="utf-8")
    for name in UNSHIPPED:
        assert name not in text, f"{path.name} cites {name}, which the package does not ship"
    assert not re.search(r"\bissue \d", text), f"{path.name} cites an issue of the tracker"


@pytest.mark.parametrize("path", DOCS + CASES, ids=lambda p: p.name)
def test_docs_and_case_files_cite_no_tracker_issue(path):
    assert not re.search(r"\bissue \d", path.read_text(encoding="utf-8")), path.name


def test_the_source_distribution_ships_docs_examples_benchmarks_and_tests():
    manifest = (ROOT / "MANIFEST.in").read_text()
    for folder in ("docs", "examples", "benchmarks", "tests"):  # all cited by the docs
        assert f"graft {folder}" in manifest, folder


def _physics_sections() -> set[str]:
    text = (ROOT / "docs" / "physics.md").read_text(encoding="utf-8")
    return set(re.findall(r"^#{2,3} (\d+(?:\.\d+)?)\.? ", text, flags=re.M))


def test_every_cited_section_of_physics_md_exists():
    """The code cites 'physics.md §N' (also in its older 'spec/physics.md §N' form); each
    section number is a heading of docs/physics.md, and so is each of R1–R7 of §10."""
    sections = _physics_sections()
    assert {"1.1", "1.4", "2.2", "2.6", "3.1", "4", "6", "7", "8", "10", "11"} <= sections
    physics = (ROOT / "docs" / "physics.md").read_text(encoding="utf-8")
    for path in SRC + DOCS + CASES:
        text = path.read_text(encoding="utf-8")
        for match in re.finditer(
            r"physics\.md`{0,2},? (?:§|section )(\d+(?:\.\d+)?),?( R\d)?", text
        ):
            number, ruling = match.group(1), match.group(2)
            assert number in sections, f"{path.name}: physics.md §{number} does not exist"
            if ruling:
                assert f"**{ruling.strip()}." in physics, f"{path.name}: no ruling {ruling}"


def test_glossary_code_names_exist_in_the_code():
    """Every code name of the glossary's last column is a name used in the source."""
    source = "\n".join(p.read_text(encoding="utf-8") for p in SRC)
    rows = [line for line in (ROOT / "docs" / "glossary.md").read_text().splitlines()
            if line.startswith("| ") and not line.startswith("| Symbol")]  # fmt: skip
    assert len(rows) > 50
    for row in rows:
        code = row.strip().strip("|").split("|")[-1]
        for name in re.findall(r"`([^`]+)`", code):
            leaf = name.split(".")[-1]
            assert leaf in source, f"glossary: code name {name!r} does not exist ({row[:40]})"


def test_theory_command_cites_the_shipped_physics_document(capsys):
    from aajet.cli import main

    assert main(["theory"]) == 0
    out = capsys.readouterr().out
    assert "docs/physics.md §4, §6" in out and "spec" not in out
