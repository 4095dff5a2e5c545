"""One map cell: a constant-speed run of one disc chain, and the on-disk store of cells.

A :class:`CellTask` carries everything a worker needs (the chain, the speed, the dwell and
the run options), so a cell's numbers depend on the task alone: the same task gives the
same bytes serially, on a local cluster or on a remote one.  Its ``key`` is a SHA-256 of
exactly those inputs (and of the drillwhirl version), so a stored cell is reused only by
an identical cell.

The :class:`CellStore` is a folder with one ``<key>.npz`` per finished cell, each written
under a temporary name, flushed and renamed into place, so a cell file is either complete
or absent: an interrupted map restarts without recomputing its finished cells.
"""
from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._version import __version__
from ..errors import DivergenceError
from ..model.chain import DiscChain
from ..sweep.dataset import chain_parameters
from ..sweep.options import RunOptions
from ..sweep.programme import hold
from ..sweep.reductions import STEP_VARS
from ..sweep.runner import run_programme

CELL_FORMAT = 1
STATUS_OK, STATUS_DIVERGED = 0, 1


@dataclass(frozen=True)
class CellTask:
    """One cell of a map.

    Attributes
    ----------
    i, j : int
        Index of the cell on the speed and parameter axes.
    speed_hz : float
        Constant drive speed [Hz].
    value : float
        Value of the map parameter (SI; informative, already applied to ``chain``).
    chain : DiscChain
        The chain to run.
    options : RunOptions
        Solver, sampling, spectrum and initial condition.
    dwell_s : float
        Simulated time [s]; the first ``options.spectrum.settle_fraction`` is transient.
    key : str
        Content hash of the inputs (see :func:`cell_key`).
    """

    i: int
    j: int
    speed_hz: float
    value: float
    chain: DiscChain
    options: RunOptions
    dwell_s: float
    key: str


def cell_key(chain: DiscChain, speed_hz: float, dwell_s: float, options: RunOptions) -> str:
    """SHA-256 of everything that decides a cell's result."""
    blob = {"format": CELL_FORMAT, "version": __version__, "chain": chain_parameters(chain),
            "speed_hz": float(speed_hz), "dwell_s": float(dwell_s), "options": options.to_dict()}
    return hashlib.sha256(json.dumps(blob, sort_keys=True, default=str).encode()).hexdigest()


def make_task(i: int, j: int, speed_hz: float, value: float, chain: DiscChain, options: RunOptions,
              dwell_s: float) -> CellTask:
    return CellTask(i, j, float(speed_hz), float(value), chain, options, float(dwell_s),
                    cell_key(chain, speed_hz, dwell_s, options))


def run_cell(task: CellTask) -> dict:
    """Run one cell (on whichever process calls it) and return its per-disc reductions.

    Returns a dict with every :data:`~drillwhirl.sweep.reductions.STEP_VARS` entry as an
    array over the discs, ``status`` (0 ok, 1 diverged: values NaN), ``message``
    (the divergence, else ''), ``solver_steps``, ``key`` and ``wall_s`` (provenance).
    """
    t0 = time.perf_counter()
    n = task.chain.n
    out: dict = {"key": task.key, "status": STATUS_OK, "message": ""}
    try:
        ds = run_programme(task.chain, hold(task.speed_hz, task.dwell_s), task.options)
        for k in STEP_VARS:
            out[k] = np.asarray(ds[k].values[0], dtype=float)
        out["solver_steps"] = int(ds.attrs.get("solver_accepted_steps", 0))
    except DivergenceError as exc:
        for k in STEP_VARS:
            out[k] = np.full(n, np.nan)
        out["status"] = STATUS_DIVERGED
        out["message"] = str(exc)
        out["solver_steps"] = 0
    out["wall_s"] = time.perf_counter() - t0
    return out


class CellStore:
    """A folder of finished cells (``<key>.npz``), written atomically."""

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)

    def file(self, key: str) -> Path:
        return self.path / f"{key}.npz"

    def create(self) -> None:
        self.path.mkdir(parents=True, exist_ok=True)
        for p in self.path.glob(".*.tmp-*"):       # left by a killed writer
            try:
                p.unlink()
            except OSError:
                pass

    def has(self, key: str) -> bool:
        return self.file(key).is_file()

    def load(self, key: str) -> dict | None:
        """The stored result of ``key``, or None (absent or unreadable)."""
        f = self.file(key)
        if not f.is_file():
            return None
        try:
            with np.load(f, allow_pickle=False) as z:
                meta = json.loads(bytes(z["meta"]).decode())
                if meta.get("key") != key:
                    return None
                out = dict(meta)
                for k in STEP_VARS:
                    out[k] = z[k].copy()
            return out
        except (OSError, ValueError, KeyError):
            return None

    def save(self, result: dict) -> Path:
        key = result["key"]
        meta = {k: result[k] for k in ("key", "status", "message", "solver_steps", "wall_s")}
        arrays = {k: np.asarray(result[k], dtype=float) for k in STEP_VARS}
        arrays["meta"] = np.frombuffer(json.dumps(meta, sort_keys=True).encode(), dtype=np.uint8)
        f = self.file(key)
        tmp = self.path / f".{f.name}.tmp-{os.getpid()}"
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, f)
        return f

    def keys(self) -> set[str]:
        return {p.stem for p in self.path.glob("*.npz")} if self.path.is_dir() else set()
