"""Physical dimensions: exponent vectors of (kg, m, s, K) with the words used in messages."""

from __future__ import annotations

from dataclasses import dataclass

Vector = tuple[int, int, int, int]
"""Exponents of the base units (kg, m, s, K)."""

_BASE_SYMBOLS = ("kg", "m", "s", "K")


def vector_text(vector: Vector) -> str:
    """Return a dimension vector in base units, e.g. ``kg m^-1 s^-2`` (``1`` if dimensionless)."""
    parts = []
    for symbol, exponent in zip(_BASE_SYMBOLS, vector, strict=True):
        if exponent == 1:
            parts.append(symbol)
        elif exponent:
            parts.append(f"{symbol}^{exponent}")
    return " ".join(parts) or "1"


@dataclass(frozen=True)
class Dimension:
    """A physical dimension with the words and examples used in messages.

    Attributes
    ----------
    name : e.g. ``"pressure"``.
    vector : exponents of (kg, m, s, K).
    si_unit : the SI unit a plain number is taken in, e.g. ``"Pa"``.
    examples : quantity strings shown to users, e.g. ``("0.6 MPa", "87 psi")``.
    """

    name: str
    vector: Vector
    si_unit: str
    examples: tuple[str, ...] = ()

    @property
    def article_name(self) -> str:
        """The name with its indefinite article, e.g. ``"a pressure"``."""
        article = "an" if self.name[:1] in "aeiou" else "a"
        return f"{article} {self.name}"

    def describe(self) -> str:
        """Return e.g. ``"a pressure (kg m^-1 s^-2)"``."""
        return f"{self.article_name} ({vector_text(self.vector)})"

    def allowed(self, examples: tuple[str, ...] = (), bare_si: bool = True) -> str:
        """Return what a user may write: ``a pressure such as "0.6 MPa" ... or a number in Pa``.

        Parameters
        ----------
        examples : overrides :attr:`examples` when given.
        bare_si : whether a number without a unit (taken in :attr:`si_unit`) is accepted.
        """
        shown = ", ".join(f'"{e}"' for e in (examples or self.examples))
        if not any(self.vector):
            return 'a number such as 0.5 or a percentage such as "5 %"'
        if not bare_si:
            return f"{self.article_name} with its unit, such as {shown}"
        return f"{self.article_name} such as {shown} or a number in {self.si_unit}"


def _dimension(name: str, vector: Vector, si_unit: str, *examples: str) -> Dimension:
    return Dimension(name, vector, si_unit, examples)


DIMENSIONLESS = _dimension("dimensionless number", (0, 0, 0, 0), "", "0.5", "5 %")
LENGTH = _dimension("length", (0, 1, 0, 0), "m", "0.28 mm", "27 um", "1.4e-3 m")
MASS = _dimension("mass", (1, 0, 0, 0), "kg", "4e-11 kg", "1 mg")
TIME = _dimension("time", (0, 0, 1, 0), "s", "1.5 ms", "10 us", "1e-8 s")
TEMPERATURE = _dimension("temperature", (0, 0, 0, 1), "K", "293.15 K", "20 degC")
PRESSURE = _dimension("pressure", (1, -1, -2, 0), "Pa", "0.6 MPa", "87 psi", "6 bar")
VELOCITY = _dimension("velocity", (0, 1, -1, 0), "m/s", "5 m/s", "300 mm/s")
ACCELERATION = _dimension("acceleration", (0, 1, -2, 0), "m/s^2", "9.81 m/s^2")
DENSITY = _dimension("density", (1, -3, 0, 0), "kg/m^3", "3950 kg/m^3", "3.95 g/cm^3")
MASS_FLOW_RATE = _dimension("mass flow rate", (1, 0, -1, 0), "kg/s", "0.04 g/s", "2.4 g/min")
DYNAMIC_VISCOSITY = _dimension("dynamic viscosity", (1, -1, -1, 0), "Pa s", "1.716e-5 Pa s")
SPECIFIC_GAS_CONSTANT = _dimension(
    "specific gas constant", (0, 2, -2, -1), "J/(kg K)", "287.05 J/(kg K)"
)
FORCE = _dimension("force", (1, 1, -2, 0), "N", "1 N")
ENERGY = _dimension("energy", (1, 2, -2, 0), "J", "1 J")
POWER = _dimension("power", (1, 2, -3, 0), "W", "1 W")
FREQUENCY = _dimension("frequency", (0, 0, -1, 0), "Hz", "1 kHz")
AREA = _dimension("area", (0, 2, 0, 0), "m^2", "1 mm^2")
VOLUME = _dimension("volume", (0, 3, 0, 0), "m^3", "1 L")

DIMENSIONS: dict[str, Dimension] = {
    d.name: d
    for d in (
        DIMENSIONLESS,
        LENGTH,
        MASS,
        TIME,
        TEMPERATURE,
        PRESSURE,
        VELOCITY,
        ACCELERATION,
        DENSITY,
        MASS_FLOW_RATE,
        DYNAMIC_VISCOSITY,
        SPECIFIC_GAS_CONSTANT,
        FORCE,
        ENERGY,
        POWER,
        FREQUENCY,
        AREA,
        VOLUME,
    )
}
"""Named dimensions by name; used to name the dimension of a wrong unit in messages."""
