"""Reading a case: built-in defaults, a TOML file or a bundled case, plus ``--set`` overrides.

Every problem of a case (file and overrides) is collected and raised together as one
:class:`~aajet.config.errors.ConfigError`, so ``aajet check`` lists them all at once.
"""

from __future__ import annotations

import logging
import os
import re
import tomllib
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from aajet.config.case import Case
from aajet.config.convert import closest, convert_table, type_name
from aajet.config.errors import ConfigError
from aajet.config.sections import SECTION_TYPES

logger = logging.getLogger(__name__)

_ALL_KEYS = {name: tuple(cls.specs()) for name, cls in SECTION_TYPES.items()}

_OVERRIDE_EXAMPLE = 'SECTION.KEY=VALUE, e.g. --set gas.inlet_total_pressure="0.43 MPa"'


#: The case run when no case is named (``aajet run`` alone).
DEFAULT_CASE = "quickstart"


def bundled_case_names() -> list[str]:
    """Return the names of the case files shipped in the package (``aajet/cases/*.toml``)."""
    folder = resources.files("aajet").joinpath("cases")
    if not folder.is_dir():
        return []
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def bundled_case_path(name: str) -> Path | None:
    """Return the file of the bundled case ``name``, or ``None`` if there is none."""
    candidate = resources.files("aajet").joinpath("cases").joinpath(f"{name}.toml")
    return Path(str(candidate)) if candidate.is_file() else None


def _is_case_name(source: str) -> bool:
    return "/" not in source and os.sep not in source and not source.endswith(".toml")


_TOML_POSITION = re.compile(r"\(at line (\d+), column (\d+)\)")

#: Largest case file read (bytes); a case file is a few kB.
MAX_CASE_FILE_BYTES = 1_000_000


def toml_error_text(path: Path | str, text: str, exc: tomllib.TOMLDecodeError) -> str:
    """The message of a TOML syntax error with the offending line and a caret under the column.

    Parameters
    ----------
    path : the file, for the message.
    text : its content.
    exc : the error of :mod:`tomllib` (its message ends in ``(at line L, column C)``).
    """
    message = f"{path}: invalid TOML: {exc}"
    match = _TOML_POSITION.search(str(exc))
    if match is None:
        return message
    line_no, column = int(match.group(1)), int(match.group(2))
    lines = text.splitlines()
    if not 1 <= line_no <= len(lines):
        return message
    line = lines[line_no - 1]
    caret = " " * (max(column, 1) - 1) + "^"
    hint = ""
    if re.match(r"\s*[A-Za-z0-9_.-]+\s*=\s*[^\s\"'\[{]", line) and not re.match(
        r"\s*[A-Za-z0-9_.-]+\s*=\s*([-+0-9.eE_]+|true|false|inf|nan)\s*(#.*)?$", line
    ):
        hint = ' (strings and quantities with units need quotes: key = "0.6 MPa")'
    return f"{message}{hint}\n    {line_no:4d} | {line}\n         | {caret}"


def _read_toml(path: Path) -> dict[str, Any]:
    try:
        if path.stat().st_size > MAX_CASE_FILE_BYTES:
            raise ConfigError(
                f"{path}: {path.stat().st_size:,} bytes, larger than a case file can be "
                f"(at most {MAX_CASE_FILE_BYTES:,} bytes)"
            )
        raw = path.read_bytes()
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text: {exc}") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot be read: {exc.strerror}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(toml_error_text(path, text, exc)) from None


def resolve_source(source: str | Path) -> Path:
    """Return the case file that ``source`` names: a path, or the name of a bundled case.

    Raises
    ------
    ConfigError : no such file and no such bundled case.
    """
    path = Path(source)
    if path.is_file():
        return path
    if isinstance(source, str) and _is_case_name(source):
        bundled = bundled_case_path(source)
        if bundled is not None:
            return bundled
        names = bundled_case_names()
        hint = closest(source, names)
        raise ConfigError(
            "no case file and no bundled case of this name"
            + (f" (did you mean '{hint}'?)" if hint else ""),
            key="CASE",
            value=source,
            allowed="a path to a .toml case file or a bundled case: " + ", ".join(names),
        )
    raise ConfigError(
        "case file not found" if not path.exists() else "not a file",
        key="CASE",
        value=str(source),
        allowed="a path to a .toml case file",
    )


def _name_after_file(data: dict[str, Any], path: Path) -> None:
    """Name a case after its file (``my_case.toml`` -> ``my_case``) when ``[case]`` has no name.

    Without it every such file would be named after the schema default and write into that
    case's results folder.
    """
    table = data.get("case")
    if table is not None and (not isinstance(table, dict) or "name" in table):
        return
    stem = re.sub(r"[^A-Za-z0-9_-]", "_", path.stem).lstrip("-") or "case"
    data.setdefault("case", {})["name"] = stem
    logger.info("case.name not given: named %r after the file %s", stem, path)


