"""Running a sweep on Dask: skip finished cases, share the gas state, record every outcome.

Cases run as independent Dask tasks (:func:`aajet.sweep.execute.execute_case`) on a distributed
``LocalCluster`` started here (worker processes, one thread each, never more workers than cases
to run) or on an existing scheduler (``scheduler_address``, e.g. one started by dask-jobqueue;
its workers must see the same file system and have ``aajet`` and the runner installed).

Cases with the same :func:`~aajet.sweep.spec.gas_key` share one gas steady state, which the
runner caches in ``<output>/gas_cache``. Per gas key, one case runs first; the others of its
group are submitted once its gas state is cached (when the runner's module has a ``gas_ready``
probe, polled every :data:`GAS_POLL_SECONDS`) or else once it has finished (if it failed, the
next one is tried alone), so no two workers compute the same gas state at once. A group with a
finished case from an earlier run has its gas state cached already and runs at once.

After each completed case, ``<output>/sweep_state.json`` is rewritten atomically.
"""

from __future__ import annotations

import contextlib
import logging
import os
import time
import uuid
from collections.abc import Callable, Iterator
from typing import Any

from aajet.config import ConfigError
from aajet.io import write_json
from aajet.io.run_folder import remove_stale_temporaries
from aajet.sweep.execute import (
    error_record,
    execute_case,
    resolve_gas_probe,
    runner_problem,
    write_failure,
)
from aajet.sweep.outcome import (
    CASE_RECORD,
    CaseOutcome,
    SweepResult,
    case_record,
    earlier_outcome,
    outcome_of,
    prepare_rerun,
    write_state,
)
from aajet.sweep.spec import SweepCase, SweepSpec

logger = logging.getLogger(__name__)

GAS_CACHE = "gas_cache"
#: Sub-folders of a sweep's results folder written atomically ("": the folder itself).
SWEEP_FOLDERS = ("", "figures", "theory", "theory/figures")
#: How often the gas caches of waiting groups are probed [s].
GAS_POLL_SECONDS = 2.0


def default_workers() -> int:
    """Default number of local workers: the CPU cores available to this process."""
    with contextlib.suppress(AttributeError):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


