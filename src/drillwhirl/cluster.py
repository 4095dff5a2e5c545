"""Dask clients for independent work: one local cluster setup for sweeps and map cells.

Independent runs (the two modes of a study, the cells of a map) go to separate worker
*processes* (one thread each: the compiled kernels hold the GIL-free inner loop, and Numba
compiles once per process).  :func:`open_client` starts a ``distributed.LocalCluster`` of
such workers, or connects to a running scheduler; Dask is imported only here, on demand.
"""
from __future__ import annotations

import logging
import os

from .errors import InputError

__all__ = ["open_client", "close_client"]


def open_client(workers: int | None = None, scheduler: str | None = None, n_tasks: int | None = None):
    """A Dask client and its cluster: on ``scheduler`` if given (cluster None), else on a new
    ``LocalCluster`` of worker processes, one thread each -- ``workers`` of them (default:
    one per core), never more than ``n_tasks``."""
    # Dask is optional at import time of drillwhirl: only work that outgrows one process needs it
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout=dask.config.get("distributed.comm.timeouts.connect")), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError("--scheduler", scheduler, f"the address of a running Dask scheduler ({exc})") from None
    if workers is not None and not (isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1):
        raise InputError("--workers", workers, "an integer >= 1")
    n = workers or os.cpu_count() or 1
    if n_tasks:
        n = max(1, min(n, n_tasks))
    cluster = LocalCluster(n_workers=n, processes=True, threads_per_worker=1, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def close_client(client, cluster) -> None:
    """Close a client from :func:`open_client` (and its local cluster)."""
    client.close()
    if cluster is not None:
        cluster.close()
