"""Physical quantities written with units: ``"0.6 MPa"`` -> ``600000.0`` (SI).

A small, dependency-free parser. A quantity is a number optionally followed by a unit expression:
unit names with SI prefixes (``mm``, ``um``, ``µm``, ``GPa``), multiplied by ``*``, ``·`` or a
space, divided by ``/``, raised to integer powers by ``^``, ``**`` or ``²``/``³``, grouped with
parentheses (``J/(kg K)``, ``kg/m^3``, ``m s^-2``). Every unit reduces to a factor and a dimension
vector of exponents of (kg, m, s, K); the dimension must match the one the caller expects.
Temperatures written in ``degC``/``°C`` (or ``degF``) on their own are converted with their offset
(20 degC -> 293.15 K); inside a compound unit they count as temperature differences.

Arithmetic is exact (``fractions.Fraction``), so ``"0.28 mm"`` gives the same float as the literal
``0.28e-3`` and :func:`format_quantity` can always find a short string that parses back to the
identical float. Because exact arithmetic grows with the numbers, the work is bounded before
it starts: a quantity text has at most :data:`MAX_TEXT_LENGTH` characters, the decimal exponent
of its number lies within ± :data:`MAX_DECIMAL_EXPONENT` and every unit exponent within
± :data:`MAX_UNIT_EXPONENT`; anything else is refused at once (``"1e999999999 Pa"``,
``"1 mPa^1000000000"``) instead of being computed.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation, localcontext
from fractions import Fraction

from aajet.config.dimensions import (
    DIMENSIONLESS,
    DIMENSIONS,
    ENERGY,
    FORCE,
    FREQUENCY,
    LENGTH,
    MASS,
    POWER,
    PRESSURE,
    TEMPERATURE,
    TIME,
    VOLUME,
    Dimension,
    Vector,
    vector_text,
)

#: Longest quantity text accepted (characters).
MAX_TEXT_LENGTH = 200

#: Largest |decimal exponent| of the number of a quantity (floats end near 1e±308).
MAX_DECIMAL_EXPONENT = 400

#: Largest |exponent| of a unit (``m^3``, ``s^-2``; no physical unit needs more than a few).
MAX_UNIT_EXPONENT = 12


class UnitError(ValueError):
    """A quantity string could not be parsed or has the wrong dimension.

    Attributes
    ----------
    text : the offending input.
    reason : why it was rejected, e.g. ``unknown unit 'MPaa'``.
    dimension : the expected :class:`Dimension`.
    """

    def __init__(self, text: object, reason: str, dimension: Dimension) -> None:
        self.text = text
        self.reason = reason
        self.dimension = dimension
        super().__init__(f"{text!r}: {reason}; expected {dimension.allowed()}")


@dataclass(frozen=True)
class _Unit:
    factor: Fraction
    vector: Vector
    prefixable: bool
    offset: Fraction = Fraction(0)


_LB = Fraction("0.45359237")  # avoirdupois pound, kg (exact by definition)
_LBF = _LB * Fraction("9.80665")  # pound-force, N
_INCH = Fraction("0.0254")  # m

UNITS: dict[str, _Unit] = {
    "m": _Unit(Fraction(1), LENGTH.vector, True),
    "g": _Unit(Fraction(1, 1000), MASS.vector, True),
    "s": _Unit(Fraction(1), TIME.vector, True),
    "K": _Unit(Fraction(1), TEMPERATURE.vector, True),
    "Pa": _Unit(Fraction(1), PRESSURE.vector, True),
    "N": _Unit(Fraction(1), FORCE.vector, True),
    "J": _Unit(Fraction(1), ENERGY.vector, True),
    "W": _Unit(Fraction(1), POWER.vector, True),
    "Hz": _Unit(Fraction(1), FREQUENCY.vector, True),
    "L": _Unit(Fraction(1, 1000), VOLUME.vector, True),
    "l": _Unit(Fraction(1, 1000), VOLUME.vector, True),
    "bar": _Unit(Fraction(10**5), PRESSURE.vector, True),
    "atm": _Unit(Fraction(101325), PRESSURE.vector, False),
    "Torr": _Unit(Fraction(101325, 760), PRESSURE.vector, False),
    "psi": _Unit(_LBF / _INCH**2, PRESSURE.vector, False),
    "min": _Unit(Fraction(60), TIME.vector, False),
    "h": _Unit(Fraction(3600), TIME.vector, False),
    "in": _Unit(_INCH, LENGTH.vector, False),
    "ft": _Unit(12 * _INCH, LENGTH.vector, False),
    "lb": _Unit(_LB, MASS.vector, False),
    "lbf": _Unit(_LBF, FORCE.vector, False),
    "degC": _Unit(Fraction(1), TEMPERATURE.vector, False, Fraction("273.15")),
    "°C": _Unit(Fraction(1), TEMPERATURE.vector, False, Fraction("273.15")),
    "degF": _Unit(Fraction(5, 9), TEMPERATURE.vector, False, Fraction("459.67") * Fraction(5, 9)),
    "°F": _Unit(Fraction(5, 9), TEMPERATURE.vector, False, Fraction("459.67") * Fraction(5, 9)),
    "%": _Unit(Fraction(1, 100), DIMENSIONLESS.vector, False),
}
"""Unit names: factor to SI, dimension vector, whether SI prefixes apply, temperature offset."""

PREFIXES: dict[str, Fraction] = {
    "Y": Fraction(10) ** 24,
    "Z": Fraction(10) ** 21,
    "E": Fraction(10) ** 18,
    "P": Fraction(10) ** 15,
    "T": Fraction(10) ** 12,
    "G": Fraction(10) ** 9,
    "M": Fraction(10) ** 6,
    "k": Fraction(10) ** 3,
    "h": Fraction(10) ** 2,
    "da": Fraction(10),
    "d": Fraction(10) ** -1,
    "c": Fraction(10) ** -2,
    "m": Fraction(10) ** -3,
    "u": Fraction(10) ** -6,
    "µ": Fraction(10) ** -6,
    "μ": Fraction(10) ** -6,
    "n": Fraction(10) ** -9,
    "p": Fraction(10) ** -12,
    "f": Fraction(10) ** -15,
    "a": Fraction(10) ** -18,
}
"""SI prefixes; ``u``, ``µ`` (micro sign) and ``μ`` (Greek mu) all mean micro."""

_NUMBER = re.compile(r"\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$", re.S)
_TOKEN = re.compile(
    r"\s*(?:(?P<name>[A-Za-zµμ°%]+)|(?P<int>\d+)|(?P<op>\*\*|[*/^()·⋅+-])"
    r"|(?P<sup>⁻?[⁰¹²³⁴⁵⁶⁷⁸⁹]+))"
)
_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")


def _lookup(name: str) -> _Unit:
    """Resolve one unit name, with an optional SI prefix; raise ``ValueError`` if unknown."""
    if name in UNITS:
        return UNITS[name]
    for prefix in sorted(PREFIXES, key=len, reverse=True):
        rest = name[len(prefix) :]
        if name.startswith(prefix) and rest in UNITS and UNITS[rest].prefixable:
            unit = UNITS[rest]
            return _Unit(PREFIXES[prefix] * unit.factor, unit.vector, False)
    raise ValueError(f"unknown unit '{name}'")


class _UnitParser:
    """Recursive-descent parser of a unit expression into (factor, vector)."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.tokens: list[tuple[str, str]] = []
        position = 0
        while position < len(text):
            match = _TOKEN.match(text, position)
            if match is None or match.end() == position:
                rest = text[position:].lstrip()
                if not rest:
                    break
                raise ValueError(f"unexpected character {rest[0]!r} in unit '{text}'")
            kind = match.lastgroup or ""
            self.tokens.append((kind, match.group(kind)))
            position = match.end()
        self.index = 0

    def _peek(self) -> tuple[str, str]:
        return self.tokens[self.index] if self.index < len(self.tokens) else ("end", "")

    def _take(self) -> tuple[str, str]:
        token = self._peek()
        self.index += 1
        return token

    def parse(self) -> tuple[Fraction, Vector]:
        factor, vector = self._expression()
        if self._peek()[0] != "end":
            raise ValueError(f"unexpected {self._peek()[1]!r} in unit '{self.text}'")
        return factor, vector

    def _expression(self) -> tuple[Fraction, Vector]:
        factor, vector = self._term()
        while True:
            kind, value = self._peek()
            if kind == "op" and value in ("*", "·", "⋅", "/"):
                self._take()
                other_factor, other_vector = self._term()
                sign = -1 if value == "/" else 1
            elif kind == "name" or (kind == "op" and value == "("):  # juxtaposition: "Pa s"
                other_factor, other_vector = self._term()
                sign = 1
            else:
                return factor, vector
            factor *= other_factor**sign
            vector = tuple(a + sign * b for a, b in zip(vector, other_vector, strict=True))

    def _term(self) -> tuple[Fraction, Vector]:
        kind, value = self._take()
        if kind == "name":
            unit = _lookup(value)
            factor, vector = unit.factor, unit.vector
        elif kind == "int" and value == "1":  # "1/s"
            factor, vector = Fraction(1), DIMENSIONLESS.vector
        elif kind == "op" and value == "(":
            factor, vector = self._expression()
            if self._take() != ("op", ")"):
                raise ValueError(f"missing ')' in unit '{self.text}'")
        else:
            raise ValueError(f"expected a unit name in '{self.text}', found {value or 'the end'!r}")
        exponent = self._exponent()
        return factor**exponent, tuple(exponent * v for v in vector)  # type: ignore[return-value]

    def _exponent(self) -> int:
        kind, value = self._peek()
        if kind == "sup":
            self._take()
            return self._bounded(int(value.translate(_SUPERSCRIPTS)))
        if not (kind == "op" and value in ("^", "**")):
            return 1
        self._take()
        parenthesised = self._peek() == ("op", "(")
        if parenthesised:
            self._take()
        sign = 1
        if self._peek()[0] == "op" and self._peek()[1] in "+-":
            sign = -1 if self._take()[1] == "-" else 1
        kind, value = self._take()
        if kind != "int":
            raise ValueError(f"expected an integer exponent in unit '{self.text}'")
        if parenthesised and self._take() != ("op", ")"):
            raise ValueError(f"missing ')' in unit '{self.text}'")
        return self._bounded(sign * int(value))

    def _bounded(self, exponent: int) -> int:
        if abs(exponent) > MAX_UNIT_EXPONENT:
            raise ValueError(
                f"unit exponent {exponent} in '{self.text}' is out of range "
                f"(at most ±{MAX_UNIT_EXPONENT})"
            )
        return exponent


