"""``run.threads``: how many threads the Numba kernels of a run use."""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator

import numba

logger = logging.getLogger(__name__)


@contextlib.contextmanager
def numba_threads(threads: int) -> Iterator[int]:
    """Within the block the Numba kernels use ``threads`` threads (0: all Numba may start).

    Parameters
    ----------
    threads : int
        ``run.threads``; at most ``numba.config.NUMBA_NUM_THREADS`` (checked by
        :func:`aajet.study.preflight.preflight`; larger values are capped here).

    Yields
    ------
    int
        The number of threads in use.
    """
    top = int(numba.config.NUMBA_NUM_THREADS)
    wanted = top if threads <= 0 else min(int(threads), top)
    previous = numba.get_num_threads()
    numba.set_num_threads(wanted)
    logger.info("numba kernels on %d thread(s) (run.threads = %d)", wanted, threads)
    try:
        yield wanted
    finally:
        numba.set_num_threads(previous)
