"""What a map will cost, estimated from its grid, dwell and rates before any cell is built.

Per cell the driver holds a task, the cell's result and its share of the map Dataset;
measured (tracemalloc, a 200 × 20 two-disc map) that is :data:`DRIVER_BYTES_PER_CELL`
plus the per-step reductions, 3 copies of 8 bytes per variable and disc.  Each stored
cell is a small ``.npz`` file (:data:`CELL_FILE_BYTES` on disk with its file-system
block).  A worker runs one cell at a time: the working set of one hold
(:func:`drillwhirl.sweep.budget.estimate_run`).  :func:`check_map` refuses a map that
cannot fit in memory or on the disk in one line naming the axis to shorten; the simulated
time and integrator steps say up front what a very large map will cost
(:meth:`MapBudget.describe`).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass

from ..errors import InputError
from ..sweep.budget import (LARGE_BYTES, LARGE_WALL_S, NOMINAL_STEPS_PER_S, STEP_BYTES_PER_SAMPLE_DISC,
                            available_memory_bytes, free_disk_bytes, human_bytes, human_seconds)
from ..sweep.reductions import STEP_VARS

__all__ = ["CELL_FILE_BYTES", "DRIVER_BYTES_PER_CELL", "MapBudget", "check_map", "estimate_map"]

#: Driver memory per cell besides the reductions (task, result dict, Dataset assembly) [bytes].
DRIVER_BYTES_PER_CELL = 7000.0
#: Disk per stored cell (a ~1.5 kB .npz in a 4 kB block) [bytes].
CELL_FILE_BYTES = 4096.0
#: Largest number of cells a map builds without a progress bar.
QUIET_CELLS = 5000


@dataclass(frozen=True)
class MapBudget:
    """The estimated cost of a map (bytes, seconds)."""

    speeds: int
    values: int
    n_disc: int
    dwell_s: float
    samples_per_s: float
    dt_s: float | None
    workers: int

    @property
    def cells(self) -> int:
        return self.speeds * self.values

    @property
    def simulated_s(self) -> float:
        return self.cells * self.dwell_s

    @property
    def driver_bytes(self) -> float:
        return self.cells * (DRIVER_BYTES_PER_CELL + 3 * 8.0 * len(STEP_VARS) * self.n_disc)

    @property
    def worker_bytes(self) -> float:
        return self.dwell_s * self.samples_per_s * self.n_disc * STEP_BYTES_PER_SAMPLE_DISC

    @property
    def memory_bytes(self) -> float:
        return self.driver_bytes + self.workers * self.worker_bytes

    @property
    def disk_bytes(self) -> float:
        return self.cells * CELL_FILE_BYTES + self.cells * 8.0 * len(STEP_VARS) * self.n_disc

    @property
    def integrator_steps(self) -> float:
        return self.simulated_s / self.dt_s if self.dt_s else math.nan

    @property
    def wall_s(self) -> float:
        return self.integrator_steps / (NOMINAL_STEPS_PER_S * max(1, self.workers))

    @property
    def large(self) -> bool:
        return self.memory_bytes > LARGE_BYTES or (math.isfinite(self.wall_s) and self.wall_s > LARGE_WALL_S) \
            or self.cells > QUIET_CELLS

    def describe(self) -> str:
        steps = (f"{self.integrator_steps:.3g} integrator steps (~{human_seconds(self.wall_s)} on {self.workers} "
                 f"worker(s) at {NOMINAL_STEPS_PER_S:.0e} steps/s each)" if math.isfinite(self.integrator_steps)
                 else "adaptive steps")
        return (f"{self.cells} cells ({self.speeds} speeds x {self.values} values) of {self.dwell_s:g} s = "
                f"{self.simulated_s:.3g} s simulated, {steps}, ~{human_bytes(self.memory_bytes)} of memory, "
                f"~{human_bytes(self.disk_bytes)} of cell files")


def estimate_map(speeds: int, values: int, n_disc: int, dwell_s: float, samples_per_s: float,
                 dt_s: float | None = None, workers: int = 1) -> MapBudget:
    """The :class:`MapBudget` of a grid of ``speeds`` × ``values`` cells (nothing is built)."""
    return MapBudget(int(speeds), int(values), int(n_disc), float(dwell_s), float(samples_per_s), dt_s,
                     max(1, int(workers)))


def check_map(b: MapBudget, speeds_field: str = "--speeds", values_field: str = "--param",
              dwell_field: str = "--dwell", cells: str | os.PathLike | None = None,
              available: float | None = None) -> None:
    """Refuse a map that cannot fit in memory or on the disk of ``cells``: one
    :class:`InputError` naming the longer axis (or the dwell, when one cell alone does not
    fit) with the estimate and how many cells would fit."""
    avail = available_memory_bytes() if available is None else float(available)
    if b.workers * b.worker_bytes > avail:
        fit = avail / (b.workers * b.samples_per_s * b.n_disc * STEP_BYTES_PER_SAMPLE_DISC)
        raise InputError(dwell_field, b.dwell_s, f"a dwell whose cell fits in memory: {b.workers} worker(s) of "
                         f"~{human_bytes(b.worker_bytes)} each, {human_bytes(avail)} free; at most {fit:.3g} s")
    disk = free_disk_bytes(cells)
    for need, have, what in ((b.memory_bytes, avail, "memory"), (b.disk_bytes, disk, "disk")):
        if need > have:
            per_cell = need / b.cells
            fit = int(max(have - (b.workers * b.worker_bytes if what == "memory" else 0.0), 0.0) / per_cell)
            field, count = (speeds_field, b.speeds) if b.speeds >= b.values else (values_field, b.values)
            raise InputError(field, count, f"a grid that fits in {what}: {b.cells} cells ({b.speeds} speeds x "
                             f"{b.values} values) need ~{human_bytes(need)}, {human_bytes(have)} free; at most "
                             f"{fit} cells")
