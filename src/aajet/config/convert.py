"""Conversion of raw TOML values to checked field values (SI), one key at a time."""

from __future__ import annotations

import difflib
import logging
import math
import re
from pathlib import Path
from typing import Any

from aajet.config.errors import ConfigError
from aajet.config.schema import FieldSpec, Section
from aajet.config.units import UnitError, format_quantity, parse_quantity

logger = logging.getLogger(__name__)


def type_name(value: object) -> str:
    """Return the TOML-ish name of a value's type, with its article (``"a string"``)."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    return f"a {type(value).__name__}"


def closest(word: str, candidates: list[str] | tuple[str, ...]) -> str | None:
    """Return the candidate closest to ``word``, or ``None`` if none is close.

    Closest by :mod:`difflib` similarity (at least 0.6); failing that, the most similar candidate
    that contains ``word`` or is contained in it (``flux_scheme`` -> ``flux``).
    """
    close = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    if close:
        return close[0]
    nested = [c for c in candidates if len(c) > 2 and len(word) > 2 and (c in word or word in c)]
    if not nested:
        return None
    return max(nested, key=lambda c: difflib.SequenceMatcher(None, word, c).ratio())


def suggestion(word: str, candidates: list[str] | tuple[str, ...], prefix: str = "") -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest candidate, or ``""`` if none is close."""
    match = closest(word, candidates)
    return f" (did you mean '{prefix}{match}'?)" if match else ""


def _bare_number(raw: Any) -> float | None:
    """The value of a number written without a unit (``0.6``, ``"0.6"``), else ``None``."""
    if isinstance(raw, bool):
        return None
    if isinstance(raw, (int, float)):
        return float(raw)
    if isinstance(raw, str):
        try:
            return float(raw.strip())
        except ValueError:
            return None
    return None


def bare_number_rule(spec: FieldSpec) -> str:
    """The rule for numbers without a unit, in words, for messages and the reference."""
    si = spec.dimension.si_unit
    if spec.bare_si:
        return f"a number without a unit is taken in SI units ({si or 'plain number'})"
    return (
        f"a number without a unit would be in SI units ({si}), not in {spec.unit} as shown, "
        "so the unit must be written (0 needs none)"
    )


def _unitless(spec: FieldSpec, key: str, raw: Any, shown: Any, strict: bool) -> None:
    """Refuse or echo a dimensional value written without a unit (see ``FieldSpec.bare_si``)."""
    number = _bare_number(raw)
    if number is None or not any(spec.dimension.vector) or not strict or number == 0.0:
        return
    si = spec.dimension.si_unit
    if not spec.bare_si:
        raise ConfigError(
            f"no unit; bare numbers are SI, so this would be {raw} {si}; "
            f'write the unit, e.g. "{raw} {spec.unit}" or "{raw} {si}"',
            key=key,
            value=shown,
            allowed=spec.dimension.allowed(spec.examples, bare_si=False),
        )
    if math.isfinite(number):
        logger.warning("%s = %r has no unit: taken as %s (bare numbers are SI)",
                       key, raw, format_quantity(number, si))  # fmt: skip


def _quantity(spec: FieldSpec, key: str, raw: Any, shown: Any, strict: bool = True) -> float:
    _unitless(spec, key, raw, shown, strict)
    try:
        value = parse_quantity(raw, spec.dimension)
    except UnitError as exc:
        allowed = (
            spec.type_text()
            if spec.kind == "quantity"
            else spec.dimension.allowed(spec.examples, spec.bare_si)
        )
        raise ConfigError(exc.reason, key=key, value=shown, allowed=allowed) from None
    if not spec.in_range(value):
        raise ConfigError(
            f"must be {spec.range_text()}",
            key=key,
            value=shown,
            allowed=spec.range_allowed(),
        )
    return value


