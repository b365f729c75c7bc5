"""Running a study: serially in this process, or on Dask distributed.

- ``scheduler=None``: a ``LocalCluster`` of worker processes on this machine, one per core,
  one thread each; ``scheduler="tcp://host:8786"``: an existing cluster (dask-jobqueue,
  dask-kubernetes, ``dask scheduler`` / ``dask worker`` by hand).
- The system's FMUs are scattered to every worker once as a :class:`~drivetrain.systems.Bundle`.
- Each case is one task (``pure=False``; key ``case-<case_id>``); its row comes back to the
  client, which alone writes the results folder, so workers need no shared storage. A case
  that fails returns a failed row; a worker process that dies mid-case has its task re-run
  elsewhere by the scheduler (``distributed.scheduler.allowed-failures``, default 3), and a
  task that killed that many workers is recorded as failed. Every case is written exactly
  once per run, and an already written case is not run again.
- Ctrl-C cancels the outstanding tasks and closes the cluster; what was written stays, and the
  next ``run`` resumes.
"""

from __future__ import annotations

import dataclasses
import os
import signal
import sys
import threading
import time
from collections.abc import Callable

from .results import ResultStore
from .simulate import case_inputs, run_case
from .study import Study
from .systems import Bundle, default_fmu_dir


@dataclasses.dataclass
class Summary:
    """What one ``run`` did."""

    total: int
    """Cases in the study."""
    skipped: int
    """Cases already in the results folder (resumed)."""
    ran: int
    """Cases run and written now."""
    failed: int
    """Of those, cases that failed."""
    wall_s: float
    """Wall time of the run (s)."""
    interrupted: bool = False
    """Stopped by Ctrl-C (or a KeyboardInterrupt from a callback) before the end."""
    dashboard: str | None = None
    """Dask dashboard address, if any."""


class _Progress:
    """tqdm bar: done / failed / remaining and ETA (on stderr)."""

    def __init__(self, total: int, enabled: bool):
        self.bar = None
        self.failed = 0
        if enabled and total:
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="case", file=sys.stderr, dynamic_ncols=True)
        self.total = total
        self.done = 0

    def update(self, status: str) -> None:
        self.done += 1
        self.failed += status != "ok"
        if self.bar is not None:
            self.bar.set_postfix_str(
                f"done {self.done - self.failed}, failed {self.failed}, "
                f"remaining {self.total - self.done}",
                refresh=False,
            )
            self.bar.update(1)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _task(case, bundle: Bundle):
    """The Dask task of one case (runs on a worker)."""
    return run_case(case, bundle)


def run_study(
    study: Study,
    results_dir,
    *,
    fmu_dir=None,
    engine: str = "dask",
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress: bool = True,
    retry_failed: bool = False,
    on_result: Callable[[dict, object], None] | None = None,
    client=None,
) -> Summary:
    """Run every case of ``study`` not yet in ``results_dir``; write each as it completes.

    ``engine="serial"`` runs the cases in this process without Dask. ``client`` uses an
    existing ``distributed.Client``. ``on_result(row, client)`` is called after each case is
    written (tests use it to kill a worker or to interrupt). Failed cases already written are
    re-run only with ``retry_failed``.
    """
    t0 = time.perf_counter()
    store = ResultStore(results_dir)
    store.init(study.source)
    cases = study.cases()
    done = store.done()
    pending = [
        c for c in cases if c.case_id not in done or (retry_failed and done[c.case_id] != "ok")
    ]
    summary = Summary(
        total=len(cases), skipped=len(cases) - len(pending), ran=0, failed=0, wall_s=0
    )
    bundle = Bundle.from_dir(fmu_dir or default_fmu_dir(), study.system, study.master)
    bar = _Progress(len(pending), progress)

    def record(row, series, handle=None):
        store.write_case(row, series)
        summary.ran += 1
        summary.failed += row["status"] != "ok"
        bar.update(row["status"])
        if on_result is not None:
            on_result(row, handle)

    try:
        if engine == "serial":
            for c in pending:
                record(*run_case(c, bundle))
        elif engine == "dask":
            _run_dask(pending, bundle, record, scheduler, n_workers, client, summary)
        else:
            raise ValueError(f"engine: must be 'serial' or 'dask', got {engine!r}")
    except KeyboardInterrupt:
        summary.interrupted = True
    finally:
        bar.close()
        store.write_study_table([c.case_id for c in cases])
        summary.wall_s = time.perf_counter() - t0
    return summary


def _run_dask(pending, bundle, record, scheduler, n_workers, client, summary):
    from distributed import Client, LocalCluster, as_completed

    own_cluster = own_client = None
    if client is None:
        if scheduler is None:
            # The worker processes inherit SIGINT ignored: Ctrl-C reaches only this process,
            # which cancels the tasks and closes the cluster in order.
            main = threading.current_thread() is threading.main_thread()
            previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
            try:
                own_cluster = LocalCluster(
                    n_workers=n_workers or os.cpu_count() or 1,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=":0",
                )
            finally:
                if previous is not None:
                    signal.signal(signal.SIGINT, previous)
            own_client = client = Client(own_cluster)
        else:
            own_client = client = Client(scheduler)
    summary.dashboard = client.dashboard_link
    print(f"dask: {client.scheduler.address}, dashboard {client.dashboard_link}", file=sys.stderr)
    futures = []
    try:
        if not pending:
            return
        bundle_f = client.scatter(bundle, broadcast=True, hash=False)
        by_key = {}
        for c in pending:
            f = client.submit(_task, c, bundle_f, key=f"case-{c.case_id}", pure=False, retries=0)
            futures.append(f)
            by_key[f.key] = c
        for f in as_completed(futures):
            case = by_key[f.key]
            if f.status == "finished":
                row, series = f.result()
            else:  # the task itself could not run: e.g. it killed allowed-failures workers
                row, series = case_inputs(case), None
                try:
                    exc = f.exception()
                except Exception as e:  # e.g. cancelled by the scheduler
                    exc = e
                row.update(
                    status="failed",
                    error=f"dask: {type(exc).__name__}: {exc}",
                    fmu_digest=bundle.digest,
                    wall_s=None,
                    cpu_s=None,
                    host=None,
                )
            f.release()
            record(row, series, client)
    finally:
        if futures:
            client.cancel(futures)
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
