"""A case's sweep, end to end: overrides → chain → programme → checked step → Dataset."""
from __future__ import annotations

from dataclasses import replace

from ..case.case import Case, SweepSpec, run_options
from ..errors import InputError
from ..model.chain import DiscChain
from ..model.modes import tune_to_mode
import warnings

from ..errors import DrillwhirlWarning, StabilityError
from ..model.stability import auto_time_step, check_time_step, stability_report
from .runner import run_programme


def case_chain(case: Case, excite_mode: int | None = None, hook_load_n: float | None = None,
               stabilisers: int | None = None) -> tuple[DiscChain, dict]:
    """The disc chain of a case (reduced from the string for string cases) and attrs
    describing how it was obtained."""
    attrs: dict = {}
    if case.kind == "string":
        from ..reduce.case import reduced_chain

        chain, attrs = reduced_chain(case, hook_load_n=hook_load_n, stabilisers=stabilisers)
    else:
        chain = case.chain
    mode = excite_mode if excite_mode is not None else None
    if mode is not None:
        chain = tune_to_mode(chain, mode)
        attrs["excite_mode"] = int(mode)
    elif case.excite_mode is not None:
        attrs["excite_mode"] = int(case.excite_mode)
    return chain, attrs


def sweep_spec(case: Case, **over) -> SweepSpec:
    """The case's [sweep] with command-line overrides (None = keep)."""
    spec = replace(case.sweep, **{k: v for k, v in over.items() if v is not None})
    if spec.start_hz > spec.stop_hz:
        raise InputError("--start", spec.start_hz, f"<= --stop ({spec.stop_hz:g} Hz): a run-up's start must not exceed its stop")
    return spec


def run_case_sweep(case: Case, *, excite_mode: int | None = None, spec: SweepSpec | None = None,
                   run_over: dict | None = None, hook_load_n: float | None = None, stabilisers: int | None = None,
                   allow_unstable: bool = False, adapt_dt: bool = False, progress=False,
                   checkpoint: str | None = None,
                   resume: bool = False, chain: DiscChain | None = None):
    """Run the sweep of ``case`` and return its Dataset (with case attrs)."""
    spec = spec or case.sweep
    steps = spec.steps()
    if chain is None:
        chain, attrs = case_chain(case, excite_mode, hook_load_n, stabilisers)
    else:
        attrs = {}
    run = dict(case.run)
    run.update({k: v for k, v in (run_over or {}).items() if v is not None})
    fmax = max(spec.start_hz, spec.stop_hz)
    dt = run["dt_s"] if run.get("dt_s") is not None else auto_time_step(chain, fmax)
    run["dt_s"] = dt
    # keep the spectra up to 1.5 x the fastest rolling whirl, (R/δ)·f_max (or Nyquist)
    import numpy as np

    fkeep = 1.5 * float(np.max(np.asarray(chain.radius) / np.asarray(chain.clearance))) * fmax
    fkeep = fkeep if fkeep < 0.5 * run["samples_per_s"] else None
    opts = run_options(run, spectrum_max_hz=fkeep)
    if opts.solver.method == "rk4" and not allow_unstable:
        try:
            check_time_step(chain, dt, fmax)
        except StabilityError as exc:
            if not adapt_dt:
                raise
            new = auto_time_step(chain, fmax)
            warnings.warn(f"{exc}; adapted to dt_s = {new:.3g} s", DrillwhirlWarning, stacklevel=2)
            run["dt_s"] = dt = new
            opts = run_options(run, spectrum_max_hz=fkeep)
    _warn_suspicious(chain, dt, opts, spec, fmax)
    attrs.update({"dt_s": float(dt), "sweep_start_hz": spec.start_hz, "sweep_stop_hz": spec.stop_hz,
                  "sweep_step_hz": spec.step_hz, "sweep_dwell_s": spec.dwell_s, "sweep_direction": spec.direction,
                  "case_source": case.source})
    ds = run_programme(chain, steps, opts, progress=progress, checkpoint=checkpoint, resume=resume,
                       case_name=case.name, case_attrs=attrs)
    if case.kind == "string":  # per-stabiliser contact onset and modal participation
        from ..reduce.outputs import add_string_outputs

        ds = add_string_outputs(ds)
    return ds


def _warn_suspicious(chain, dt, opts, spec, fmax) -> None:
    """Warnings for legal but suspicious settings (see :class:`DrillwhirlWarning`)."""
    if opts.solver.method == "rk4" and chain.contact.enabled:
        rep = stability_report(chain, fmax)
        if rep.contact_rad_s > 0:
            per = 2 * 3.141592653589793 / rep.contact_rad_s / dt
            if per < 5.0:
                warnings.warn(f"run.dt_s = {dt:g} s resolves the wall mode ({rep.contact_rad_s / 6.283185307179586:.3g} Hz, "
                              f"contact stiffness {chain.contact.stiffness:g} N/m) with only {per:.1f} steps per period; "
                              f"impacts will be inaccurate (auto: {rep.auto_dt_s:.3g} s)", DrillwhirlWarning, stacklevel=3)
    res = opts.spectrum.resolution_hz(spec.dwell_s)
    if res > 0.25 * min(spec.start_hz, spec.stop_hz):
        warnings.warn(f"sweep.dwell_s = {spec.dwell_s:g} s gives a spectral resolution of {res:.3g} Hz, coarse against "
                      f"the lowest speed {min(spec.start_hz, spec.stop_hz):g} Hz: spin and whirl peaks will blur "
                      f"(use a dwell of at least {opts.spectrum.resolution_hz(1.0) / (0.25 * spec.start_hz):.0f} s)",
                      DrillwhirlWarning, stacklevel=3)
