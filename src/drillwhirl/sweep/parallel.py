"""Independent sweeps in separate processes (Dask distributed).

The run-up/run-down of two excitation modes are independent chains of speed steps, so
they can run side by side.  :func:`run_jobs` submits one task per job to the worker
processes of :func:`drillwhirl.cluster.open_client` and collects what each returns.
Jobs write their own result files (atomically), so only small summaries travel back.
"""
from __future__ import annotations

from typing import Callable

from tqdm import tqdm

from ..cluster import close_client, open_client

__all__ = ["run_jobs"]


def run_jobs(fn: Callable, jobs: list, workers: int | None = None, scheduler: str | None = None,
             progress: bool = False) -> list:
    """Run ``fn(job)`` for every job on Dask worker processes; results in job order."""
    if len(jobs) == 1 and scheduler is None and (workers or 1) <= 1:
        return [fn(jobs[0])]
    from distributed import as_completed  # Dask only when there is work for several processes

    client, cluster = open_client(workers, scheduler, len(jobs))
    try:
        futs = [client.submit(fn, j, pure=False, key=f"job-{i}") for i, j in enumerate(jobs)]
        bar = None
        if progress:
            bar = tqdm(total=len(futs), unit="sweep", leave=False)
        for _ in as_completed(futs):
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        return [f.result() for f in futs]
    finally:
        close_client(client, cluster)