def parse_unit(unit: str) -> tuple[Fraction, Vector, Fraction]:
    """Parse a unit expression.

    Parameters
    ----------
    unit : e.g. ``"g/cm^3"``; ``""`` is the dimensionless unit 1.

    Returns
    -------
    factor : exact factor to SI.
    vector : dimension exponents of (kg, m, s, K).
    offset : additive offset to SI (only for a lone ``degC``/``degF``), in K.

    Raises
    ------
    ValueError : unknown unit name or malformed expression.
    """
    unit = unit.strip()
    if not unit:
        return Fraction(1), DIMENSIONLESS.vector, Fraction(0)
    if unit in UNITS and UNITS[unit].offset:
        entry = UNITS[unit]
        return entry.factor, entry.vector, entry.offset
    factor, vector = _UnitParser(unit).parse()
    return factor, vector, Fraction(0)


def _named(vector: Vector) -> str:
    for dimension in DIMENSIONS.values():
        if dimension.vector == vector:
            return dimension.describe()
    return f"of dimension {vector_text(vector)}"


def _as_dimension(dimension: Dimension | str) -> Dimension:
    if isinstance(dimension, Dimension):
        return dimension
    try:
        return DIMENSIONS[dimension]
    except KeyError:
        raise ValueError(f"unknown dimension {dimension!r}; known: {sorted(DIMENSIONS)}") from None


