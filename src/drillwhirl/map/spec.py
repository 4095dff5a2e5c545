"""What a map computes: the grid, the chain of every parameter value and the cell tasks.

Default dwell (:func:`default_dwell_s`): ``max(1000 s, 20 / f_min)`` (BHA cases:
``max(15 s, 10 / f_min)``).  The analysed second
half then (a) starts after ≥ 5 lateral damping times 2(M+m)/c of the paper's two-disc
model (105 s), and (b) resolves the synchronous line of the slowest cell: the spectrum
resolution (:meth:`~drillwhirl.spectrum.averaged.SpectrumOptions.resolution_hz`, 5/dwell
with the default 4 half-overlapping segments) is at most a quarter of the lowest speed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np
from tqdm import tqdm

from ..case.case import Case
from ..errors import InputError
from ..model.chain import DiscChain
from ..model.initial import KINDS as INITIAL_KINDS
from ..integrate.solver import FIXED_STEP
from ..model.stability import auto_time_step, check_time_step
from ..regime.classify import RegimeThresholds
from ..schema import get_option
from ..spectrum.averaged import SpectrumOptions
from ..study.sweep import case_chain
from ..sweep.options import RunOptions
from .budget import QUIET_CELLS, check_map, estimate_map
from .cells import CellTask, make_task
from .incline import bha_map_chains, inclined_chains
from .params import MapParameter, get_parameter

#: The start of every cell unless the map says otherwise: the ``[run] initial`` default.
INITIAL_DEFAULT = get_option(RunOptions, "initial").default

__all__ = ["BHA_MIN_DWELL_S", "INITIAL_DEFAULT", "MIN_DWELL_S", "MapSpec", "build_tasks", "default_dwell_s", "map_chains"]

MIN_DWELL_S = 1000.0
#: Floor of the default dwell of a BHA map: its stations' damping ratio 0.05 at their
#: frequencies of 1-100 Hz damps a transient in seconds (the 1000 s floor is five damping
#: times of the paper's two-disc model); the 20 / f_min rule still resolves the slowest spin.
BHA_MIN_DWELL_S = 15.0
#: A BHA map's regimes come from time-domain reductions (contact fraction, mean orbital
#: rate, slip, spin), not from spectra: its slowest spin line is kept 2 resolutions from
#: 0 Hz (10 / f_min: 15 s at 40 rpm) instead of 4.
BHA_RESOLVED_LINES = 2.0
RESOLVED_LINES = 4.0          # synchronous line ≥ this many resolutions away from 0 Hz


def default_dwell_s(speeds_hz, spectrum: SpectrumOptions | None = None, min_dwell_s: float = MIN_DWELL_S,
                    lines: float = None) -> float:
    """The default dwell of a map cell [s]: ``max(min_dwell_s, c · lines / min(speed))``
    (see module doc; 1000 s and 4 lines, 20 / f_min; BHA cases :data:`BHA_MIN_DWELL_S` and
    :data:`BHA_RESOLVED_LINES`, 10 / f_min)."""
    sp = spectrum or SpectrumOptions()
    fmin = float(np.min(speeds_hz))
    # resolution_hz(T) = c / T  ->  T = c * RESOLVED_LINES / fmin
    c = sp.resolution_hz(1.0)
    return float(max(min_dwell_s, c * (RESOLVED_LINES if lines is None else lines) / fmin))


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
        Overrides of the case's ``[run]`` table (``dt_s``, ``method``, ``samples_per_s`` …;
        None keeps the case's value).
    thresholds : RegimeThresholds
        Classifier thresholds.
    predict : bool, optional
        Add the regimes predicted by theory (:mod:`drillwhirl.map.predicted`) beside the
        simulated ones.  Default: yes, except for BHA cases (the theory's screening is
        validated on the paper's chains, not on a buckled, wall-held BHA chain with
        near-gauge stabilisers, and costs minutes for a dozen stations).
    """

    case: Case
    speeds_hz: tuple
    parameter: str
    values: tuple
    dwell_s: float | None = None
    initial: str = INITIAL_DEFAULT
    initial_offset_fraction: float = 0.01
    hook_load_n: float | None = None
    stabilisers: int | None = None
    excite_mode: int | None = None
    run: dict = field(default_factory=dict)
    thresholds: RegimeThresholds = field(default_factory=RegimeThresholds)
    predict: bool | None = None

    @property
    def predicts(self) -> bool:
        """Whether the simulated map gets the theory's predictions (see ``predict``)."""
        return self.case.kind != "bha" if self.predict is None else bool(self.predict)

    @property
    def param(self) -> MapParameter:
        return get_parameter(self.parameter)

    def run_options(self) -> RunOptions:
        """The case's ``[run]`` options with the overrides of :attr:`run`."""
        return self.case.run.override(**self.run)

    def dwell(self) -> float:
        """The dwell of every cell [s] (given, or :func:`default_dwell_s` for the case's spectrum options)."""
        if self.dwell_s is not None:
            return float(self.dwell_s)
        if self.case.kind == "bha":
            return default_dwell_s(self.speeds_hz, self.run_options().spectrum, BHA_MIN_DWELL_S, BHA_RESOLVED_LINES)
        return default_dwell_s(self.speeds_hz, self.run_options().spectrum)


