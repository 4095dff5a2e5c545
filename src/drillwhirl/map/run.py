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

Default dwell (:func:`default_dwell_s`): ``max(1000 s, 20 / f_min)``.  The analysed second
half then (a) starts after ≥ 5 lateral damping times 2(M+m)/c of the paper's two-disc
model (105 s), and (b) resolves the synchronous line of the slowest cell: the spectrum
resolution (:meth:`~drillwhirl.spectrum.averaged.SpectrumOptions.resolution_hz`, 5/dwell
with the default 4 half-overlapping segments) is at most a quarter of the lowest speed.

Execution: serially in this process, on a ``distributed.LocalCluster`` of worker processes
(one thread each, as many as cores, by default), or on an existing Dask scheduler.  The
driver stores every cell as it arrives (:class:`~drillwhirl.map.cells.CellStore`) and skips
cells already stored, so an interrupted map resumes where it stopped.
"""
from __future__ import annotations

import json
import logging
import math
import os
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from .. import __version__
from ..errors import InputError
from ..model.chain import DiscChain
from ..model.initial import KINDS as INITIAL_KINDS
from ..regime.classify import (BACKWARD, RegimeThresholds, add_regimes, regime_attrs, worst_regime)
from ..sweep.runner import STEP_VARS
from .cells import STATUS_OK, CellStore, CellTask, make_task, run_cell
from .params import PARAMETERS, MapParameter, get_parameter

MIN_DWELL_S = 1000.0
RESOLVED_LINES = 4.0          # synchronous line ≥ this many resolutions away from 0 Hz


def default_dwell_s(speeds_hz, spectrum=None) -> float:
    """The default dwell of a map cell [s]: ``max(1000 s, 20 / min(speed))`` (see module doc)."""
    from ..spectrum.averaged import SpectrumOptions

    sp = spectrum or SpectrumOptions()
    fmin = float(np.min(speeds_hz))
    # resolution_hz(T) = c / T  ->  T = c * RESOLVED_LINES / fmin
    c = sp.resolution_hz(1.0)
    return float(max(MIN_DWELL_S, c * RESOLVED_LINES / fmin))


@dataclass(frozen=True)
class MapSpec:
    """What to map.

    Attributes
    ----------
    case : Case
        A validated case (:func:`drillwhirl.case.load_case`).
    speeds_hz : tuple of float
        Drive speeds [Hz] (> 0).
    parameter : str
        Name of the second axis (:data:`drillwhirl.map.params.PARAMETERS`).
    values : tuple of float
        Its values (SI units of the parameter).
    dwell_s : float, optional
        Simulated time per cell [s]; default :func:`default_dwell_s`.
    initial : str
        'quiescent' or 'backward-whirl'.
    initial_offset_fraction : float
        Radial offset of the quiescent start, as a fraction of each disc's clearance.
    hook_load_n : float, optional
        Hook load of a string case when the parameter is not ``hook_load`` (default:
        the case's ``hook_load_n``).
    stabilisers : int, optional
        Number of stabilisers of a string case (default: the reduction's).
    excite_mode : int, optional
        Tune the unbalance to this lateral mode (default: the case's).
    run : dict
        Overrides of the case's ``[run]`` table (``dt_s``, ``method``, ``samples_per_s`` …).
    thresholds : RegimeThresholds
        Classifier thresholds.
    """

    case: object
    speeds_hz: tuple
    parameter: str
    values: tuple
    dwell_s: float | None = None
    initial: str = "quiescent"
    initial_offset_fraction: float = 0.01
    hook_load_n: float | None = None
    stabilisers: int | None = None
    excite_mode: int | None = None
    run: dict = field(default_factory=dict)
    thresholds: RegimeThresholds = field(default_factory=RegimeThresholds)

    @property
    def param(self) -> MapParameter:
        return get_parameter(self.parameter)

    def run_table(self) -> dict:
        """The case's ``[run]`` table with the overrides of :attr:`run`."""
        r = dict(self.case.run)
        r.update({k: v for k, v in self.run.items() if v is not None})
        return r

    def dwell(self) -> float:
        """The dwell of every cell [s] (given, or :func:`default_dwell_s` for the case's spectrum options)."""
        if self.dwell_s is not None:
            return float(self.dwell_s)
        from ..spectrum.averaged import SpectrumOptions

        r = self.run_table()
        sp = SpectrumOptions(settle_fraction=r["settle_fraction"], n_segments=r["segments"], overlap=r["overlap"])
        return default_dwell_s(self.speeds_hz, sp)


def _reduced(case, excite_mode, hook, stabilisers) -> tuple[DiscChain, dict]:
    from ..sweep.study import case_chain

    try:
        return case_chain(case, excite_mode, hook, stabilisers)
    except ModuleNotFoundError as exc:
        raise InputError("CASE", case.name, f"string cases need the reduction drillwhirl.reduce ({exc})") from None


#: Reduction attrs that do not depend on the hook load (kept as map attrs).
_STRING_ATTRS = ("case_kind", "reduction_form", "geometric_stiffness", "min_hook_load_n", "string_weight_n",
                 "fe_elements", "stabiliser_count", "stabiliser_depths_rule", "wall_stiffness_source",
                 "modelling_choices", "excite_mode")
#: Per-hook-load reduction attrs stored as map variables over the parameter.
_STRING_VARS = {"weight_on_bit_n": ("N", "weight on bit (string weight - hook load)"),
                "neutral_point_m": ("m", "depth of the neutral point (zero axial force)"),
                "hook_load_over_min": ("1", "hook load / minimum hook load")}


def map_chains(spec: MapSpec) -> tuple[list[DiscChain], dict, dict]:
    """The disc chain of every parameter value (one reduction per hook load), the map attrs
    and per-value variables of string cases ({name: array over the values})."""
    case = spec.case
    p = spec.param
    if p.string_only and case.kind != "string":
        raise InputError("--hook-loads", list(spec.values), f"a hook load needs a drill-string case; {case.name} is a "
                                                             "disc chain (use --param NAME=... instead)")
    chains, per = [], []
    if p.name == "hook_load":
        for v in spec.values:
            ch, a = _reduced(case, spec.excite_mode, float(v), spec.stabilisers)
            chains.append(ch)
            per.append(a)
    else:
        hook = spec.hook_load_n if spec.hook_load_n is not None else getattr(case, "hook_load_n", None)
        base, a = _reduced(case, spec.excite_mode, hook if case.kind == "string" else None, spec.stabilisers)
        chains = [p.apply(base, float(v)) for v in spec.values]
        per = [a] * len(chains)
    n = {c.n for c in chains}
    if len(n) != 1:
        raise InputError("--param", spec.parameter, "values that keep the number of discs")
    attrs = {k: per[0][k] for k in _STRING_ATTRS if k in per[0]}
    if case.kind == "string" and p.name != "hook_load" and "hook_load_n" in per[0]:
        attrs["hook_load_n"] = float(per[0]["hook_load_n"])
    attrs = {k: (int(v) if isinstance(v, (bool, np.bool_)) else v) for k, v in attrs.items()
             if isinstance(v, (str, int, float, np.integer, np.floating, bool, np.bool_))}
    variables = {}
    if case.kind == "string":
        for k in _STRING_VARS:
            if all(k in a for a in per):
                variables[k] = np.array([float(a[k]) for a in per])
    return chains, attrs, variables


def build_tasks(spec: MapSpec) -> tuple[list[CellTask], list[DiscChain], dict, dict]:
    """Every cell of the map (speed-major order), the chains, map attrs and per-value
    variables (see :func:`map_chains`), checked before anything runs.

    Raises InputError / StabilityError for bad input (no cell is computed then)."""
    from ..case.case import run_options
    from ..model.stability import auto_time_step, check_time_step

    if spec.initial not in INITIAL_KINDS:
        raise InputError("--initial", spec.initial, f"one of {', '.join(INITIAL_KINDS)}")
    if not (0.0 <= spec.initial_offset_fraction < 1.0):
        raise InputError("initial_offset_fraction", spec.initial_offset_fraction, "a fraction in [0, 1)")
    speeds = np.asarray(spec.speeds_hz, dtype=float)
    if speeds.size == 0 or not np.all(np.isfinite(speeds)) or np.any(speeds <= 0):
        raise InputError("--speeds", speeds.tolist(), "speeds > 0 Hz")
    if len(spec.values) == 0:
        raise InputError("--param", spec.parameter, "at least one value")
    for v in spec.values:
        spec.param.check(float(v), "--hook-loads" if spec.parameter == "hook_load" else "--param")
    dwell = spec.dwell()
    if not (math.isfinite(dwell) and dwell > 0):
        raise InputError("--dwell", dwell, "a duration > 0 s")
    chains, attrs, variables = map_chains(spec)
    run = spec.run_table()
    tasks = []
    for i, sp in enumerate(speeds):
        for j, (v, ch) in enumerate(zip(spec.values, chains)):
            r = dict(run)
            dt = r["dt_s"] if r.get("dt_s") is not None else auto_time_step(ch, float(sp))
            r["dt_s"] = dt
            r["initial"] = spec.initial
            r["initial_offset_m"] = spec.initial_offset_fraction * float(np.min(ch.clearance))
            opts = run_options(r)
            if opts.solver.method == "rk4":
                check_time_step(ch, dt, float(sp))
            tasks.append(make_task(i, j, float(sp), float(v), ch, opts, dwell))
    return tasks, chains, attrs, variables


# ------------------------------------------------------------------------- execution
def open_client(workers: int | None = None, scheduler: str | None = None, n_cells: int | None = None):
    """A Dask client: on ``scheduler`` if given, else on a new ``LocalCluster`` of worker
    processes (one thread each; ``workers`` of them, default the number of cores, never
    more than the cells).  Returns (client, cluster or None)."""
    from distributed import Client, LocalCluster

    if scheduler:
        import dask

        try:
            return Client(scheduler, timeout=dask.config.get("distributed.comm.timeouts.connect")), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError("--scheduler", scheduler, f"the address of a running Dask scheduler ({exc})") from None
    if workers is not None and not (isinstance(workers, int) and workers >= 1):
        raise InputError("--workers", workers, "an integer >= 1")
    n = workers or os.cpu_count() or 1
    if n_cells:
        n = max(1, min(n, n_cells))
    cluster = LocalCluster(n_workers=n, processes=True, threads_per_worker=1, dashboard_address=":0",
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def _warm(task: CellTask) -> float:
    """Run a 10 s version of ``task`` so this process compiles (or loads) the kernels."""
    from dataclasses import replace as _replace

    t0 = time.perf_counter()
    run_cell(_replace(task, dwell_s=max(10.0, 40.0 / task.options.samples_per_s)))
    return time.perf_counter() - t0


def warm_up(client, task: CellTask) -> dict:
    """Compile the kernels on every worker at once before the cells are submitted (Numba
    compiles once per process; ``cache=True`` turns most of it into a load).  Returns
    {worker: seconds}; failures are ignored (a worker that fails here fails its cells)."""
    try:
        return client.run(_warm, task)
    except Exception:      # noqa: BLE001 - best effort, the cells report real errors
        return {}


def compute_cells(tasks: list[CellTask], store: CellStore, *, serial: bool = False, workers: int | None = None,
                  scheduler: str | None = None, client=None, progress: bool = False,
                  on_cell: Callable[[CellTask, dict], None] | None = None) -> dict:
    """Compute the cells of ``tasks`` that ``store`` does not hold yet, storing each as it
    finishes.  Returns {'computed': k, 'reused': m, 'wall_s': t, 'workers': w}."""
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
        from tqdm import tqdm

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
            from distributed import as_completed

            own = client is None
            cluster = None
            if own:
                client, cluster = open_client(workers, scheduler, len(unique))
            try:
                store.create()
                warm_up(client, unique[0])
                info["workers"] = len(client.scheduler_info().get("workers", {}))
                info["scheduler"] = str(client.scheduler.address) if scheduler else "local"
                token = uuid.uuid4().hex[:8]
                futs = client.map(run_cell, unique, key=[f"drillwhirl-cell-{t.key[:20]}-{token}" for t in unique],
                                  pure=False)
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
                    client.close()
                    if cluster is not None:
                        cluster.close()
    finally:
        if bar is not None:
            bar.close()
    info["wall_s"] = time.perf_counter() - t0
    return info


# -------------------------------------------------------------------------- assembly
def assemble(spec: MapSpec, tasks: list[CellTask], chains: list[DiscChain], results: dict[str, dict],
             case_attrs: dict | None = None, provenance: dict | None = None,
             variables: dict | None = None) -> xr.Dataset:
    """The map Dataset from the cell results (``results[key]``).

    Dimensions ``speed`` [Hz], ``<parameter>`` (e.g. ``hook_load`` [N]), ``disc`` and
    ``mode``.  Per cell and disc every per-step reduction of the runner (contact
    fraction, whirl and peak frequency, peak normal force, slip, spin …), ``regime``
    (CF flags) and the bending indicators; per cell ``status``, ``safe`` (no backward whirl
    at any disc), ``worst_regime`` and ``time_step_s``; per parameter value the disc
    ``radius_m``, ``clearance_m`` and the lateral natural frequencies ``lateral_mode_hz``.
    """
    from ..model.modes import lateral_modes
    from ..sweep.runner import STEP_VARS as SV

    p = spec.param
    pname = p.name
    S, P = len(spec.speeds_hz), len(spec.values)
    n = chains[0].n
    arr = {k: np.full((S, P, n), np.nan) for k in SV}
    status = np.full((S, P), -1, dtype=np.int8)
    dt = np.full((S, P), np.nan)
    steps = np.zeros((S, P), dtype=np.int64)
    messages = []
    for t in tasks:
        r = results.get(t.key)
        dt[t.i, t.j] = t.options.solver.dt if t.options.solver.dt is not None else np.nan
        if r is None:
            continue
        for k in SV:
            arr[k][t.i, t.j] = r[k]
        status[t.i, t.j] = r["status"]
        steps[t.i, t.j] = r.get("solver_steps", 0)
        if r["status"] != STATUS_OK and r.get("message"):
            messages.append(f"speed {t.speed_hz:g} Hz, {pname} {t.value:g}: {r['message']}")
    data = {}
    for k, (units, long) in SV.items():
        data[k] = (("speed", pname, "disc"), arr[k], {"units": units, "long_name": long})
    data["radius_m"] = ((pname, "disc"), np.array([np.asarray(c.radius, float) for c in chains]),
                        {"units": "m", "long_name": "disc radius R"})
    data["clearance_m"] = ((pname, "disc"), np.array([np.asarray(c.clearance, float) for c in chains]),
                           {"units": "m", "long_name": "radial clearance delta"})
    modes = np.array([lateral_modes(c).frequencies_hz for c in chains])
    data["lateral_mode_hz"] = ((pname, "mode"), modes,
                               {"units": "Hz", "long_name": "lateral natural frequency of the chain without contact"})
    for k, v in (variables or {}).items():
        units, long = _STRING_VARS[k]
        data[k] = ((pname,), np.asarray(v, float), {"units": units, "long_name": long})
    data["status"] = (("speed", pname), status,
                      {"units": "1", "long_name": "cell status", "flag_values": np.array([-1, 0, 1], dtype=np.int8),
                       "flag_meanings": "missing ok diverged"})
    data["time_step_s"] = (("speed", pname), dt, {"units": "s", "long_name": "integrator time step of the cell"})
    data["solver_steps"] = (("speed", pname), steps, {"units": "1", "long_name": "accepted integrator steps"})
    names = chains[0].disc_names()
    coords = {
        "speed": ("speed", np.asarray(spec.speeds_hz, float), {"units": "Hz", "long_name": "rotary (drive) speed"}),
        pname: (pname, np.asarray(spec.values, float), {"units": p.units, "long_name": p.long_name}),
        "disc": ("disc", np.arange(n), {"units": "1", "long_name": "disc index (0 = top)"}),
        "disc_name": ("disc", np.array(names, dtype=object), {"long_name": "disc name"}),
        "mode": ("mode", np.arange(1, n + 1), {"units": "1", "long_name": "lateral mode number"}),
    }
    ds = xr.Dataset(data, coords=coords)
    ds = add_regimes(ds, spec.thresholds)
    reg = ds["regime"].transpose("speed", pname, "disc").values
    backward = np.isin(reg, BACKWARD).any(axis=-1)
    safe = ((status == STATUS_OK) & ~backward).astype(np.int8)
    ds["backward_whirl_discs"] = (("speed", pname), np.isin(reg, BACKWARD).sum(axis=-1).astype(np.int8),
                                  {"units": "1", "long_name": "number of discs in backward whirl"})
    ds["safe"] = (("speed", pname), safe,
                  {"units": "1", "long_name": "safe operating point: the cell ran and no disc whirls backward",
                   "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "unsafe safe"})
    wattrs = regime_attrs(spec.thresholds)
    wattrs["long_name"] = "most harmful regime over the discs"
    ds["worst_regime"] = (("speed", pname), worst_regime(reg, axis=-1), wattrs)
    c = spec.case
    opts = tasks[0].options
    attrs = {
        "drillwhirl_kind": "map",
        "drillwhirl_version": __version__,
        "title": f"drillwhirl operating map of {c.name}: rotary speed x {pname}",
        "case": c.name,
        "case_source": getattr(c, "source", ""),
        "case_kind": c.kind,
        "parameter": pname,
        "parameter_units": p.units,
        "parameter_long_name": p.long_name,
        "initial": spec.initial,
        "initial_offset_fraction": float(spec.initial_offset_fraction),
        "dwell_s": spec.dwell(),
        "settle_fraction": opts.spectrum.settle_fraction,
        "spectrum_resolution_hz": opts.spectrum.resolution_hz(spec.dwell()),
        "samples_per_s": opts.samples_per_s,
        "solver_method": opts.solver.method,
        "n_disc": n,
        "n_cells": S * P,
        "completed_cells": int(np.sum(status >= 0)),
        "diverged_cells": int(np.sum(status == 1)),
        "regime_thresholds_json": json.dumps(spec.thresholds.to_dict(), sort_keys=True),
        "run_options_json": json.dumps(opts.to_dict(), sort_keys=True, default=str),
        "safe_definition": "a cell is safe when it ran and no disc is in backward whirl (rolling or slipping)",
        "initial_condition": ("quiescent: discs at rest at initial_offset_fraction x clearance from the axis, "
                              "spinning with the drive" if spec.initial == "quiescent" else
                              "backward-whirl: discs on the wall, rolling backwards without slip"),
    }
    if spec.excite_mode is not None:
        attrs["excite_mode"] = int(spec.excite_mode)
    if spec.stabilisers is not None:
        attrs["stabilisers"] = int(spec.stabilisers)
    if messages:
        attrs["diverged_json"] = json.dumps(messages)
    for k, v in (case_attrs or {}).items():
        attrs.setdefault(k, v)
    attrs["provenance_json"] = json.dumps(provenance or {}, sort_keys=True, default=str)
    ds.attrs.update(attrs)
    return ds


def cells_path(out: str | os.PathLike) -> Path:
    """The cell folder of a map file: ``OUT.cells`` next to it."""
    out = Path(out)
    return out.with_name(out.name + ".cells")


def run_map(spec: MapSpec, cells: str | os.PathLike | None = None, *, serial: bool = False,
            workers: int | None = None, scheduler: str | None = None, client=None, progress: bool = False,
            on_cell: Callable[[CellTask, dict], None] | None = None) -> xr.Dataset:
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
    """
    import tempfile

    tasks, chains, case_attrs, variables = build_tasks(spec)
    tmp = None
    if cells is None:
        tmp = tempfile.TemporaryDirectory(prefix="drillwhirl-map-")
        cells = tmp.name
    store = CellStore(cells)
    try:
        info = compute_cells(tasks, store, serial=serial, workers=workers, scheduler=scheduler, client=client,
                             progress=progress, on_cell=on_cell)
        results = {}
        for t in tasks:
            if t.key not in results:
                r = store.load(t.key)
                if r is not None:
                    results[t.key] = r
        info["cell_wall_s"] = float(sum(r["wall_s"] for r in results.values()))
        return assemble(spec, tasks, chains, results, case_attrs, info, variables)
    finally:
        if tmp is not None:
            tmp.cleanup()


__all__ = ["MapSpec", "build_tasks", "compute_cells", "assemble", "run_map", "open_client", "cells_path",
           "default_dwell_s", "PARAMETERS", "STEP_VARS"]