def parse_quantity(value: str | float | int, dimension: Dimension | str) -> float:
    """Convert a number or a quantity string to a float in SI units.

    Parameters
    ----------
    value : a plain number or a number without unit as a string (taken as SI, e.g. Pa for a
        pressure), or a string such as
        ``"0.6 MPa"``, ``"27 um"``, ``"20 degC"``, ``"3.95 g/cm^3"``, ``"5 %"``.
    dimension : the expected :class:`Dimension` (or its name, e.g. ``"pressure"``).

    Returns
    -------
    The value in SI units (kg, m, s, K and their products).

    Raises
    ------
    UnitError : not a number, unknown unit, malformed unit, wrong dimension, not finite.
    """
    expected = _as_dimension(dimension)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise UnitError(
            value, f"expected a number or a string, got {type(value).__name__}", expected
        )
    if not isinstance(value, str):
        try:
            result = float(value)
        except OverflowError:  # an integer beyond the float range
            raise UnitError(value, "number out of range", expected) from None
    else:
        if len(value) > MAX_TEXT_LENGTH:
            raise UnitError(
                value[:40] + "...", f"longer than {MAX_TEXT_LENGTH} characters", expected
            )
        match = _NUMBER.match(value)
        if match is None:
            raise UnitError(value, "does not start with a number", expected)
        number, unit = match.groups()
        _check_decimal_exponent(value, number, expected)
        try:
            factor, vector, offset = parse_unit(unit)
        except ValueError as exc:
            raise UnitError(value, str(exc), expected) from None
        if unit and vector != expected.vector:  # a bare number is taken in SI units
            raise UnitError(
                value, f"unit '{unit}' is {_named(vector)}, not {expected.describe()}", expected
            )
        try:
            result = float(Fraction(Decimal(number)) * factor + offset)
        except (OverflowError, InvalidOperation):
            raise UnitError(value, "number out of range", expected) from None
    if not math.isfinite(result):
        raise UnitError(value, "not a finite number", expected)
    return result


