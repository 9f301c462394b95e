"""The runner of a sweep case: :func:`aajet.study.pipeline.run_case` that resumes what it can.

A sweep re-runs the cases an earlier sweep did not complete. The sweep
(:func:`aajet.sweep.execute.execute_case`) deletes the checkpoints of a case that failed or
is run again from scratch, and keeps those of a case that was interrupted or killed; this
runner then resumes from them when they are there and of the same settings, and starts from
t = 0 otherwise.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from aajet.config import Case
from aajet.io.checkpoint import CheckpointError
from aajet.io.run_folder import checkpoint_files
from aajet.study.pipeline import run_case

logger = logging.getLogger(__name__)


def run_sweep_case(case: Case, out_dir: Path, gas_cache_dir: Path | None) -> dict[str, Any]:
    """Run ``case`` into ``out_dir``; resume from its checkpoints if it holds usable ones.

    The runner contract of :mod:`aajet.sweep.execute`.
    """
    if checkpoint_files(out_dir):
        try:
            summary = run_case(case, out_dir, gas_cache_dir, resume=True)
        except CheckpointError as exc:
            logger.warning("case %s: cannot resume (%s); starting again from t = 0",
                           case.name, exc)  # fmt: skip
        else:
            logger.info("case %s: resumed from the checkpoints in %s", case.name, out_dir)
            return summary
        return run_case(case, out_dir, gas_cache_dir, overwrite=True)
    return run_case(case, out_dir, gas_cache_dir)