def parse_override(text: str) -> tuple[str, str, Any]:
    """Split a ``--set`` override ``SECTION.KEY=VALUE`` into section, key and value.

    The value is read as a TOML value when it is one (``2.5``, ``true``, ``"0.43 MPa"``,
    ``["25 um", "25 um", "40 um"]``), else taken as a string (``0.43MPa``, ``hllc``).

    Raises
    ------
    ConfigError : no ``=``, or the key is not of the form ``section.key``.
    """
    if "=" not in text:
        raise ConfigError(
            "expected SECTION.KEY=VALUE (no '=')",
            key="--set",
            value=text,
            allowed=_OVERRIDE_EXAMPLE,
        )
    key, _, raw = text.partition("=")
    key = key.strip()
    section, _, name = key.partition(".")
    if not section or not name or "." in name or not all(p.strip() == p for p in (section, name)):
        raise ConfigError(
            f"key '{key}' is not of the form section.key",
            key="--set",
            value=text,
            allowed=_OVERRIDE_EXAMPLE,
        )
    value: Any
    try:
        parsed = tomllib.loads(f"value = {raw}")
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    else:
        value = parsed["value"] if len(parsed) == 1 else raw.strip()
    return section, name, value


def _apply_overrides(
    data: dict[str, Any], overrides: Sequence[str]
) -> tuple[set[tuple[str, str]], list[ConfigError]]:
    """Write the overrides into ``data``; return the keys set and the syntax errors."""
    errors: list[ConfigError] = []
    keys: set[tuple[str, str]] = set()
    for text in overrides:
        try:
            section, name, value = parse_override(text)
        except ConfigError as exc:
            errors.append(exc)
            continue
        table = data.setdefault(section, {})
        if not isinstance(table, dict):
            errors.append(
                ConfigError(
                    f"[{section}] is {type_name(table)} in the case file, not a table",
                    key=f"{section}.{name}",
                    value=value,
                )
            )
            continue
        table[name] = value
        keys.add((section, name))
        logger.debug("override %s.%s = %r", section, name, value)
    return keys, errors


def case_from_dict(
    data: dict[str, Any],
    base_dir: Path | None = None,
    cwd_keys: set[tuple[str, str]] | frozenset[tuple[str, str]] = frozenset(),
) -> Case:
    """Build and validate a :class:`Case` from raw TOML data (sections as tables).

    Parameters
    ----------
    data : ``{"gas": {"inlet_total_pressure": "0.6 MPa", ...}, ...}``; missing keys get defaults.
    base_dir : folder relative ``path`` values are taken from (the case file's); ``None``: as given.
    cwd_keys : (section, key) pairs whose paths are relative to the working directory instead
        (values from ``--set``).

    Raises
    ------
    ConfigError : carrying every problem found.
    """
    errors: list[ConfigError] = []
    for name in data:
        if name not in SECTION_TYPES:
            hint = closest(name, tuple(SECTION_TYPES))
            errors.append(
                ConfigError(
                    f"unknown section [{name}]" + (f" (did you mean [{hint}]?)" if hint else ""),
                    key=name,
                    allowed="the sections " + ", ".join(f"[{s}]" for s in SECTION_TYPES),
                )
            )
    sections: dict[str, Any] = {}
    for name, section_type in SECTION_TYPES.items():
        table = data.get(name, {})
        if not isinstance(table, dict):
            errors.append(
                ConfigError(
                    f"expected a table [{name}], got {type_name(table)}", key=name, value=table
                )
            )
            continue
        base_dirs = {key: (None if (name, key) in cwd_keys else base_dir) for key in table}
        values, table_errors = convert_table(section_type, table, base_dirs, _ALL_KEYS)
        if table_errors:
            errors += table_errors
            continue
        section = section_type(**values)
        issues = section.issues()
        errors += issues
        if not issues:
            sections[name] = section
    if errors:
        raise ConfigError.combine(errors)
    case = Case(**sections)
    errors = case.issues()
    if errors:
        raise ConfigError.combine(errors)
    return case


def load_case(source: str | Path | None = None, overrides: Sequence[str] = ()) -> Case:
    """Load, complete and validate a case.

    Parameters
    ----------
    source : ``None`` for the default case of ``aajet run`` (the bundled ``quickstart``); a path
        to a TOML case file (merged over the schema defaults, :class:`Case`); or the name of a
        bundled case (``"quickstart"``), looked up in ``aajet/cases/<name>.toml`` when it is
        not an existing file, has no path separator and does not end in ``.toml``.
    overrides : ``"section.key=value"`` strings applied over the file (``--set`` options).

    Returns
    -------
    The validated, frozen :class:`Case` (SI values).

    Raises
    ------
    ConfigError : every problem of the file and the overrides at once (see ``.errors``).
    """
    data: dict[str, Any] = {}
    base_dir: Path | None = None
    if source is None:
        source = DEFAULT_CASE
    path = resolve_source(source)
    data = _read_toml(path)
    base_dir = path.parent
    logger.info("reading case file %s", path)
    if not data:
        raise ConfigError(
            "the case file is empty (no table, no key); an empty file is not a case",
            key="CASE",
            value=str(source),
            allowed="a case file with at least one table; for the quickstart give no CASE "
            "(aajet run), or start a file from it: aajet show-config quickstart > case.toml",
        )
    _name_after_file(data, path)
    cwd_keys, errors = _apply_overrides(data, overrides)
    try:
        case = case_from_dict(data, base_dir, cwd_keys)
    except ConfigError as exc:
        raise ConfigError.combine([*errors, exc]) from None
    if errors:
        raise ConfigError.combine(errors)
    return case


__all__ = [
    "bundled_case_names",
    "bundled_case_path",
    "case_from_dict",
    "load_case",
    "parse_override",
    "resolve_source",
]
