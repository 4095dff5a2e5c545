"""Operating maps: a grid of constant-speed runs over (rotary speed × one parameter).

Each cell is one simulation of ``dwell_s`` seconds at a fixed drive speed
(:func:`drillwhirl.sweep.programme.hold` through :func:`drillwhirl.sweep.runner.run_programme`)
from a documented initial condition:

* ``quiescent`` (default): every disc at rest relative to the borehole axis at a small
  radial offset, ``initial_offset_fraction`` (1 %) of its clearance, spinning with the
  drive.  It is the state of a string brought to speed gently; the offset breaks the
  symmetry of a perfectly centred start.
* ``backward-whirl``: every disc on the wall, already rolling backwards without slip
  (:func:`drillwhirl.model.initial.initial_state`).

Where both starts end in different regimes the two states coexist: the difference of the
two maps is the hysteresis a run-up/run-down shows (:func:`drillwhirl.map.analysis.coexistence`).

The grid, chains and tasks are built in :mod:`.spec` (default dwell there), the cells run
in :mod:`.execute` and the Dataset is assembled in :mod:`.dataset`.

Execution: serially in this process, on a ``distributed.LocalCluster`` of worker processes
(one thread each, as many as cores, by default), or on an existing Dask scheduler.  The
driver stores every cell as it arrives (:class:`~drillwhirl.map.cells.CellStore`) and skips
cells already stored, so an interrupted map resumes where it stopped.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable

import xarray as xr

from .cells import CellStore, CellTask
from .dataset import map_dataset
from .execute import compute_cells
from .predicted import add_prediction, predict_cells
from .spec import MapSpec, build_tasks

__all__ = ["cells_path", "run_map"]


def cells_path(out: str | os.PathLike) -> Path:
    """The cell folder of a map file: ``OUT.cells`` next to it."""
    out = Path(out)
    return out.with_name(out.name + ".cells")


def run_map(spec: MapSpec, cells: str | os.PathLike | None = None, *, serial: bool = False,
            workers: int | None = None, scheduler: str | None = None, client=None, progress: bool = False,
            on_cell: Callable[[CellTask, dict], None] | None = None,
            log: Callable[[str], None] | None = None, priority: int = 0) -> xr.Dataset:
    """Compute (or resume) the map of ``spec`` and return its Dataset.

    Parameters
    ----------
    cells : path, optional
        Folder of the finished cells (default: a temporary folder, removed afterwards).
    serial : bool
        Run the cells one after another in this process (no Dask).
    workers, scheduler, client
        A LocalCluster of ``workers`` processes (default: one per core), the Dask scheduler
        at ``scheduler``, or an existing ``distributed.Client``.
    progress : bool
        A tqdm bar counting cells.
    on_cell : callable, optional
        ``on_cell(task, result)`` after each cell is stored (on the driver).
    log : callable, optional
        Receives one line with the cost of a large map before its cells are built.
    priority : int
        Dask priority of the cells against other work on the same ``client`` (higher first).

    Raises
    ------
    InputError
        For bad input, or a map that cannot fit in memory or on the disk
        (:mod:`drillwhirl.map.budget`), before any cell is built.
    """
    n_workers = 1 if serial else (workers or os.cpu_count() or 1)
    tasks, chains, case_attrs, variables = build_tasks(spec, workers=n_workers, cells=cells, log=log,
                                                       progress=progress)
    tmp = None
    if cells is None:
        tmp = tempfile.TemporaryDirectory(prefix="drillwhirl-map-")
        cells = tmp.name
    store = CellStore(cells)
    pred = None
    if spec.predicts and client is not None and not serial:
        # the theory's prediction on a worker beside the cells (it does not need them):
        # 4.5 s for the report's string map, otherwise the driver's after the last cell
        pred = client.submit(predict_cells, spec, chains, pure=False, priority=priority + 1)
    try:
        info = compute_cells(tasks, store, serial=serial, workers=workers, scheduler=scheduler, client=client,
                             progress=progress, on_cell=on_cell, priority=priority)
        results = {}
        for t in tasks:
            if t.key not in results:
                r = store.load(t.key)
                if r is not None:
                    results[t.key] = r
        info["cell_wall_s"] = float(sum(r["wall_s"] for r in results.values()))
        ds = map_dataset(spec, tasks, chains, results, case_attrs, info, variables)
        return add_prediction(ds, spec, chains, pred.result() if pred is not None else None) if spec.predicts else ds
    finally:
        if tmp is not None:
            tmp.cleanup()
