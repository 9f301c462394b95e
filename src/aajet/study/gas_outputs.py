"""Files of the steady gas state: fields for ParaView, axis and exit-plane tables, summary."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from aajet.config import Case
from aajet.gas import GasModel
from aajet.gas.diagnostics import cell_fields, centerline, exit_plane
from aajet.io import write_csv, write_json
from aajet.mesh.io import write_pvd, write_vtu
from aajet.study.gas_stage import centerline_positions


def write_gas_outputs(model: GasModel, case: Case, out: Path, summary: dict[str, Any]) -> None:
    """Write the steady gas state under ``out``.

    Files: ``fields/gas_steady.vtu`` + ``fields/gas.pvd`` (p, T, ρ, U, Mach, k, ε, ν_t,
    y⁺), ``statistics/gas_centerline.csv`` (z, u_z, p, T, Mach, k, ε on the axis),
    ``statistics/gas_exit_profile.csv`` (r, u_z, Mach, k, ε, p on the exit faces) and
    ``statistics/gas_summary.json``.
    """
    nozzle_length = float(case.mesh.nozzle_length)
    exit_radius = 0.5 * float(case.mesh.nozzle_diameter)
    fields = Path(out) / "fields"
    stats = Path(out) / "statistics"
    fields.mkdir(parents=True, exist_ok=True)
    stats.mkdir(parents=True, exist_ok=True)
    write_vtu(model.mesh, fields / "gas_steady.vtu", cell_data=cell_fields(model))
    write_pvd(fields / "gas.pvd", [(0.0, "gas_steady.vtu")])
    cl = centerline(model, centerline_positions(model))
    write_csv(
        stats / "gas_centerline.csv",
        {
            "z_m": cl["z"],
            "u_z_m_per_s": cl["u_z"],
            "p_Pa": cl["p"],
            "T_K": cl["T"],
            "Mach": cl["Mach"],
            "k_m2_per_s2": cl["k"],
            "epsilon_m2_per_s3": cl["epsilon"],
        },  # fmt: skip
        header_comment="gas steady state on the jet axis (x = y = 0); inlet at z = 0, exit at "
        f"z = {nozzle_length} m",
    )
    prof = exit_plane(model, nozzle_length, exit_radius)["profile"]
    write_csv(
        stats / "gas_exit_profile.csv",
        {
            "r_m": prof["r"],
            "u_z_m_per_s": prof["u_z"],
            "Mach": prof["Mach"],
            "k_m2_per_s2": prof["k"],
            "epsilon_m2_per_s3": prof["epsilon"],
            "p_Pa": prof["p"],
        },  # fmt: skip
        header_comment=f"gas steady state on the faces of the nozzle exit plane z = "
        f"{nozzle_length} m (mean of the two reconstructed face states)",
    )
    write_json(stats / "gas_summary.json", summary)