@contextlib.contextmanager
def open_client(scheduler_address: str | None, n_workers: int | None, n_cases: int) -> Iterator:
    """Yield a ``distributed.Client``: on ``scheduler_address``, or on a new LocalCluster.

    The local cluster has ``min(n_workers or cores, n_cases)`` worker processes with one thread
    each; ``NUMBA_NUM_THREADS`` in each is the cores divided among the workers.
    """
    from distributed import Client, LocalCluster

    if scheduler_address:
        if n_workers:
            logger.warning(
                "--workers is ignored with an existing scheduler (%s)", scheduler_address
            )
        try:
            client = Client(scheduler_address)
        except (OSError, ValueError) as exc:  # unreachable (TimeoutError), malformed address
            raise ConfigError(
                f"cannot connect to the Dask scheduler: {exc}",
                key="--scheduler",
                value=scheduler_address,
                allowed="the address of a running scheduler, e.g. tcp://host:8786",
            ) from None
        logger.info("connected to the Dask scheduler %s", scheduler_address)
        try:
            yield client
        finally:
            client.close()
        return
    cores = default_workers()
    n = max(1, min(n_workers or cores, n_cases))
    env = {"NUMBA_NUM_THREADS": str(max(1, cores // n))}
    cluster = LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0", env=env
    )
    logger.info("started a local Dask cluster: %d workers (%s)", n, cluster.scheduler_address)
    try:
        with Client(cluster) as client:
            yield client
    finally:
        cluster.close()


class _Scheduler:
    """Submits the cases group by group (one per gas key first) and collects the outcomes."""

    def __init__(self, client: Any, spec: SweepSpec, cached_keys: set[str]) -> None:
        from distributed import as_completed

        self.client = client
        self.spec = spec
        self.cached_keys = cached_keys
        self.gas_dir = (spec.output / GAS_CACHE).absolute()
        self.queue = as_completed()
        self.running: dict[str, SweepCase] = {}
        self.waiting: dict[str, list[SweepCase]] = {}
        self.leaders: set[str] = set()
        self.gas_ready = resolve_gas_probe(spec.runner)

    def submit(self, sc: SweepCase) -> None:
        future = self.client.submit(
            execute_case,
            self.spec.runner,
            sc.case,
            sc.out_dir.absolute(),
            self.gas_dir,
            key=f"aajet-sweep-{sc.name}-{uuid.uuid4().hex[:8]}",
            retries=0,
        )
        self.running[future.key] = sc
        self.queue.add(future)
        logger.info("case %s: submitted (gas key %s)", sc.name, sc.gas_key)

    def start(self, pending: list[SweepCase]) -> None:
        groups: dict[str, list[SweepCase]] = {}
        for sc in pending:
            groups.setdefault(sc.gas_key, []).append(sc)
        for key, group in groups.items():
            if key in self.cached_keys:
                for sc in group:
                    self.submit(sc)
            else:
                self.leaders.add(group[0].name)
                self.waiting[key] = group[1:]
                self.submit(group[0])

    def _follow(self, sc: SweepCase, outcome: CaseOutcome) -> None:
        """After a group's first case: submit the rest, or the next one alone after a failure."""
        if sc.name not in self.leaders:
            return
        rest = self.waiting.pop(sc.gas_key, [])
        if outcome.status == "finished":
            for other in rest:
                self.submit(other)
        elif rest:
            logger.info("gas key %s: %s failed, trying %s alone", sc.gas_key, sc.name, rest[0].name)
            self.leaders.add(rest[0].name)
            self.waiting[sc.gas_key] = rest[1:]
            self.submit(rest[0])

    def _release_cached_groups(self) -> None:
        """Submit the waiting cases of every group whose gas state the probe finds cached."""
        for key, rest in list(self.waiting.items()):
            try:
                ready = bool(rest) and self.gas_ready(rest[0].case, self.gas_dir)
            except Exception as exc:  # a probe must not stop the sweep
                logger.debug("gas probe for %s failed: %s", key, exc)
                ready = False
            if ready:
                logger.info("gas key %s: gas state cached; submitting %d cases", key, len(rest))
                del self.waiting[key]
                for other in rest:
                    self.submit(other)

    def _completed(self) -> Iterator[Any]:
        """The futures as they complete; while groups wait on a gas probe, poll their caches."""
        while not self.queue.is_empty():
            if self.gas_ready is None or not self.waiting:
                yield next(self.queue)
            elif self.queue.has_ready():
                yield from self.queue.next_batch(block=False)
            else:
                self._release_cached_groups()
                time.sleep(GAS_POLL_SECONDS)

    def outcomes(self) -> Iterator[CaseOutcome]:
        for future in self._completed():
            sc = self.running.pop(future.key)
            try:
                record = future.result()
            except Exception as exc:  # the task itself died: worker lost, cancelled
                record = error_record(sc.name, exc, None)
                write_failure(sc.out_dir, record)
                logger.error("case %s: task failed: %s: %s", sc.name, type(exc).__name__, exc)
            finally:
                future.release()
            outcome = outcome_of(record)
            if outcome.error is not None:
                logger.info("case %s failed: %s", sc.name, outcome.error.get("message"))
            if record.get("missing_keys"):
                missing = ", ".join(record["missing_keys"])
                logger.warning(
                    "case %s: its summary lacks %s (not in the report)", sc.name, missing
                )
            self._follow(sc, outcome)
            yield outcome


def run_sweep(
    spec: SweepSpec,
    scheduler_address: str | None = None,
    n_workers: int | None = None,
    resume: bool = True,
    progress: Callable[[CaseOutcome], None] | None = None,
    report: bool = True,
) -> SweepResult:
    """Run every case of a sweep on Dask, then write the comparison report.

    Parameters
    ----------
    spec : the validated sweep (:func:`aajet.sweep.load_sweep`).
    scheduler_address : address of an existing Dask scheduler (``tcp://host:8786``); ``None``
        starts a local cluster of worker processes.
    n_workers : workers of the local cluster (default: the CPU cores); never more than the
        cases to run. Ignored with ``scheduler_address``.
    resume : skip the cases completed in an earlier run (``statistics/summary.json`` exists,
        parses, has status ``completed``, same settings); failed cases run again from t = 0,
        interrupted or killed ones resume from their checkpoints. ``False`` runs every case
        again from t = 0.
    progress : called with each case's outcome: skipped ones first, then as cases complete.
    report : write ``report.md``, ``comparison.csv`` and the figures at the end.

    Returns
    -------
    The outcome of every case and the report files. A failed case does not raise; see
    :attr:`SweepResult.failed` and ``<output>/cases/<name>/FAILED.json``.

    Raises
    ------
    ConfigError : the runner cannot be imported, or the scheduler cannot be reached (raised
        before any case runs).
    """
    outcomes = {sc.name: CaseOutcome(sc.name) for sc in spec.cases}
    pending: list[SweepCase] = []
    for sc in spec.cases:
        earlier = earlier_outcome(sc) if resume else None
        if earlier is None:
            pending.append(sc)
            continue
        outcomes[sc.name] = earlier
        logger.info("case %s: finished in an earlier run, skipped", sc.name)
        if progress is not None:
            progress(earlier)
    if pending:
        problem = runner_problem(spec.runner)
        if problem is not None:
            raise ConfigError(
                f"cannot import the case runner: {problem}",
                key="sweep.runner",
                value=spec.runner,
                allowed="an importable function 'package.module:function'",
            )
    spec.output.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(spec.output, SWEEP_FOLDERS)  # of a sweep killed while reporting
    write_state(spec, outcomes)
    logger.info(
        "sweep %s: %d cases, %d to run, %d finished earlier",
        spec.name,
        len(spec.cases),
        len(pending),
        len(spec.cases) - len(pending),
    )
    if pending:
        for sc in pending:
            prepare_rerun(sc, resume)
            write_json(sc.out_dir / CASE_RECORD, case_record(spec, sc))
        cached = {sc.gas_key for sc in spec.cases if outcomes[sc.name].status == "finished"}
        with open_client(scheduler_address, n_workers, len(pending)) as client:
            scheduler = _Scheduler(client, spec, cached)
            scheduler.start(pending)
            for outcome in scheduler.outcomes():
                outcomes[outcome.name] = outcome
                write_state(spec, outcomes)
                if progress is not None:
                    progress(outcome)
    result = SweepResult(spec, outcomes)
    failed = result.failed
    logger.log(
        logging.WARNING if failed else logging.INFO,
        "sweep %s: %d finished (%d skipped), %d failed%s",
        spec.name,
        len(result.finished),
        len(result.skipped),
        len(failed),
        (": " + ", ".join(failed)) if failed else "",
    )
    if report:
        from aajet.sweep.report import write_sweep_report

        written = write_sweep_report(spec, outcomes)
        result.report_path = written.report
        result.comparison_path = written.comparison
        result.figures = written.figures
    return result
