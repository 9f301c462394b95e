"""Words for the registry names of models and planes, as a reader of the paper knows them.

Case files select models by registry keys (``double_cosine``, ``di_felice``); reports, legends
and titles use these words instead (``double cosine kernel``, ``Di Felice drag``). A name
without an entry is shown with its underscores as spaces.
"""

from __future__ import annotations

WORDS = {
    # coupling methods and kernels (Zhu et al. 2021, §3)
    "semi_resolved": "semi-resolved CFD-DEM",
    "unresolved": "unresolved CFD-DEM",
    "double_cosine": "double cosine kernel",
    "gaussian": "Gaussian kernel",
    "host_cell": "host-cell averaging",
    # drag laws
    "di_felice": "Di Felice drag",
    "gidaspow": "Gidaspow drag",
    "beetstra": "Beetstra drag",
    "koch_hill": "Koch–Hill drag",
    "schiller_naumann": "Schiller–Naumann drag",
    # gas models
    "ausm_plus_up": "AUSM+-up flux",
    "hllc": "HLLC flux",
    "rusanov": "Rusanov flux",
    "k_epsilon": "standard k–ε with wall functions",
    "laminar": "laminar",
    "quasi_steady": "quasi-steady gas (steady flow of the time-filtered particle sources)",
    "time_accurate": "time-accurate gas",
    # meshes
    "cylindrical_nozzle": "cylindrical nozzle",
    "converging_nozzle": "converging nozzle",
    "converging_diverging_nozzle": "converging–diverging nozzle",
    "openfoam": "OpenFOAM polyMesh",
    "gmsh": "gmsh mesh",
    # recorder planes
    "exit": "nozzle exit",
    "exit_plane": "nozzle exit",
    "free_jet": "free-jet section",
    "free_jet_plane": "free-jet section",
}


def words(name: str) -> str:
    """The reader's words for a registry or plane name (``'double_cosine'`` → ``'double cosine
    kernel'``)."""
    return WORDS.get(name, name.replace("_", " "))