def convert(
    spec: FieldSpec, key: str, raw: Any, base_dir: Path | None = None, strict: bool = True
) -> Any:
    """Convert one raw TOML value to the field's value.

    Parameters
    ----------
    spec : the field's specification.
    key : the dotted key path, for messages.
    raw : the value as read from TOML (or from a ``--set`` override).
    base_dir : folder that a relative ``path`` value is taken from (``None``: as given).
    strict : apply the rule for numbers without a unit (``FieldSpec.bare_si``): refuse them
        where the display unit is not SI, echo them (a WARNING) where accepted. ``False`` for
        values that are SI by construction (sections built in Python).

    Returns
    -------
    The checked value: SI float, tuple of SI floats, int, bool or str; ``None`` for ``"auto"``.

    Raises
    ------
    ConfigError : wrong type, unknown unit or name, out of range, pattern mismatch.
    """
    kind = spec.kind
    if spec.auto and raw == "auto":
        return None
    if kind == "quantity":
        if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
            raise ConfigError(
                f"expected {spec.dimension.article_name}, got {type_name(raw)}",
                key=key,
                value=raw,
                allowed=spec.type_text(),
            )
        return _quantity(spec, key, raw, raw, strict)
    if kind == "quantities":
        if not isinstance(raw, list) or len(raw) != spec.length:
            got = f"{len(raw)} values" if isinstance(raw, list) else type_name(raw)
            raise ConfigError(
                f"expected a list of {spec.length} values, got {got}",
                key=key,
                value=raw,
                allowed=spec.type_text(),
            )
        items = []
        for index, item in enumerate(raw):
            try:
                items.append(_quantity(spec, key, item, raw, strict))
            except ConfigError as exc:
                raise ConfigError(
                    f"item {index + 1} ({item!r}): {exc.reason}",
                    key=key,
                    value=raw,
                    allowed=exc.allowed,
                ) from None
        return tuple(items)
    if kind == "int":
        if isinstance(raw, float) and math.isfinite(raw) and raw.is_integer():
            raw = int(raw)
        if isinstance(raw, bool) or not isinstance(raw, int):
            raise ConfigError(
                f"expected an integer, got {type_name(raw)}",
                key=key,
                value=raw,
                allowed=spec.allowed(),
            )
        if not spec.in_range(raw):
            raise ConfigError(
                f"must be {spec.range_text()}",
                key=key,
                value=raw,
                allowed=spec.range_allowed(),
            )
        return raw
    if kind == "bool":
        if not isinstance(raw, bool):
            raise ConfigError(
                f"expected true or false, got {type_name(raw)}",
                key=key,
                value=raw,
                allowed="true or false (TOML booleans, without quotes)",
            )
        return raw
    if not isinstance(raw, str):
        raise ConfigError(
            f"expected a string, got {type_name(raw)}",
            key=key,
            value=raw,
            allowed=spec.type_text(),
        )
    if kind == "choice":
        if raw not in spec.choices:
            raise ConfigError(
                f"unknown name '{raw}'{suggestion(raw, spec.choices)}",
                key=key,
                value=raw,
                allowed=spec.type_text(),
            )
        return raw
    if kind == "path":
        if raw and base_dir is not None and not Path(raw).is_absolute():
            return str(base_dir / raw)
        return raw
    if spec.pattern is not None and re.fullmatch(spec.pattern, raw) is None:
        raise ConfigError(
            f"not {spec.pattern_text or 'matching ' + spec.pattern}",
            key=key,
            value=raw,
            allowed=spec.type_text(),
        )
    return raw


def key_suggestion(
    key: str, section: str, keys: tuple[str, ...], elsewhere: dict[str, tuple[str, ...]]
) -> str:
    """``" (did you mean 'run.end_time'?)"`` for an unknown key of ``[section]``, or ``""``.

    The same key in another section wins (``particles.end_time`` -> ``run.end_time``), then the
    closest key of the section itself, then the closest key of any other section.
    """
    for other, other_keys in elsewhere.items():
        if other != section and key in other_keys:
            return f" (did you mean '{other}.{key}'?)"
    own = suggestion(key, keys, prefix=f"{section}.")
    if own:
        return own
    dotted = [f"{o}.{k}" for o, ks in elsewhere.items() if o != section for k in ks]
    match = closest(key, [d.split(".", 1)[1] for d in dotted])
    if match is None:
        return ""
    return f" (did you mean '{next(d for d in dotted if d.endswith('.' + match))}'?)"


def convert_table(
    section_type: type[Section],
    table: dict[str, Any],
    base_dirs: dict[str, Path | None] | None = None,
    elsewhere: dict[str, tuple[str, ...]] | None = None,
) -> tuple[dict[str, Any], list[ConfigError]]:
    """Convert every key of one TOML table.

    Parameters
    ----------
    section_type : the section dataclass.
    table : the raw table.
    base_dirs : per key, the folder relative paths are taken from.
    elsewhere : the keys of every section by table name, for "did you mean" across sections.

    Returns
    -------
    values : converted values of the keys present and valid.
    errors : one :class:`ConfigError` per bad or unknown key.
    """
    specs = section_type.specs()
    name = section_type.NAME
    values: dict[str, Any] = {}
    errors: list[ConfigError] = []
    for key, raw in table.items():
        path = f"{name}.{key}"
        if key not in specs:
            hint = key_suggestion(key, name, tuple(specs), elsewhere or {})
            errors.append(
                ConfigError(
                    f"unknown key '{key}' in [{name}]{hint}",
                    key=path,
                    value=raw,
                    allowed=f"the keys of [{name}]: " + ", ".join(specs),
                )
            )
            continue
        try:
            values[key] = convert(specs[key], path, raw, (base_dirs or {}).get(key))
        except ConfigError as exc:
            errors.append(exc)
    return values, errors


def check_section(section: Section) -> list[ConfigError]:
    """Check every field of a constructed section against its spec, then its consistency rules.

    Used for sections built in Python (not read from a file), e.g. by ``dataclasses.replace``;
    values are SI, so numbers are checked as given.
    """
    errors: list[ConfigError] = []
    for key, spec in section.specs().items():
        value = getattr(section, key)
        if value is None and (spec.optional or spec.auto):
            continue
        raw = list(value) if spec.kind == "quantities" and isinstance(value, tuple) else value
        try:
            convert(spec, f"{section.NAME}.{key}", raw, strict=False)
        except ConfigError as exc:
            if exc.value is raw and "must be" in exc.reason:  # range error: show in units
                exc = ConfigError(
                    exc.reason, key=exc.key, value=spec.show(value), allowed=exc.allowed
                )
            errors.append(exc)
    return errors or section.issues()