#: Reduction attrs that do not depend on the hook load (kept as map attrs).
STRING_ATTRS = ("case_kind", "reduction_form", "geometric_stiffness", "min_hook_load_n", "string_weight_n",
                 "fe_elements", "stabiliser_count", "stabiliser_depths_rule", "wall_stiffness_source",
                 "modelling_choices", "excite_mode")
#: Per-hook-load reduction attrs stored as map variables over the parameter.
STRING_VARS = {"weight_on_bit_n": ("N", "weight on bit (string weight - hook load)"),
                "neutral_point_m": ("m", "depth of the neutral point (zero axial force)"),
                "hook_load_over_min": ("1", "hook load / minimum hook load")}


def map_chains(spec: MapSpec) -> tuple[list[DiscChain], dict, dict]:
    """The disc chain of every parameter value (one reduction per hook load), the map attrs
    and per-value variables of string cases ({name: array over the values})."""
    case = spec.case
    p = spec.param
    if p.string_only and case.kind != "string":
        raise InputError("--hook-loads", list(spec.values), f"a hook load needs a drill-string case; {case.name} is a "
                                                             f"{case.kind} case (use --param NAME=... instead)")
    if p.bha_only and case.kind != "bha":
        raise InputError("--weights-on-bit", list(spec.values), f"a weight on bit needs a BHA case; {case.name} is a "
                                                                f"{case.kind} case")
    if case.kind == "bha" and p.name in ("weight_on_bit", "inclination"):
        return bha_map_chains(spec)
    chains, per = [], []
    if p.name == "hook_load":
        for v in spec.values:
            ch, a = case_chain(case, spec.excite_mode, float(v), spec.stabilisers)
            chains.append(ch)
            per.append(a)
    else:
        hook = spec.hook_load_n if spec.hook_load_n is not None else getattr(case, "hook_load_n", None)
        base, a = case_chain(case, spec.excite_mode, hook if case.kind == "string" else None, spec.stabilisers)
        chains = inclined_chains(case, base, spec.values) if p.name == "inclination" else \
            [p.apply(base, float(v)) for v in spec.values]
        per = [a] * len(chains)
    n = {c.n for c in chains}
    if len(n) != 1:
        raise InputError("--param", spec.parameter, "values that keep the number of discs")
    attrs = {k: per[0][k] for k in STRING_ATTRS if k in per[0]}
    if case.kind == "string" and p.name != "hook_load" and "hook_load_n" in per[0]:
        attrs["hook_load_n"] = float(per[0]["hook_load_n"])
    attrs = {k: (int(v) if isinstance(v, (bool, np.bool_)) else v) for k, v in attrs.items()
             if isinstance(v, (str, int, float, np.integer, np.floating, bool, np.bool_))}
    variables = {}
    if case.kind == "string":
        for k in STRING_VARS:
            if all(k in a for a in per):
                variables[k] = np.array([float(a[k]) for a in per])
    return chains, attrs, variables


