"""The Numba cache probe of the run banner: a fresh install reads as "to be compiled"."""

import os
import subprocess
import sys

import pytest

import aajet


def test_an_empty_numba_cache_reads_as_not_compiled(tmp_path):
    """With NUMBA_CACHE_DIR pointing at an empty folder no kernel has a cache: share 0, and
    the banner says it compiles."""
    code = ("from aajet.study.kernels import cached_kernel_share, kernels_compiled; "
            "print(cached_kernel_share(), kernels_compiled())")  # fmt: skip
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba_cache"), NUMBA_NUM_THREADS="1")
    env["PYTHONPATH"] = os.pathsep.join([os.path.dirname(os.path.dirname(aajet.__file__)),
                                         env.get("PYTHONPATH", "")])  # fmt: skip
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          check=True, timeout=300)  # fmt: skip
    share, compiled = done.stdout.split()
    assert float(share) == 0.0 and compiled == "False"


def test_the_banner_names_the_compilation_only_when_it_comes(tmp_path):
    from aajet.config import load_case
    from aajet.study.banner import RunBanner
    from aajet.study.kernels import COMPILE_TIME_ESTIMATE_S

    case = load_case("quickstart")
    line = f"  compiling kernels (first run only, about {COMPILE_TIME_ESTIMATE_S} s)"
    for compiled, shown in ((False, True), (True, False), (None, False)):
        banner = RunBanner(case.name, "", tmp_path, None, None, "x", compiled)
        assert (line in banner.lines()) is shown


@pytest.mark.smoke
def test_compiling_the_gas_kernels_runs_two_iterations_on_a_throw_away_model():
    from aajet.config import load_case
    from aajet.mesh import build_mesh
    from aajet.study.kernels import compile_gas_kernels

    case = load_case(None, ['mesh.cell_size=["70 um","70 um","110 um"]'])
    assert compile_gas_kernels(case, build_mesh(case.mesh)) > 0.0
