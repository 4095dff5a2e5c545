"""Independent sweeps in separate processes (Dask distributed).

The run-up/run-down of two excitation modes are independent chains of speed steps, so
they can run side by side.  :func:`run_jobs` starts a ``distributed.LocalCluster`` of
worker *processes* (one thread each), or connects to ``scheduler``, submits one task per
job and collects what each returns.  Jobs write their own result files (atomically), so
only small summaries travel back.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Callable


@dataclass(frozen=True)
class SweepJob:
    """One sweep to run: case, overrides and the output file.  ``patch`` replaces keys of
    the case's TOML tables before validation (e.g. ``{"contact": {"stiffness_n_per_m": 1e9}}``)."""

    case: str
    out: str
    excite_mode: int | None = None
    spec: dict = field(default_factory=dict)
    run: dict = field(default_factory=dict)
    hook_load_n: float | None = None
    label: str = ""
    patch: dict = field(default_factory=dict)


def run_sweep_job(job: SweepJob) -> dict:
    """Run one job in the current process; returns a summary (wall time, steps, file, and
    the :class:`~drillwhirl.errors.DrillwhirlWarning` messages it raised)."""
    import time

    from ..case import load_case
    from .io import write_dataset
    from .study import run_case_sweep, sweep_spec

    t0 = time.perf_counter()
    c = load_case(job.case)
    if job.patch:
        from ..case.case import case_from_table

        table = {k: (dict(v) if isinstance(v, dict) else v) for k, v in c.table.items()}
        for section, values in job.patch.items():
            table.setdefault(section, {}).update(values)
        c = case_from_table(table, c.source + " (patched: " + ", ".join(
            f"{s_}.{k}" for s_, v in job.patch.items() for k in v) + ")")
    spec = sweep_spec(c, **job.spec)
    import warnings

    from ..errors import DrillwhirlWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DrillwhirlWarning)
        ds = run_case_sweep(c, excite_mode=job.excite_mode, spec=spec, run_over=job.run,
                            hook_load_n=job.hook_load_n)
    write_dataset(ds, job.out)
    return {"label": job.label or job.out, "out": job.out, "wall_s": time.perf_counter() - t0,
            "steps": int(ds.sizes["step"]), "integrator_steps": int(ds.attrs.get("solver_accepted_steps", 0)),
            "warnings": sorted({str(w.message) for w in caught if issubclass(w.category, DrillwhirlWarning)})}


def run_jobs(fn: Callable, jobs: list, workers: int | None = None, scheduler: str | None = None,
             progress: bool = False) -> list:
    """Run ``fn(job)`` for every job on Dask worker processes; results in job order."""
    if len(jobs) == 1 and scheduler is None and (workers or 1) <= 1:
        return [fn(jobs[0])]
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        n = workers or min(len(jobs), os.cpu_count() or 1)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=40)
        client = Client(cluster)
    try:
        futs = [client.submit(fn, j, pure=False, key=f"job-{i}") for i, j in enumerate(jobs)]
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(futs), unit="sweep", leave=False)
        for _ in as_completed(futs):
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        return [f.result() for f in futs]
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
