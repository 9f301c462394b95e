"""OpenFOAM's own checkMesh on the default nozzle mesh (skipped when OpenFOAM is absent).

Install it with the Debian package ``openfoam`` (provides /usr/bin/checkMesh).
"""

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from aajet.mesh import nozzle_mesh, quality_report
from aajet.mesh.io import write_openfoam

CHECKMESH = shutil.which("checkMesh")

_SYSTEM = {
    "controlDict": "application checkMesh; startFrom startTime; startTime 0; stopAt endTime;"
    " endTime 0; deltaT 1; writeControl timeStep; writeInterval 1;",
    "fvSchemes": "ddtSchemes { default Euler; } gradSchemes { default Gauss linear; }"
    " divSchemes { default none; } laplacianSchemes { default Gauss linear corrected; }"
    " interpolationSchemes { default linear; } snGradSchemes { default corrected; }",
    "fvSolution": "",
}


def _openfoam_env() -> dict[str, str]:
    env = dict(os.environ)
    if "WM_PROJECT_DIR" not in env:
        installed = sorted(map(str, Path("/usr/lib/openfoam").glob("*")))
        for candidate in ("/usr/share/openfoam", *installed):
            if Path(candidate, "etc", "controlDict").exists():
                env["WM_PROJECT_DIR"] = candidate
                break
    return env


@pytest.mark.skipif(CHECKMESH is None, reason="OpenFOAM checkMesh not on PATH (Debian: openfoam)")
def test_checkmesh_accepts_default_mesh(tmp_path):
    mesh = nozzle_mesh()
    write_openfoam(mesh, tmp_path)
    (tmp_path / "system").mkdir()
    for name, body in _SYSTEM.items():
        header = f"FoamFile {{ version 2.0; format ascii; class dictionary; object {name}; }}\n"
        (tmp_path / "system" / name).write_text(header + body + "\n")
    run = subprocess.run(
        [CHECKMESH, "-case", str(tmp_path)],
        capture_output=True,
        text=True,
        env=_openfoam_env(),
        timeout=300,
    )
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-3000:]
    assert "Mesh OK." in out, out[-3000:]
    assert int(re.search(r"cells:\s+(\d+)", out).group(1)) == mesh.n_cells
    # our quality metrics agree with OpenFOAM's (printed to 6 significant digits)
    q = quality_report(mesh)
    non_orth = float(re.search(r"non-orthogonality Max: ([0-9.eE+-]+)", out).group(1))
    skew = float(re.search(r"Max skewness = ([0-9.eE+-]+)", out).group(1))
    volume = float(re.search(r"Total volume = ([0-9.eE+-]+)\.", out).group(1))
    assert non_orth == pytest.approx(q.max_non_orthogonality, rel=1e-4)
    assert skew == pytest.approx(q.max_skewness, rel=1e-4)
    assert volume == pytest.approx(mesh.volume, rel=1e-5)
    # checkMesh's "average" is acos(mean cos θ) over internal faces (primitiveMeshCheck.C)
    average = float(
        re.search(r"non-orthogonality Max: [0-9.eE+-]+ average: ([0-9.eE+-]+)", out).group(1)
    )
    theta = np.radians(q.non_orthogonality[: mesh.n_internal_faces])
    assert average == pytest.approx(np.degrees(np.arccos(np.cos(theta).mean())), rel=1e-4)
