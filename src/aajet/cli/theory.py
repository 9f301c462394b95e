"""``aajet theory [CASE] [--set KEY=VALUE ...] [--json]``: the 1-D reference solution of a case.

Evaluates the Fanno nozzle flow (``docs/physics.md`` §6) and the Li-type single-particle
velocity model (§4) along the centreline, through the nozzle and the free jet, for the case's
operating point, nozzle and particles (:func:`aajet.theory.centreline_from_case`, the curve of
the run's ``figures/theory_comparison.png``). Prints a table, or with ``--json`` exactly one JSON
object on stdout: SI scalars, the centreline arrays and a ``units`` dict naming the unit of
every other key (``"1"`` for dimensionless numbers, ``""`` for text and flags). Non-finite
numbers are written as ``null``.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import numpy as np

from aajet.cli import EXIT_INVALID_INPUT, EXIT_OK
from aajet.cli._case import add_case_arguments, case_label, print_config_error
from aajet.config import Case, ConfigError, load_case
from aajet.io.json_file import to_json_value
from aajet.theory import CentrelineVelocity, centreline_from_case, theory_inputs

#: Unit of every key of the JSON document (besides ``units``), in output order.
UNITS: dict[str, str] = {
    "case": "",
    "choked": "",
    "air_mass_flow_rate": "kg/s",
    "isentropic_air_mass_flow_rate": "kg/s",
    "mass_flux": "kg/(m^2 s)",
    "friction_factor": "1",
    "reynolds_number": "1",
    "inlet_mach": "1",
    "inlet_static_pressure": "Pa",
    "inlet_static_temperature": "K",
    "exit_mach": "1",
    "exit_gas_velocity": "m/s",
    "exit_static_pressure": "Pa",
    "exit_static_temperature": "K",
    "exit_gas_density": "kg/m^3",
    "exit_total_pressure": "Pa",
    "jet_mach": "1",
    "jet_velocity": "m/s",
    "exit_particle_velocity": "m/s",
    "nozzle_transit_time": "s",
    "free_jet_end_z": "m",
    "free_jet_end_gas_velocity": "m/s",
    "free_jet_end_particle_velocity": "m/s",
    "inlet_total_pressure_absolute": "Pa",
    "total_temperature": "K",
    "ambient_pressure": "Pa",
    "nozzle_diameter": "m",
    "nozzle_length": "m",
    "free_jet_length": "m",
    "particle_diameter": "m",
    "particle_density": "kg/m^3",
    "injection_velocity": "m/s",
    "z": "m",
    "gas_velocity": "m/s",
    "particle_velocity": "m/s",
    "gas_density": "kg/m^3",
}


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``theory`` sub-command."""
    parser = subparsers.add_parser(
        "theory",
        help="1-D reference solution of a case: Fanno nozzle flow and centreline particle velocity",
        description="Compute the 1-D theory for the case's operating point, nozzle and "
        "particles: Fanno flow (adiabatic, with friction) through a straight nozzle fed "
        "isentropically from the inlet total pressure, and the Li-type single-particle velocity "
        "model along the centreline through the nozzle and the free jet (no particle loading, "
        "so the mass flow is an upper estimate). Nothing is meshed or simulated.",
    )
    add_case_arguments(parser)
    parser.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object (SI units, a 'units' dict, the centreline arrays)",
    )
    parser.set_defaults(func=run)


def theory_document(case: Case, solution: CentrelineVelocity) -> dict[str, Any]:
    """The ``--json`` document of ``solution`` for ``case`` (SI, keys as in :data:`UNITS`).

    Parameters
    ----------
    case : Case
        The case the solution was computed for.
    solution : CentrelineVelocity
        From :func:`aajet.theory.centreline_from_case`.

    Returns
    -------
    dict
        Scalars [SI], the centreline arrays ``z`` [m], ``gas_velocity``, ``particle_velocity``
        [m/s], ``gas_density`` [kg/m³], and ``units``.
    """
    nozzle = solution.nozzle
    inputs = theory_inputs(case)
    values: dict[str, Any] = {
        "case": case.name,
        "choked": bool(nozzle.choked),
        "air_mass_flow_rate": nozzle.mass_flow_rate,
        "isentropic_air_mass_flow_rate": nozzle.isentropic_mass_flow_rate,
        "mass_flux": nozzle.mass_flux,
        "friction_factor": nozzle.friction_factor,
        "reynolds_number": nozzle.reynolds,
        "inlet_mach": nozzle.inlet_mach,
        "inlet_static_pressure": nozzle.inlet_pressure,
        "inlet_static_temperature": nozzle.inlet_temperature,
        "exit_mach": nozzle.exit_mach,
        "exit_gas_velocity": solution.exit_gas_velocity,
        "exit_static_pressure": nozzle.exit_pressure,
        "exit_static_temperature": nozzle.exit_temperature,
        "exit_gas_density": nozzle.exit_density,
        "exit_total_pressure": nozzle.exit_total_pressure,
        "jet_mach": nozzle.jet_mach,
        "jet_velocity": nozzle.jet_velocity,
        "exit_particle_velocity": solution.exit_particle_velocity,
        "nozzle_transit_time": solution.nozzle_transit_time,
        "free_jet_end_z": float(solution.z[-1]),
        "free_jet_end_gas_velocity": float(solution.gas_velocity[-1]),
        "free_jet_end_particle_velocity": float(solution.particle_velocity[-1]),
        "inlet_total_pressure_absolute": inputs["total_pressure"],
        "total_temperature": inputs["total_temperature"],
        "ambient_pressure": inputs["ambient_pressure"],
        "nozzle_diameter": inputs["nozzle_diameter"],
        "nozzle_length": inputs["nozzle_length"],
        "free_jet_length": inputs["free_jet_length"],
        "particle_diameter": inputs["particle_diameter"],
        "particle_density": inputs["particle_density"],
        "injection_velocity": inputs["injection_velocity"],
        "z": np.asarray(solution.z),
        "gas_velocity": np.asarray(solution.gas_velocity),
        "particle_velocity": np.asarray(solution.particle_velocity),
        "gas_density": np.asarray(solution.gas_density),
    }
    document = {key: values[key] for key in UNITS}
    document["units"] = dict(UNITS)
    return document


