"""Checks of the tables and keys of a sweep file; each appends :class:`ConfigError` s to a list."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from aajet.config import ConfigError
from aajet.config.convert import closest, type_name
from aajet.config.dump import toml_value
from aajet.config.loader import bundled_case_path
from aajet.config.schema import FieldSpec
from aajet.config.sections import SECTION_TYPES

MODES = ("grid", "list")
SWEEP_KEYS = ("name", "description", "base", "mode", "runner", "output")
TABLES = ("sweep", "parameters", "set")
#: Keys the sweep sets itself for every case (name and results folder).
RESERVED_KEYS = ("case.name", "output.directory")


def field_spec(key: str) -> tuple[FieldSpec | None, ConfigError | None]:
    """Return the field spec of a dotted key, or the error naming what is wrong with it."""
    section, _, name = key.partition(".")
    if section not in SECTION_TYPES or not name or "." in name:
        hint = closest(section, tuple(SECTION_TYPES)) if section not in SECTION_TYPES else None
        return None, ConfigError(
            "not a case-file key of the form section.key"
            + (f" (did you mean section [{hint}]?)" if hint else ""),
            key=key,
            allowed="section.key with the sections " + ", ".join(SECTION_TYPES),
        )
    specs = SECTION_TYPES[section].specs()
    if name not in specs:
        hint = closest(name, tuple(specs))
        return None, ConfigError(
            f"unknown key of [{section}]"
            + (f" (did you mean '{section}.{hint}'?)" if hint else ""),
            key=key,
            allowed=f"the keys of [{section}]: " + ", ".join(specs),
        )
    if key in RESERVED_KEYS:
        return None, ConfigError(
            "set by the sweep itself (case name and results folder)",
            key=key,
            allowed="any other case-file key",
        )
    return specs[name], None


def resolve_path_value(spec: FieldSpec, value: Any, base_dir: Path) -> Any:
    """Make a relative ``path`` value absolute against the sweep file's folder."""
    if spec.kind == "path" and isinstance(value, str) and value and not Path(value).is_absolute():
        return str((base_dir / value).resolve())
    return value


def read_table(data: Mapping[str, Any], name: str, errors: list[ConfigError]) -> dict[str, Any]:
    """Return the table ``name`` of the sweep file (``{}`` if absent or not a table)."""
    table = data.get(name, {})
    if not isinstance(table, dict):
        errors.append(ConfigError(f"expected a table [{name}], got {type_name(table)}", key=name))
        return {}
    return table


def flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"gas": {"x": 1}}`` and ``{"gas.x": 1}`` both give ``{"gas.x": 1}``."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        full = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, f"{full}."))
        else:
            out[full] = value
    return out


def check_settings(settings: Mapping[str, Any], errors: list[ConfigError]) -> None:
    """Check the keys and value types of ``[sweep]``; ``base`` is required."""
    for key in settings:
        if key not in SWEEP_KEYS:
            hint = closest(key, SWEEP_KEYS)
            errors.append(
                ConfigError(
                    "unknown key of [sweep]" + (f" (did you mean '{hint}'?)" if hint else ""),
                    key=f"sweep.{key}",
                    allowed="the keys " + ", ".join(SWEEP_KEYS),
                )
            )
    for key in ("name", "description", "base", "mode", "runner", "output"):
        if key in settings and not isinstance(settings[key], str):
            errors.append(
                ConfigError(
                    f"expected a string, got {type_name(settings[key])}",
                    key=f"sweep.{key}",
                    value=settings[key],
                )
            )
    if "base" not in settings:
        errors.append(
            ConfigError(
                "missing: the base case of the sweep",
                key="sweep.base",
                allowed="a bundled case name (e.g. zhu2021_baseline) or a case file path",
            )
        )


def resolve_base(base: str, base_dir: Path, errors: list[ConfigError]) -> str | None:
    """Return the base case as a bundled name or an absolute path (``None``: error appended).

    A file relative to ``base_dir`` (the sweep file's folder) wins over a bundled case.
    """
    path = base_dir / base
    if path.is_file():
        return str(path.resolve())
    if "/" not in base and not base.endswith(".toml") and bundled_case_path(base) is not None:
        return base
    errors.append(
        ConfigError(
            f"no case file {path} and no bundled case of this name",
            key="sweep.base",
            value=base,
            allowed="a bundled case name or a case file path relative to the sweep file",
        )
    )
    return None


def check_values(
    parameters: Mapping[str, Any], mode: str, errors: list[ConfigError]
) -> dict[str, tuple[Any, ...]]:
    """Check that each parameter is a non-empty list of values, distinct in ``grid`` mode; in
    ``list`` mode the lists have one length and no two cases (rows) are the same. Return the
    valid ones as tuples."""
    checked: dict[str, tuple[Any, ...]] = {}
    for key, values in parameters.items():
        where = f"parameters.{key}"
        if not isinstance(values, list) or not values:
            errors.append(
                ConfigError(
                    f"expected a non-empty list of values, got {type_name(values)}",
                    key=where,
                    value=values,
                    allowed='a list, e.g. ["0.43 MPa", "0.60 MPa"]',
                )
            )
            continue
        try:
            texts = [toml_value(v) for v in values]
        except TypeError:
            errors.append(
                ConfigError(
                    "a value is a table; expected numbers, strings, booleans or arrays",
                    key=where,
                    value=values,
                )
            )
            continue
        if mode == "grid" and len(set(texts)) != len(texts):
            errors.append(ConfigError("a value appears twice", key=where, value=values))
            continue
        checked[key] = tuple(values)
    lengths = {key: len(v) for key, v in checked.items()}
    if mode == "list" and len(set(lengths.values())) > 1:
        errors.append(
            ConfigError(
                "mode 'list' zips the parameter lists, which must have equal lengths; got "
                + ", ".join(f"{k}: {n}" for k, n in lengths.items()),
                key="parameters",
                allowed="lists of one length, or mode = 'grid'",
            )
        )
    elif mode == "list" and checked:
        # zipped lists may repeat a value in one column; the cases (rows) must differ
        rows = [
            tuple(toml_value(v[i]) for v in checked.values())
            for i in range(len(next(iter(checked.values()))))
        ]
        for i, row in enumerate(rows):
            if row in rows[:i]:
                errors.append(
                    ConfigError(
                        f"case {i} repeats case {rows.index(row)} (the same value of every "
                        "parameter)",
                        key="parameters",
                        value=dict(zip(checked, row, strict=True)),
                        allowed="distinct cases",
                    )
                )
    return checked


def check_keys(
    parameters: Mapping[str, Any], fixed: Mapping[str, Any], errors: list[ConfigError]
) -> dict[str, FieldSpec]:
    """Check the keys of ``[parameters]`` and ``[set]`` and the ``[set]`` values.

    Returns
    -------
    The field spec of every valid key.
    """
    specs: dict[str, FieldSpec] = {}
    for table, keys in (("parameters", parameters), ("set", fixed)):
        for key in keys:
            spec, error = field_spec(key)
            if error is not None:
                errors.append(
                    ConfigError(error.reason, key=f"{table}.{key}", allowed=error.allowed)
                )
            elif spec is not None:
                specs[key] = spec
    for key, value in fixed.items():
        try:
            toml_value(value)
        except TypeError:
            errors.append(
                ConfigError(
                    "expected a number, string, boolean or array", key=f"set.{key}", value=value
                )
            )
    for key in sorted(set(parameters) & set(fixed)):
        errors.append(ConfigError("given in both [parameters] and [set]", key=key))
    return specs
