"""Atomic checkpoint writes under SIGKILL: every file left is valid, and one is always found."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from aajet.io import CheckpointManager

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")

WRITER = textwrap.dedent(
    """
    import sys
    import numpy as np
    from aajet.io import CheckpointManager

    directory, step = sys.argv[1], int(sys.argv[2])
    manager = CheckpointManager(directory, keep_last=3)
    U = np.random.default_rng(step).random((40000, 5))  # 1.6 MB, a few ms per write
    while True:
        step += 1
        U[0, 0] = step
        manager.write({"gas": {"U": U}, "clock": {"step": step}}, time=step * 1e-9, step=step)
    """
)


def test_sigkill_at_random_moments_leaves_only_valid_checkpoints(tmp_path):
    rng = random.Random(20210585)
    directory = tmp_path / "checkpoints"
    seen_temporary = 0  # kills that hit a write in progress (informative)
    for trial in range(6):
        child = subprocess.Popen(
            [sys.executable, "-c", WRITER, str(directory), str(100_000 * (trial + 1))],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        try:
            deadline = time.monotonic() + 20.0
            first = directory / f"checkpoint_{100_000 * (trial + 1) + 1:09d}.h5"
            while not first.exists():  # the child is up and writing
                assert child.poll() is None, child.stderr.read().decode()
                assert time.monotonic() < deadline, "writer did not start"
                time.sleep(0.005)
            time.sleep(rng.uniform(0.0, 0.4))
        finally:
            os.kill(child.pid, signal.SIGKILL)
            child.wait()
            child.stderr.close()
        assert child.returncode == -signal.SIGKILL
        seen_temporary += any(p.suffix == ".tmp" for p in directory.iterdir())

        checker = CheckpointManager(directory, keep_last=3)  # also removes the temporaries
        files = checker.files()
        assert 1 <= len(files) <= 4  # keep_last, plus one renamed just before its pruning
        for path in files:
            header = checker.validate(path)  # raises if any file left is not valid
            state = checker.read(path)
            assert state["clock"]["step"] == header.step == int(state["gas"]["U"][0, 0])
        latest = checker.latest_valid()
        assert latest == files[-1]
        assert not any(p.suffix == ".tmp" for p in directory.iterdir())
