"""Run the DEM tests on one Numba thread (restored afterwards).

The kernels give bit-identical results on any number of threads (checked by
``test_dem_model.py::test_results_independent_of_thread_count``); on a shared 2-core machine
a parallel launch can cost 10× the work of these small cases.
"""

import numba
import pytest


@pytest.fixture(autouse=True)
def _one_numba_thread():
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(threads)
