"""A case's sweep, end to end: overrides → chain → programme → checked step → Dataset."""
from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np

from ..bha.loads import sin_deg
from ..case.case import Case
from ..case.tables import DISC_GRAVITY
from ..errors import DrillwhirlWarning, InputError, StabilityError
from ..integrate.solver import FIXED_STEP
from ..model.chain import DiscChain
from ..model.modes import tune_to_mode
from ..model.stability import auto_time_step, check_time_step, stability_report
from ..reduce.outputs import add_string_outputs
from ..sweep.budget import check_run, estimate_run
from ..sweep.options import RunOptions
from ..sweep.programme import SweepSpec
from ..sweep.runner import run_programme
from .bha_case import bha_case_chain
from .string import reduced_chain

__all__ = ["case_chain", "sweep_spec", "case_run_options", "run_case_sweep"]


def case_chain(case: Case, excite_mode: int | None = None, hook_load_n: float | None = None,
               stabilisers: int | None = None) -> tuple[DiscChain, dict]:
    """The disc chain of a case (reduced from the string for string cases) and attrs
    describing how it was obtained."""
    attrs: dict = {}
    if case.kind == "bha":
        if hook_load_n is not None or stabilisers is not None:
            raise InputError("--hook-load" if hook_load_n is not None else "--stabilisers",
                             hook_load_n if hook_load_n is not None else stabilisers,
                             "nothing for a BHA case (its weight on bit and stabilisers are in the case)")
        chain, attrs, _ = bha_case_chain(case, excite_mode=excite_mode)
        return chain, attrs
    if case.kind == "string":
        chain, attrs = reduced_chain(case, hook_load_n=hook_load_n, stabilisers=stabilisers, excite_mode=excite_mode)
        if case.inclination != 0.0:     # the tributary steel weight (no buoyancy: the paper string is in air)
            chain = chain.with_(force_x=chain.lateral_mass * DISC_GRAVITY * sin_deg(case.inclination))
            attrs["inclination_deg"] = float(case.inclination)
    else:
        chain = case.chain if excite_mode is None else tune_to_mode(case.chain, excite_mode)
    if excite_mode is not None:
        attrs["excite_mode"] = int(excite_mode)
    elif case.excite_mode is not None:
        attrs["excite_mode"] = int(case.excite_mode)
    return chain, attrs


def sweep_spec(case: Case, **over) -> SweepSpec:
    """The case's [sweep] with command-line overrides (None = keep)."""
    over = {k: v for k, v in over.items() if v is not None}
    start, stop = over.get("start_hz", case.sweep.start_hz), over.get("stop_hz", case.sweep.stop_hz)
    if start > stop:
        raise InputError("--start", start, f"<= --stop ({stop:g} Hz): a run-up's start must not exceed its stop")
    return replace(case.sweep, **over)


def case_run_options(run: RunOptions, chain: DiscChain, fmax: float, spectrum_max_hz: float | None = None,
                     **over) -> RunOptions:
    """The run options of a case with ``[run]``-key overrides (None = keep), the automatic
    step resolved for ``chain`` up to ``fmax`` [Hz], and spectra kept up to
    ``spectrum_max_hz`` (None: Nyquist)."""
    opts = run.override(**over)
    if opts.solver.dt is None:
        opts = replace(opts, solver=replace(opts.solver, dt=auto_time_step(chain, fmax)))
    return replace(opts, spectrum=replace(opts.spectrum, max_hz=spectrum_max_hz))


