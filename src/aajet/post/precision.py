"""Numbers written with the precision their statistics support.

A value with a standard error is written as ``value ± error`` with the error rounded to two
significant digits and the value to the same decimal place (the convention of the Particle Data
Group, *Review of Particle Physics*, "Rounding", simplified to two digits throughout): a
centreline velocity 94.3128 m/s with standard error 0.8371 m/s is ``94.31 ± 0.84 m/s``, and
G*_max = 0.005758 ± 0.00398 1/m is ``0.0058 ± 0.0040 1/m``, not the four or more digits that the
float carries. A value without an error is written with three significant digits. A missing
value (None or NaN) is written as ``not evaluable``.
"""

from __future__ import annotations

import math
from typing import Any

#: What a missing value reads as.
NOT_EVALUABLE = "not evaluable"

#: Significant digits of a standard error, and of a value without one.
ERROR_DIGITS = 2
VALUE_DIGITS = 3


def _finite(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def significant(value: Any, digits: int = VALUE_DIGITS, scale: float = 1.0) -> str:
    """``value × scale`` with ``digits`` significant digits; ``not evaluable`` if missing.

    Integers are written in full with thousands separators (``4,820``).
    """
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int) and scale == 1.0:
        return f"{value:,}"
    if not _finite(value):
        return NOT_EVALUABLE
    v = float(value) * scale
    if v == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(v)))
    if -4 <= exponent < 6:
        decimals = max(digits - 1 - exponent, 0)
        return f"{round(v, decimals):,.{decimals}f}"
    return f"{v:.{digits - 1}e}"


def decimals_of(error: float, digits: int = ERROR_DIGITS) -> int:
    """Decimal places that show ``error`` with ``digits`` significant digits (may be < 0)."""
    return digits - 1 - math.floor(math.log10(abs(error)))


def with_error(
    value: Any, error: Any = None, unit: str = "", scale: float = 1.0, signed: bool = False
) -> str:
    """``'94.31 ± 0.84 m/s'``: value and standard error, both × ``scale``, rounded together.

    Parameters
    ----------
    value, error : float or None
        The value and its standard error (in SI units before ``scale``); an error that is
        missing, NaN or zero gives the value with three significant digits.
    unit : str
        Appended after a space (none when empty).
    scale : float
        Display factor (e.g. 1e3 for m → mm).
    signed : bool
        Write a ``+`` before a positive value (deviations).
    """
    text = _with_error(value, error, unit, scale)
    if signed and _finite(value) and float(value) > 0.0:
        return "+" + text
    return text


def _with_error(value: Any, error: Any, unit: str, scale: float) -> str:
    suffix = f" {unit}" if unit else ""
    if not _finite(value):
        return NOT_EVALUABLE
    v = float(value) * scale
    if not _finite(error) or float(error) == 0.0:
        return significant(v) + suffix
    e = abs(float(error) * scale)
    if v != 0.0 and e < 1e-6 * abs(v):  # an error at round-off level: not worth its digits
        return f"{significant(v, 6)} ± {significant(e, ERROR_DIGITS)}{suffix}"
    d = decimals_of(e)
    if d > 0:
        if round(v, d) == 0.0:
            v = 0.0  # no "-0.000": a value that rounds to zero has no sign
        return f"{v:,.{d}f} ± {e:.{d}f}{suffix}"
    step = 10.0 ** (-d)  # round to tens, hundreds, ... when the error is that large
    return f"{round(v / step) * step:,.0f} ± {round(e / step) * step:,.0f}{suffix}"
