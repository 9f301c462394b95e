"""Unit parsing and formatting: hand-computed SI values, dimension checks, exact round trips."""

from __future__ import annotations

import random

import pytest

from aajet.config.dimensions import (
    ACCELERATION,
    DENSITY,
    DIMENSIONLESS,
    DYNAMIC_VISCOSITY,
    FREQUENCY,
    LENGTH,
    MASS_FLOW_RATE,
    PRESSURE,
    SPECIFIC_GAS_CONSTANT,
    TEMPERATURE,
    TIME,
    VELOCITY,
)
from aajet.config.units import UnitError, format_quantity, parse_quantity

PSI = 0.45359237 * 9.80665 / 0.0254**2  # lbf/in^2 from the exact definitions, Pa

EXAMPLES = [
    ("0.6 MPa", PRESSURE, 0.6e6),
    ("87 psi", PRESSURE, 599843.8845056),  # 87 * 6894.757293168 Pa
    ("6 bar", PRESSURE, 6.0e5),
    ("1 atm", PRESSURE, 101325.0),
    ("101325 Pa", PRESSURE, 101325.0),
    ("1e9 Pa", PRESSURE, 1.0e9),
    ("380 GPa", PRESSURE, 3.8e11),
    ("27 um", LENGTH, 27e-6),
    ("27 µm", LENGTH, 27e-6),  # micro sign U+00B5
    ("27 μm", LENGTH, 27e-6),  # Greek mu U+03BC
    ("0.28 mm", LENGTH, 0.28e-3),
    ("1.4e-3 m", LENGTH, 1.4e-3),
    ("0.04 g/s", MASS_FLOW_RATE, 4e-5),
    ("2.4 g/min", MASS_FLOW_RATE, 2.4e-3 / 60),
    ("293.15 K", TEMPERATURE, 293.15),
    ("20 degC", TEMPERATURE, 293.15),
    ("20 °C", TEMPERATURE, 293.15),
    ("68 degF", TEMPERATURE, 293.15),
    ("1.5 ms", TIME, 1.5e-3),
    ("10 us", TIME, 1e-5),
    ("3950 kg/m^3", DENSITY, 3950.0),
    ("3.95 g/cm^3", DENSITY, 3950.0),
    ("3.95 g cm**-3", DENSITY, 3950.0),
    ("5 m/s", VELOCITY, 5.0),
    ("18 km/h", VELOCITY, 5.0),
    ("9.81 m/s^2", ACCELERATION, 9.81),
    ("9.81 m s^-2", ACCELERATION, 9.81),
    ("9.81 m·s⁻²", ACCELERATION, 9.81),
    ("9.81 m/s²", ACCELERATION, 9.81),
    ("287.05 J/(kg K)", SPECIFIC_GAS_CONSTANT, 287.05),
    ("287.05 J/(kg*K)", SPECIFIC_GAS_CONSTANT, 287.05),
    ("287.05 m^2/(s^2 K)", SPECIFIC_GAS_CONSTANT, 287.05),
    ("1.716e-5 Pa s", DYNAMIC_VISCOSITY, 1.716e-5),
    ("1.716e-5 Pa*s", DYNAMIC_VISCOSITY, 1.716e-5),
    ("17.16 uPa s", DYNAMIC_VISCOSITY, 1.716e-5),
    ("5 kHz", FREQUENCY, 5e3),
    ("5 1/ms", FREQUENCY, 5e3),
    ("0.43MPa", PRESSURE, 0.43e6),
    ("  6 mbar ", PRESSURE, 600.0),
    ("5 %", DIMENSIONLESS, 0.05),
    ("5%", DIMENSIONLESS, 0.05),
    ("0.5", DIMENSIONLESS, 0.5),
    (0.5, DIMENSIONLESS, 0.5),
    (600000, PRESSURE, 6e5),
    (2.8e-4, LENGTH, 2.8e-4),
    ("-2.5 mm", LENGTH, -2.5e-3),
]


@pytest.mark.parametrize(("text", "dimension", "expected"), EXAMPLES)
def test_examples_against_hand_computed_si_values(text, dimension, expected):
    assert parse_quantity(text, dimension) == pytest.approx(expected, rel=1e-9, abs=0.0)


def test_psi_against_its_definition():
    assert parse_quantity("87 psi", PRESSURE) == pytest.approx(87 * PSI, rel=1e-12)
    assert parse_quantity("87 psi", PRESSURE) == pytest.approx(599843.8845056, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "dimension", "literal"),
    [
        ("0.28 mm", LENGTH, 0.28e-3),
        ("27 um", LENGTH, 27e-6),
        ("3.95 g/cm^3", DENSITY, 3950.0),
        ("0.6 MPa", PRESSURE, 0.6e6),
        ("1.5 ms", TIME, 1.5e-3),
        ("5 %", DIMENSIONLESS, 0.05),
    ],
)
def test_decimal_prefixes_give_the_literal_float_exactly(text, dimension, literal):
    assert parse_quantity(text, dimension) == literal