def run_case_sweep(case: Case, *, excite_mode: int | None = None, spec: SweepSpec | None = None,
                   run_over: dict | None = None, hook_load_n: float | None = None, stabilisers: int | None = None,
                   allow_unstable: bool = False, adapt_dt: bool = False, progress=False,
                   checkpoint: str | None = None,
                   resume: bool = False, chain: DiscChain | None = None, fields: dict | None = None,
                   out: str | None = None, log=None):
    """Run the sweep of ``case`` and return its Dataset (with case attrs).

    ``run_over`` replaces ``[run]`` keys (``dt_s``, ``method``, ``rtol``, ``samples_per_s``,
    ...; None keeps the case's value).  Before anything is integrated the run's memory,
    result file and integrator steps are estimated (:mod:`drillwhirl.sweep.budget`): a run
    that cannot fit is refused with an :class:`InputError` naming the option (``fields``
    maps ``dwell_s``, ``samples_per_s``, ``save_samples_per_s`` to the names the user gave,
    e.g. ``--dwell``; ``out`` is the result file, whose disk is checked), and the cost of a
    large one is passed to ``log`` (one line) before it starts."""
    spec = spec or case.sweep
    steps = spec.steps()
    if chain is None:
        chain, attrs = case_chain(case, excite_mode, hook_load_n, stabilisers)
    else:
        attrs = {}
    fmax = max(spec.start_hz, spec.stop_hz)
    # keep the spectra up to 1.5 x the fastest rolling whirl, (R/δ)·f_max (or Nyquist)
    over = dict(run_over or {})
    fs = over.get("samples_per_s") or case.run.samples_per_s
    fkeep = 1.5 * float(np.max(np.asarray(chain.radius) / np.asarray(chain.clearance))) * fmax
    fkeep = fkeep if fkeep < 0.5 * fs else None
    opts = case_run_options(case.run, chain, fmax, fkeep, **over)
    dt = opts.solver.dt
    if opts.solver.method in FIXED_STEP and not allow_unstable:
        try:
            check_time_step(chain, dt, fmax)
        except StabilityError as exc:
            if not adapt_dt:
                raise
            new = auto_time_step(chain, fmax)
            warnings.warn(f"{exc}; adapted to dt_s = {new:.3g} s", DrillwhirlWarning, stacklevel=2)
            dt = new
            opts = replace(opts, solver=replace(opts.solver, dt=new))
    _warn_suspicious(chain, dt, opts, spec, fmax)
    budget = estimate_run(chain, steps, opts)
    check_run(budget, fields, out)
    if log is not None and budget.large:
        log(f"this run: {budget.describe()}")
    attrs.update({"dt_s": float(dt), "sweep_start_hz": spec.start_hz, "sweep_stop_hz": spec.stop_hz,
                  "sweep_step_hz": spec.step_hz, "sweep_dwell_s": spec.dwell_s, "sweep_direction": spec.direction,
                  "case_source": case.source})
    ds = run_programme(chain, steps, opts, progress=progress, checkpoint=checkpoint, resume=resume,
                       case_name=case.name, case_attrs=attrs)
    if case.kind == "string":  # per-stabiliser contact onset and modal participation
        ds = add_string_outputs(ds)
    return ds


def _warn_suspicious(chain, dt, opts, spec, fmax) -> None:
    """Warnings for legal but suspicious settings (see :class:`DrillwhirlWarning`)."""
    if opts.solver.method in FIXED_STEP and chain.contact.enabled:
        rep = stability_report(chain, fmax)
        if rep.contact_rad_s > 0:
            per = 2 * math.pi / rep.contact_rad_s / dt
            if per < 5.0:
                warnings.warn(f"run.dt_s = {dt:g} s resolves the wall mode ({rep.contact_rad_s / (2 * math.pi):.3g} Hz, "
                              f"contact stiffness {chain.contact.stiffness:g} N/m) with only {per:.1f} steps per period; "
                              f"impacts will be inaccurate (auto: {rep.auto_dt_s:.3g} s)", DrillwhirlWarning, stacklevel=3)
    res = opts.spectrum.resolution_hz(spec.dwell_s)
    if res > 0.25 * min(spec.start_hz, spec.stop_hz):
        warnings.warn(f"sweep.dwell_s = {spec.dwell_s:g} s gives a spectral resolution of {res:.3g} Hz, coarse against "
                      f"the lowest speed {min(spec.start_hz, spec.stop_hz):g} Hz: spin and whirl peaks will blur "
                      f"(use a dwell of at least {opts.spectrum.resolution_hz(1.0) / (0.25 * spec.start_hz):.0f} s)",
                      DrillwhirlWarning, stacklevel=3)
