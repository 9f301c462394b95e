"""Writing a case back to TOML: every key, readable units, help comments; it round-trips.

``load_case(path_of(case_to_toml(case))) == case`` holds for every valid case: quantities are
written in their display unit with the shortest digits that parse back to the identical float.
"""

from __future__ import annotations

from typing import Any

from aajet import __version__
from aajet.config.case import Case
from aajet.config.schema import FieldSpec


def _toml_string(text: str) -> str:
    """Return ``text`` as a TOML basic string."""
    escapes = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\t": "\\t", "\r": "\\r"}
    out = []
    for char in text:
        if char in escapes:
            out.append(escapes[char])
        elif ord(char) < 0x20 or ord(char) == 0x7F:
            out.append(f"\\u{ord(char):04x}")
        else:
            out.append(char)
    return '"' + "".join(out) + '"'


def toml_value(value: Any) -> str:
    """Return a Python value (str, bool, int, float or list of them) as TOML text."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)  # shortest text that round-trips; valid TOML for finite floats
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} as TOML")


def _key_lines(key: str, spec: FieldSpec, value: Any) -> list[str]:
    lines = [f"# {spec.help}"]
    shown = spec.show(value)
    if shown is None:
        lines.append(f"# {key}: not set")
    else:
        lines.append(f"{key} = {toml_value(shown)}")
    return lines


def case_to_toml(case: Case) -> str:
    """Return the fully resolved case as TOML text.

    Parameters
    ----------
    case : the case to write.

    Returns
    -------
    TOML with a header naming the aajet version, then every section and key (unset optional keys
    as comments), each preceded by its help line as a comment.
    """
    lines = [
        f"# aajet {__version__} case file, fully resolved: every key, defaults filled in.",
        '# Quantities take units ("0.6 MPa", "27 um", "20 degC"); plain numbers are SI.',
        "# Reference: docs/case_file.md.",
    ]
    for name, section in case.sections().items():
        lines += ["", f"[{name}]"]
        for key, spec in section.specs().items():
            lines += _key_lines(key, spec, getattr(section, key))
    return "\n".join(lines) + "\n"