def test_dimension_given_by_name():
    assert parse_quantity("0.6 MPa", "pressure") == 0.6e6
    with pytest.raises(ValueError, match="unknown dimension"):
        parse_quantity("1 m", "lenght")


def test_wrong_dimension_names_unit_dimension_expected_and_examples():
    with pytest.raises(UnitError) as info:
        parse_quantity("0.28 MPa", LENGTH)
    message = str(info.value)
    for part in ("MPa", "a pressure (kg m^-1 s^-2)", "a length (m)", '"0.28 mm"', "number in m"):
        assert part in message
    assert info.value.dimension is LENGTH


@pytest.mark.parametrize(
    ("text", "dimension", "reason"),
    [
        ("0.6 MPaa", PRESSURE, "unknown unit 'MPaa'"),
        ("MPa", PRESSURE, "does not start with a number"),
        ("0.6 MPa Pa", PRESSURE, "is of dimension"),
        ("5 kg/", DENSITY, "expected a unit name"),
        ("5 (kg/m^3", DENSITY, "missing ')'"),
        ("5 m^x", LENGTH, "integer exponent"),
        ("5 m; s", LENGTH, "unexpected character"),
        ("5 %", LENGTH, "is a dimensionless number"),
        ("20 degC", PRESSURE, "is a temperature"),
        ("1e999 Pa", PRESSURE, "out of range"),
        (float("nan"), PRESSURE, "not a finite number"),
        (float("inf"), PRESSURE, "not a finite number"),
        (True, PRESSURE, "got bool"),
        ([1, 2], PRESSURE, "got list"),
    ],
)
def test_rejected_input(text, dimension, reason):
    with pytest.raises(UnitError) as info:
        parse_quantity(text, dimension)
    assert reason in info.value.reason


def test_offset_units_count_as_differences_in_compounds():
    # 1 J/(kg degC) is 1 J/(kg K): no offset inside a compound unit
    assert parse_quantity("287.05 J/(kg degC)", SPECIFIC_GAS_CONSTANT) == pytest.approx(287.05)


@pytest.mark.parametrize(
    ("value", "unit", "text"),
    [
        (0.28e-3, "mm", "0.28 mm"),
        (600000.0, "Pa", "600000 Pa"),
        (0.6e6, "MPa", "0.6 MPa"),
        (1.716e-5, "Pa s", "1.716e-5 Pa s"),
        (25e-6, "um", "25 um"),
        (0.05, "%", "5 %"),
        (293.15, "K", "293.15 K"),
        (1e9, "GPa", "1 GPa"),
        (1e-8, "s", "1e-8 s"),
        (0.0, "um", "0 um"),
        (0.5, "", "0.5"),
    ],
)
def test_format_quantity_is_short(value, unit, text):
    assert format_quantity(value, unit) == text


@pytest.mark.parametrize(
    ("unit", "dimension"),
    [
        ("mm", LENGTH),
        ("um", LENGTH),
        ("MPa", PRESSURE),
        ("psi", PRESSURE),
        ("g/s", MASS_FLOW_RATE),
        ("K", TEMPERATURE),
        ("degC", TEMPERATURE),
        ("%", DIMENSIONLESS),
        ("J/(kg K)", SPECIFIC_GAS_CONSTANT),
        ("kg/m^3", DENSITY),
    ],
)
def test_format_quantity_round_trips_exactly(unit, dimension):
    generator = random.Random(7)
    for _ in range(300):
        value = generator.uniform(0.0, 1.0) * 10.0 ** generator.randint(-9, 9)
        text = format_quantity(value, unit)
        assert parse_quantity(text, dimension) == value, text


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("1e999999999 Pa", "number out of range"),
        ("1e-999999999 Pa", "number out of range"),
        ("1 mPa^1000000000", "unit exponent 1000000000"),
        ("1 Pa^-13", "unit exponent -13"),
        ("1 Pa" + " " * 300, "longer than 200 characters"),
        ("1e308 GPa", "number out of range"),
    ],
)
def test_work_is_bounded_before_exact_arithmetic(text, reason):
    """Inputs that once hung the parser (exact powers of huge numbers) fail at once."""
    import time

    start = time.perf_counter()
    with pytest.raises(UnitError, match=reason):
        parse_quantity(text, PRESSURE)
    assert time.perf_counter() - start < 0.1


def test_twelfth_powers_still_parse():
    twelfth = LENGTH.__class__("length^12", (0, 12, 0, 0), "m^12")
    assert parse_quantity("1 mm^12", twelfth) == pytest.approx(1e-36, rel=1e-12)