def _check_decimal_exponent(text: str, number: str, expected: Dimension) -> None:
    """Refuse a number whose decimal exponent is beyond :data:`MAX_DECIMAL_EXPONENT`.

    Checked on the text, before any exact arithmetic: ``Fraction(Decimal("1e999999999"))``
    would build a billion-digit integer.
    """
    adjusted = Decimal(number).adjusted()  # cheap: reads the exponent, builds no integer
    if abs(adjusted) > MAX_DECIMAL_EXPONENT:
        raise UnitError(
            text,
            f"number out of range (magnitude 1e{adjusted}; floats end near 1e±308)",
            expected,
        )


def _decimal_text(number: Decimal) -> str:
    """Short text of a decimal: positional for 1e-4 <= |x| < 1e7, else ``1.716e-5`` style."""
    number = number.normalize()
    if number.is_zero():
        return "0"
    exponent = number.adjusted()
    if -4 <= exponent < 7:
        return format(number, "f")
    mantissa = format(number.scaleb(-exponent).normalize(), "f")
    return f"{mantissa}e{exponent}"


def format_number(value: float) -> str:
    """Return the shortest decimal text of a float that converts back to the same float."""
    for digits in range(1, 18):
        with localcontext() as context:
            context.prec = digits
            candidate = +Decimal(value)
        if float(candidate) == value:
            return _decimal_text(candidate)
    return repr(value)  # pragma: no cover - 17 digits always round-trip


def format_quantity(value: float, unit: str) -> str:
    """Format an SI value in a display unit so that :func:`parse_quantity` returns it exactly.

    Parameters
    ----------
    value : the SI value.
    unit : the display unit, e.g. ``"mm"``; ``""`` for a plain number.

    Returns
    -------
    e.g. ``"0.28 mm"``; falls back to the SI unit's plain number if no short exact text exists.
    """
    factor, _, offset = parse_unit(unit)
    exact = (Fraction(value) - offset) / factor
    for digits in range(1, 18):
        with localcontext() as context:
            context.prec = digits
            candidate = Decimal(exact.numerator) / Decimal(exact.denominator)
        if float(Fraction(candidate) * factor + offset) == value:
            text = _decimal_text(candidate)
            return f"{text} {unit}" if unit else text
    return format_number(value)
