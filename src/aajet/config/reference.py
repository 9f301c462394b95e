"""The case-file reference (``docs/case_file.md``), generated from the schema.

Regenerate the committed document with::

    python -m aajet.config.reference > docs/case_file.md

A unit test checks that the committed file equals :func:`case_file_reference_markdown`.
"""

from __future__ import annotations

import sys

from aajet.config.case import Case
from aajet.config.dimensions import DIMENSIONLESS, vector_text
from aajet.config.dump import toml_value
from aajet.config.schema import FieldSpec
from aajet.config.sections import SECTION_TYPES
from aajet.config.units import PREFIXES, UNITS

_INTRO = """\
A case is a TOML file of the sections below. Every key is optional: a missing key takes the default
shown (the built-in quickstart is the bundled file `quickstart`, not these defaults); a file
with no keys at all is refused, and a file without `[case] name` is named after the file. Check
a file with
`aajet check case.toml`; see every resolved value with `aajet show-config case.toml`; change single
values on the command line with `--set SECTION.KEY=VALUE` (repeatable), for example
`--set gas.inlet_total_pressure="0.43 MPa"` or `--set coupling.support_factor=2.5`.

Unknown sections and keys, unknown model names, wrong units and out-of-range values are errors,
reported all at once with the key, the value and what is allowed. Values marked ASSUMED are
defaults the paper does not give (see `docs/physics.md`, §3)."""

_UNITS_TEXT = """\
A quantity is a string of a number and a unit: `"0.6 MPa"`, `"87 psi"`, `"27 um"`, `"27 µm"`,
`"3.95 g/cm^3"`, `"2.4 g/min"`,
`"287.05 J/(kg K)"`, `"9.81 m/s^2"`. Units combine with `*`, `·` or a space, `/`, powers `^` or
`**` (integer, may be negative) and parentheses; SI prefixes apply where marked. A temperature
given alone in `degC`/`°C` or `degF` is converted with its offset (`"20 degC"` = 293.15 K).
Dimensionless numbers also accept a percentage (`"5 %"` = 0.05). A unit of the wrong dimension
is rejected.

Bare numbers (no unit) are SI, and are accepted only where the key's display unit is the SI unit
(marked "bare number: SI" below: `293.15` K, `1e-8` s, `3950` kg/m^3) or the value is 0; an accepted
bare number is echoed with its unit when the case is read. Elsewhere the unit must be written:
`nozzle_diameter = 0.28` would be 0.28 m, and is refused with that explanation. Numbers are bounded:
at most 200 characters, decimal exponents within ±400, unit exponents within ±12."""


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _type_cell(spec: FieldSpec) -> str:
    if spec.kind in ("quantity", "quantities"):
        dimension = spec.dimension
        what = "number" if dimension is DIMENSIONLESS else f"{dimension.name} ({dimension.si_unit})"
        if spec.kind == "quantities":
            what = f"list of {spec.length}: {what}"
        if spec.auto:
            what = f'"auto" or {what}'
        if dimension is not DIMENSIONLESS:
            what += "; bare number: SI" if spec.bare_si else "; unit required"
        return f"{what}, {spec.range_text()}" if spec.range_text() else what
    if spec.kind == "choice":
        return " | ".join(f"`{c}`" for c in spec.choices)
    if spec.kind == "int":
        return f"integer, {spec.range_text()}" if spec.range_text() else "integer"
    if spec.kind == "bool":
        return "`true` | `false`"
    if spec.kind == "path":
        return "path (relative to the case file)"
    return f"string: {spec.pattern_text}" if spec.pattern_text else "string"


def _units_table() -> list[str]:
    lines = ["| Unit | Dimension (SI) | Factor to SI | Prefixes |", "|---|---|---|---|"]
    for name, unit in UNITS.items():
        offset = f" + {float(unit.offset):g} K" if unit.offset else ""
        factor = f"{float(unit.factor):.10g}{offset}"
        prefixes = "yes" if unit.prefixable else "no"
        lines.append(f"| `{name}` | {vector_text(unit.vector)} | {factor} | {prefixes} |")
    prefixes = ", ".join(f"`{p}` {float(f):g}" for p, f in PREFIXES.items())
    return [*lines, "", f"SI prefixes: {prefixes}."]


def case_file_reference_markdown() -> str:
    """Return the Markdown reference of every section, key, default, range, unit and rule."""
    defaults = Case()
    lines = [
        "# Case-file reference",
        "",
        "<!-- Generated from the schema by aajet.config.reference.case_file_reference_markdown();",
        "     do not edit. Regenerate: python -m aajet.config.reference > docs/case_file.md -->",
        "",
        _INTRO,
        "",
        "## Values and units",
        "",
        _UNITS_TEXT,
        "",
        *_units_table(),
    ]
    for name, section_type in SECTION_TYPES.items():
        section = getattr(defaults, name)
        lines += ["", f"## [{name}]", "", section_type.TITLE, ""]
        lines += ["| Key | Default | Allowed | Description |", "|---|---|---|---|"]
        for key, spec in section_type.specs().items():
            shown = spec.show(getattr(section, key))
            default = "unset" if shown is None else f"`{toml_value(shown)}`"
            lines.append(
                f"| `{key}` | {_cell(default)} | {_cell(_type_cell(spec))} | {_cell(spec.help)} |"
            )
        if section_type.RULES:
            lines += ["", "Rules:", ""]
            lines += [f"- {rule}" for rule in section_type.RULES]
    lines += ["", "## Rules across sections", ""]
    lines += [f"- {rule}" for rule in Case.RULES]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # pragma: no cover
    sys.stdout.write(case_file_reference_markdown())
