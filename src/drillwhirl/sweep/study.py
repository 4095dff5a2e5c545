"""A case's sweep, end to end: overrides → chain → programme → checked step → Dataset."""
from __future__ import annotations

from dataclasses import replace

from ..case.case import Case, SweepSpec, run_options
from ..errors import InputError
from ..model.chain import DiscChain
from ..model.modes import tune_to_mode
from ..model.stability import auto_time_step, check_time_step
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
                   allow_unstable: bool = False, progress=False, checkpoint: str | None = None,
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
        check_time_step(chain, dt, fmax)
    attrs.update({"dt_s": float(dt), "sweep_start_hz": spec.start_hz, "sweep_stop_hz": spec.stop_hz,
                  "sweep_step_hz": spec.step_hz, "sweep_dwell_s": spec.dwell_s, "sweep_direction": spec.direction,
                  "case_source": case.source})
    return run_programme(chain, steps, opts, progress=progress, checkpoint=checkpoint, resume=resume,
                         case_name=case.name, case_attrs=attrs)
