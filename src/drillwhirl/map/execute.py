"""Running the cells of a map: serially, on a local cluster of worker processes or on a
running Dask scheduler, storing each cell as it arrives (so a map resumes where it stopped).
"""
from __future__ import annotations

import time
import uuid
from dataclasses import replace
from typing import Callable

from tqdm import tqdm

from ..cluster import close_client, open_client
from .cells import CellStore, CellTask, run_cell

__all__ = ["compute_cells", "warm_up"]


def _warm(task: CellTask) -> float:
    """Run a 10 s version of ``task`` so this process compiles (or loads) the kernels."""
    t0 = time.perf_counter()
    run_cell(replace(task, dwell_s=max(10.0, 40.0 / task.options.samples_per_s)))
    return time.perf_counter() - t0


def warm_up(client, task: CellTask) -> dict:
    """Compile the kernels on every worker at once before the cells are submitted (Numba
    compiles once per process; ``cache=True`` turns most of it into a load: with a local
    cluster :func:`compute_cells` first compiles them in the driver, so that the workers
    load them instead of each compiling them, GIL held, past Dask's heartbeats).  Returns
    {worker: seconds}; failures are ignored (a worker that fails here fails its cells)."""
    try:
        return client.run(_warm, task)
    except Exception:      # noqa: BLE001 - best effort, the cells report real errors
        return {}


def compute_cells(tasks: list[CellTask], store: CellStore, *, serial: bool = False, workers: int | None = None,
                  scheduler: str | None = None, client=None, progress: bool = False,
                  on_cell: Callable[[CellTask, dict], None] | None = None, priority: int = 0) -> dict:
    """Compute the cells of ``tasks`` that ``store`` does not hold yet, storing each as it
    finishes.  Returns {'computed': k, 'reused': m, 'wall_s': t, 'workers': w}.
    ``priority``: the Dask priority of the cells (higher first) against other work on the
    same ``client``."""
    todo = [t for t in tasks if store.load(t.key) is None]
    seen: set[str] = set()
    unique = []
    for t in todo:                         # identical cells are computed once
        if t.key not in seen:
            seen.add(t.key)
            unique.append(t)
    reused = len(tasks) - len(todo)
    bar = None
    if progress:
        bar = tqdm(total=len(tasks), initial=reused, unit="cell", desc="map", dynamic_ncols=True)
    t0 = time.perf_counter()
    info = {"computed": len(unique), "reused": reused, "workers": 1, "scheduler": ""}

    def done(task: CellTask, res: dict, n_same: int) -> None:
        store.save(res)
        if bar is not None:
            bar.update(n_same)
        if on_cell is not None:
            on_cell(task, res)

    counts = {}
    for t in todo:
        counts[t.key] = counts.get(t.key, 0) + 1
    try:
        if unique and (serial and client is None):
            store.create()
            for t in unique:
                done(t, run_cell(t), counts[t.key])
        elif unique:
            from distributed import as_completed  # Dask only when cells go to worker processes

            own = client is None
            cluster = None
            if scheduler is None:
                _warm(unique[0])    # compiled here once: the local workers load it from the cache
            if own:
                client, cluster = open_client(workers, scheduler, len(unique))
            try:
                store.create()
                warm_up(client, unique[0])
                info["workers"] = len(client.scheduler_info().get("workers", {}))
                info["scheduler"] = str(client.scheduler.address) if scheduler else "local"
                token = uuid.uuid4().hex[:8]
                futs = client.map(run_cell, unique, key=[f"drillwhirl-cell-{t.key[:20]}-{token}" for t in unique],
                                  pure=False, priority=priority)
                by_key = {f.key: t for f, t in zip(futs, unique)}
                try:
                    for fut in as_completed(futs):
                        res = fut.result()
                        t = by_key[fut.key]
                        done(t, res, counts[t.key])
                        fut.release()
                except BaseException:
                    client.cancel(futs)
                    raise
            finally:
                if own:
                    close_client(client, cluster)
    finally:
        if bar is not None:
            bar.close()
    info["wall_s"] = time.perf_counter() - t0
    return info
