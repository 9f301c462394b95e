"""``[case]``: name and description of the case."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from aajet.config.schema import Section, text

NAME_PATTERN = r"[A-Za-z0-9_][A-Za-z0-9_-]*"
"""A case name: letters, digits, ``_`` and ``-`` (it names the results folder)."""


@dataclass(frozen=True)
class CaseSection(Section):
    """Identity of the case.

    Attributes
    ----------
    name : case name; the default results folder is ``results/<name>``.
    description : free text, copied into the report.
    """

    NAME: ClassVar[str] = "case"
    TITLE: ClassVar[str] = "Identity of the case."

    name: str = text(
        "quickstart",
        "case name, also the default results folder results/<name>; letters, digits, _ and -",
        pattern=NAME_PATTERN,
        pattern_text="letters, digits, '_' and '-' (not starting with '-')",
    )
    description: str = text("", "free-text description, copied into the report")
