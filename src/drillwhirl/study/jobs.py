"""Sweeps as jobs for worker processes: a case, overrides and an output file per job."""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

from ..case.case import case_from_table, load_case
from ..errors import DrillwhirlWarning
from ..netcdf import write_dataset
from .sweep import run_case_sweep, sweep_spec

__all__ = ["SweepJob", "compile_kernels", "run_sweep_job"]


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
    t0 = time.perf_counter()
    c = load_case(job.case)
    if job.patch:
        table = {k: (dict(v) if isinstance(v, dict) else v) for k, v in c.table.items()}
        for section, values in job.patch.items():
            table.setdefault(section, {}).update(values)
        c = case_from_table(table, c.source + " (patched: " + ", ".join(
            f"{s_}.{k}" for s_, v in job.patch.items() for k in v) + ")")
    spec = sweep_spec(c, **job.spec)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DrillwhirlWarning)
        ds = run_case_sweep(c, excite_mode=job.excite_mode, spec=spec, run_over=job.run,
                            hook_load_n=job.hook_load_n)
    write_dataset(ds, job.out)
    return {"label": job.label or job.out, "out": job.out, "wall_s": time.perf_counter() - t0,
            "steps": int(ds.sizes["step"]), "integrator_steps": int(ds.attrs.get("solver_accepted_steps", 0)),
            "warnings": sorted({str(w.message) for w in caught if issubclass(w.category, DrillwhirlWarning)})}


def compile_kernels(case: str = "paper-two-disc") -> float:
    """Compile (or load from the Numba cache) the integration kernels in this process, by
    a 20 s hold of ``case``; returns the seconds it took.

    Call it before starting local worker processes: they then load the kernels from the
    cache instead of each compiling them, which on a cold cache took twice the CPU time
    and made a compiling worker (it holds the GIL) miss Dask's heartbeats, with a
    traceback on the console.  One compilation serves every case: the fixed-grid methods
    share one kernel, and every disc chain has the same argument types."""
    t0 = time.perf_counter()
    c = load_case(case)
    spec = sweep_spec(c, start_hz=0.1, stop_hz=0.1, step_hz=0.01, dwell_s=20.0, direction="up")
    run_case_sweep(c, spec=spec)
    return time.perf_counter() - t0
