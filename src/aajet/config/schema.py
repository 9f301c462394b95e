"""Declarative field specifications of the case-file sections.

Each section is a frozen dataclass (module :mod:`aajet.config.sections`) whose fields are declared
with the helpers below (:func:`quantity`, :func:`integer`, :func:`flag`, :func:`text`,
:func:`path`, :func:`choice`, :func:`quantities`). They attach a :class:`FieldSpec` to the
dataclass field's metadata, so the loader, the validator, the TOML writer and the generated
reference (``docs/case_file.md``) all read one declaration. Dataclass values are SI floats.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, ClassVar

from aajet.config.dimensions import DIMENSIONLESS, Dimension
from aajet.config.errors import ConfigError
from aajet.config.units import format_number, format_quantity

KINDS = ("quantity", "quantities", "int", "bool", "str", "path", "choice")
"""Field kinds: a (dimensional or dimensionless) float, a fixed-length list of them, an integer,
a boolean, a string, a file-system path (relative to the case file), a model name."""


@dataclass(frozen=True)
class FieldSpec:
    """How one case-file key is read, checked, shown and documented.

    Attributes
    ----------
    kind : one of :data:`KINDS`.
    help : one-line description shown in ``show-config`` and the reference.
    dimension : the physical dimension of a quantity (``DIMENSIONLESS`` for plain numbers).
    unit : display unit of a quantity, e.g. ``"mm"`` (``""``: a plain number).
    minimum, maximum : allowed range in SI (``None``: unbounded).
    min_inclusive, max_inclusive : whether the bounds themselves are allowed.
    choices : allowed names of a ``choice`` field.
    length : number of items of a ``quantities`` field.
    optional : the key may be left unset (value ``None``).
    auto : the string ``"auto"`` is accepted and stored as ``None``.
    pattern : regular expression a ``str`` value must match in full.
    pattern_text : the pattern in words, for messages.
    examples : examples overriding those of the dimension in messages.
    """

    kind: str
    help: str
    dimension: Dimension = DIMENSIONLESS
    unit: str = ""
    minimum: float | None = None
    maximum: float | None = None
    min_inclusive: bool = True
    max_inclusive: bool = True
    choices: tuple[str, ...] = ()
    length: int | None = None
    optional: bool = False
    auto: bool = False
    pattern: str | None = None
    pattern_text: str = ""
    examples: tuple[str, ...] = ()

    @property
    def bare_si(self) -> bool:
        """Whether a number written without a unit is accepted (and taken in SI units).

        True for dimensionless quantities and for those whose display unit is the SI unit of
        their dimension (``"s"`` for a time step, ``"K"``, ``"kg/m^3"``, ``"m/s"``): a bare
        number there reads as users write it. Where the display unit differs (``mm``, ``MPa``,
        ``g/s``, ``ms``), a bare number would silently be metres, pascals or kg/s, so the unit
        must be written; zero needs none.
        """
        if self.kind not in ("quantity", "quantities"):
            return False
        return not any(self.dimension.vector) or self.unit == self.dimension.si_unit

    def show(self, value: Any) -> Any:
        """Return an SI value as users write it (``"0.28 mm"``, ``["25 um", ...]``, ``1.5``)."""
        if value is None:
            return "auto" if self.auto else None
        if self.kind == "quantities":
            return [self._show_one(v) for v in value]
        if self.kind == "quantity":
            return self._show_one(value)
        return value

    def _show_one(self, value: float) -> Any:
        if self.unit:
            return format_quantity(value, self.unit)
        return float(value)

    def bound_text(self, bound: float) -> str:
        """Return a bound in the display unit, e.g. ``"10 mm"`` (``"0"`` for zero)."""
        if self.unit and bound != 0:
            text = format_quantity(bound, self.unit)
            number = text.split()[0]
            if ("e" in number or abs(float(number)) >= 1e4) and self.dimension.si_unit:
                return format_quantity(bound, self.dimension.si_unit)  # "10 s", not "10000 ms"
            return text
        return format_number(float(bound))

    def range_text(self) -> str:
        """Return the allowed range in words, e.g. ``"in (0, 10 mm]"`` or ``">= 1"`` (or ``""``)."""
        low, high = self.minimum, self.maximum
        if low is not None and high is not None:
            left = "[" if self.min_inclusive else "("
            right = "]" if self.max_inclusive else ")"
            return f"in {left}{self.bound_text(low)}, {self.bound_text(high)}{right}"
        if low is not None:
            return f"{'>=' if self.min_inclusive else '>'} {self.bound_text(low)}"
        if high is not None:
            return f"{'<=' if self.max_inclusive else '<'} {self.bound_text(high)}"
        return ""

    def in_range(self, value: float) -> bool:
        """Whether an SI value lies within :attr:`minimum` / :attr:`maximum`."""
        if self.minimum is not None:
            if value < self.minimum or (value == self.minimum and not self.min_inclusive):
                return False
        if self.maximum is not None:
            if value > self.maximum or (value == self.maximum and not self.max_inclusive):
                return False
        return True

    def type_text(self) -> str:
        """Return what a value of this field looks like, without its range."""
        if self.kind == "quantity":
            text = self.dimension.allowed(self.examples, self.bare_si)
        elif self.kind == "quantities":
            each = self.dimension.allowed(self.examples, self.bare_si)
            text = f"a list of {self.length} values, each {each}"
        elif self.kind == "choice":
            text = "one of " + ", ".join(f'"{c}"' for c in self.choices)
        elif self.kind == "int":
            text = "an integer"
        elif self.kind == "bool":
            text = "true or false"
        elif self.kind == "path":
            text = "a path to a file or directory (relative to the case file)"
        else:
            text = f"a string of {self.pattern_text}" if self.pattern_text else "a string"
        if self.auto:
            text = f'"auto" or {text}'
        return text

    def range_allowed(self) -> str:
        """Return the range with the kind of value, e.g. ``"a length in (0, 10 mm]"``."""
        what = {"quantity": self.dimension.article_name, "int": "an integer"}.get(
            self.kind, "each value"
        )
        if self.kind == "quantity" and self.dimension is DIMENSIONLESS:
            what = "a number"
        return f"{what} {self.range_text()}"

    def allowed(self) -> str:
        """Return everything accepted, in words (type and range)."""
        range_text = self.range_text()
        return f"{self.type_text()}, {range_text}" if range_text else self.type_text()


def _range(
    gt: float | None, ge: float | None, lt: float | None, le: float | None
) -> dict[str, Any]:
    if gt is not None and ge is not None or lt is not None and le is not None:
        raise ValueError("give at most one lower (gt/ge) and one upper (lt/le) bound")
    return {
        "minimum": gt if gt is not None else ge,
        "min_inclusive": gt is None,
        "maximum": lt if lt is not None else le,
        "max_inclusive": lt is None,
    }


def _field(default: Any, spec: FieldSpec) -> Any:
    return dataclasses.field(default=default, metadata={"spec": spec})


def quantity(
    default: float | None,
    dimension: Dimension,
    unit: str,
    help: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    optional: bool = False,
    auto: bool = False,
    examples: tuple[str, ...] = (),
) -> Any:
    """Declare a float field given in units (SI in the dataclass); bounds in SI."""
    spec = FieldSpec(
        "quantity",
        help,
        dimension,
        unit,
        optional=optional,
        auto=auto,
        examples=examples,
        **_range(gt, ge, lt, le),
    )
    return _field(default, spec)


def quantities(
    default: tuple[float, ...],
    dimension: Dimension,
    unit: str,
    help: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
) -> Any:
    """Declare a fixed-length tuple of quantities (e.g. three cell sizes); bounds per item, SI."""
    spec = FieldSpec(
        "quantities", help, dimension, unit, length=len(default), **_range(gt, ge, lt, le)
    )
    return _field(tuple(default), spec)


def integer(default: int, help: str, *, ge: int | None = None, le: int | None = None) -> Any:
    """Declare an integer field with an inclusive range."""
    return _field(default, FieldSpec("int", help, **_range(None, ge, None, le)))


def flag(default: bool, help: str) -> Any:
    """Declare a boolean field."""
    return _field(default, FieldSpec("bool", help))


def text(default: str, help: str, *, pattern: str | None = None, pattern_text: str = "") -> Any:
    """Declare a free string field, optionally restricted to a regular expression."""
    return _field(default, FieldSpec("str", help, pattern=pattern, pattern_text=pattern_text))


def path(default: str, help: str) -> Any:
    """Declare a file-system path field; a relative path in a case file is taken from its folder."""
    return _field(default, FieldSpec("path", help))


def choice(default: str, choices: tuple[str, ...], help: str) -> Any:
    """Declare a model-name field; ``choices`` are the registered names."""
    if default not in choices:
        raise ValueError(f"default {default!r} not among {choices}")
    return _field(default, FieldSpec("choice", help, choices=tuple(choices)))


class Section:
    """Behaviour shared by the section dataclasses.

    Subclasses are frozen dataclasses declaring ``NAME`` (the TOML table), ``TITLE`` (one line for
    the reference), ``RULES`` (the consistency rules of :meth:`issues`, in words) and fields made
    with the helpers of this module.
    """

    NAME: ClassVar[str] = ""
    TITLE: ClassVar[str] = ""
    RULES: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def specs(cls) -> dict[str, FieldSpec]:
        """Return the field specifications by key, in declaration order."""
        return {f.name: f.metadata["spec"] for f in dataclasses.fields(cls)}  # type: ignore[arg-type]

    def issues(self) -> list[ConfigError]:
        """Return the violated consistency rules of this section (none by default)."""
        return []

    def error(self, key: str, reason: str, allowed: str | None = None) -> ConfigError:
        """Return a :class:`ConfigError` about ``key`` of this section, showing its value."""
        spec = self.specs()[key]
        return ConfigError(
            reason, key=f"{self.NAME}.{key}", value=spec.show(getattr(self, key)), allowed=allowed
        )

    def shown(self, key: str) -> str:
        """Return ``"section.key = value"`` for use inside messages about other keys."""
        value = self.specs()[key].show(getattr(self, key))
        return f"{self.NAME}.{key} = {value!r}"