def _print_table(label: str, doc: dict[str, Any]) -> None:
    """Print the scalars of ``doc`` as an aligned table in engineering units."""
    nozzle_mm = f"{doc['nozzle_diameter'] * 1e3:.3g} mm x {doc['nozzle_length'] * 1e3:.3g} mm"
    print(f"{label}: 1-D theory, Fanno nozzle flow + Li-type particle model "
          "(docs/physics.md §4, §6)")
    print(
        f"  nozzle {nozzle_mm}, p0 = {doc['inlet_total_pressure_absolute'] / 1e6:.4g} MPa "
        f"absolute, T0 = {doc['total_temperature']:.5g} K, ambient "
        f"{doc['ambient_pressure']:.6g} Pa; particles {doc['particle_diameter'] * 1e6:.3g} um, "
        f"{doc['particle_density']:.5g} kg/m^3, injected at {doc['injection_velocity']:.3g} m/s"
    )
    z_end_mm = (doc["free_jet_end_z"] - doc["nozzle_length"]) * 1e3
    rows = [
        ("choked", "yes" if doc["choked"] else "no", ""),
        ("air mass flow rate", f"{doc['air_mass_flow_rate'] * 1e3:.4g}", "g/s"),
        (
            "  frictionless (isentropic)",
            f"{doc['isentropic_air_mass_flow_rate'] * 1e3:.4g}",
            "g/s",
        ),
        ("friction factor f_D (Darcy)", f"{doc['friction_factor']:.4g}", "-"),
        ("Reynolds number G d/mu", f"{doc['reynolds_number']:.4g}", "-"),
        ("inlet Mach number", f"{doc['inlet_mach']:.4g}", "-"),
        ("inlet static pressure", f"{doc['inlet_static_pressure']:.6g}", "Pa"),
        ("exit Mach number", f"{doc['exit_mach']:.4g}", "-"),
        ("exit gas velocity", f"{doc['exit_gas_velocity']:.4g}", "m/s"),
        ("exit static pressure", f"{doc['exit_static_pressure']:.6g}", "Pa"),
        ("exit static temperature", f"{doc['exit_static_temperature']:.5g}", "K"),
        ("exit gas density", f"{doc['exit_gas_density']:.4g}", "kg/m^3"),
        ("exit total pressure", f"{doc['exit_total_pressure']:.6g}", "Pa"),
        ("fully expanded jet Mach number", f"{doc['jet_mach']:.4g}", "-"),
        ("fully expanded jet velocity", f"{doc['jet_velocity']:.4g}", "m/s"),
        ("exit particle velocity", f"{doc['exit_particle_velocity']:.4g}", "m/s"),
        ("particle transit time in nozzle", f"{doc['nozzle_transit_time'] * 1e6:.4g}", "us"),
        (
            f"particle velocity at free-jet end ({z_end_mm:.3g} mm past exit)",
            f"{doc['free_jet_end_particle_velocity']:.4g}",
            "m/s",
        ),
    ]
    width = max(len(name) for name, _, _ in rows)
    value_width = max(len(value) for _, value, _ in rows)
    for name, value, unit in rows:
        print(f"  {name:<{width}}  {value:>{value_width}} {unit}".rstrip())


def run(args: argparse.Namespace) -> int:
    """Print the 1-D solution of the case (0), or every input problem (2)."""
    label = case_label(args)
    try:
        case = load_case(args.case, args.overrides)
    except ConfigError as error:
        print_config_error(error, label)
        return EXIT_INVALID_INPUT
    try:
        solution = centreline_from_case(case)
    except ValueError as error:  # operating point outside the model (e.g. no pressure drop)
        print(f"aajet theory: {label}: {error}", file=sys.stderr)
        return EXIT_INVALID_INPUT
    doc = theory_document(case, solution)
    if args.json:
        print(json.dumps(to_json_value(doc), allow_nan=False))
    else:
        _print_table(label, doc)
    return EXIT_OK