def _n_disc(spec: MapSpec) -> int:
    case = spec.case
    if case.kind == "string":
        return int(spec.stabilisers) if spec.stabilisers is not None else int(case.stabilisers.n)
    if case.kind == "bha":      # an upper estimate before the statics: stabilisers, spans, wall points
        n_stab = sum(c.kind == "stabiliser" for c in case.bha.components)
        return 2 * (n_stab + int(math.ceil(case.bha.length / case.bha_whirl.max_station_spacing_m)) + 1)
    return int(case.chain.n)


def build_tasks(spec: MapSpec, *, workers: int = 1, cells=None, log: Callable[[str], None] | None = None,
                progress: bool = False) -> tuple[list[CellTask], list[DiscChain], dict, dict]:
    """Every cell of the map (speed-major order), the chains, map attrs and per-value
    variables (see :func:`map_chains`), checked before anything runs.

    Before a chain is built the grid's memory and cell files are estimated for ``workers``
    worker processes and the cell folder ``cells`` (:mod:`drillwhirl.map.budget`); a map
    that cannot fit is refused.  The cost of a large map goes to ``log`` (one line) and,
    with ``progress``, a bar counts the cells as they are prepared.

    Raises InputError / StabilityError for bad input (no cell is computed then)."""
    if spec.initial not in INITIAL_KINDS:
        raise InputError("--initial", spec.initial, f"one of {', '.join(INITIAL_KINDS)}")
    if not (0.0 <= spec.initial_offset_fraction < 1.0):
        raise InputError("initial_offset_fraction", spec.initial_offset_fraction, "a fraction in [0, 1)")
    speeds = np.asarray(spec.speeds_hz, dtype=float)
    if speeds.size == 0 or not np.all(np.isfinite(speeds)) or np.any(speeds <= 0):
        raise InputError("--speeds", speeds.tolist(), "speeds > 0 Hz")
    if len(spec.values) == 0:
        raise InputError("--param", spec.parameter, "at least one value")
    values_field = {"hook_load": "--hook-loads", "weight_on_bit": "--weights-on-bit"}.get(spec.parameter, "--param")
    for v in spec.values:
        spec.param.check(float(v), values_field)
    dwell = spec.dwell()
    if not (math.isfinite(dwell) and dwell > 0):
        raise InputError("--dwell", dwell, "a duration > 0 s")
    run = spec.run_options()
    budget = estimate_map(speeds.size, len(spec.values), _n_disc(spec), dwell, run.samples_per_s, run.solver.dt,
                          workers)
    check_map(budget, "--speeds", values_field, "--dwell", cells)
    chains, attrs, variables = map_chains(spec)
    if run.solver.dt is None and run.solver.method in FIXED_STEP:
        budget = replace(budget, dt_s=min(auto_time_step(ch, float(speeds.max())) for ch in chains))
    if log is not None and budget.large:
        log(f"this map: {budget.describe()}")
    bar = tqdm(total=budget.cells, unit="cell", desc="preparing cells", dynamic_ncols=True, leave=False) \
        if progress and budget.cells > QUIET_CELLS else None
    tasks = []
    per_value = [run.override(initial=spec.initial,
                              initial_offset_m=spec.initial_offset_fraction * float(np.min(ch.clearance)))
                 for ch in chains]
    try:
        for i, sp in enumerate(speeds):
            for j, (v, ch) in enumerate(zip(spec.values, chains)):
                opts = per_value[j]
                dt = opts.solver.dt if opts.solver.dt is not None else auto_time_step(ch, float(sp))
                opts = replace(opts, solver=replace(opts.solver, dt=dt))
                if opts.solver.method in FIXED_STEP:
                    check_time_step(ch, dt, float(sp))
                tasks.append(make_task(i, j, float(sp), float(v), ch, opts, dwell))
            if bar is not None:
                bar.update(len(chains))
    finally:
        if bar is not None:
            bar.close()
    return tasks, chains, attrs, variables
