"""Python face of the integrators: a problem, solver options, a trajectory.

A :class:`Problem` bundles compiled callables (see :mod:`drillwhirl.integrate.kernels`
for their contract) with their argument tuple; :class:`SolverOptions` is a value
separate from the model; :func:`solve` returns a :class:`Trajectory` of samples taken at
a fixed rate.  Nothing here knows what the state means.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..errors import InputError
from ..schema import Validated, option
from . import fixed, kernels
from .tableaus import GRID_METHODS, METHOD_ORDER, TABLEAUS, RosenbrockTableau

METHODS = tuple(TABLEAUS)



@dataclass(frozen=True)
class Problem:
    """A compiled first-order system du/dt = f(t, u).

    Attributes
    ----------
    rhs, switch, guard : numba dispatchers
        See the kernel contract.
    rhs_stage : numba dispatcher, optional
        The same right-hand side as the RK4 step's stages call it (see the kernel
        contract); default ``rhs``.
    freeze : numba dispatcher, optional
        Freezes the model's discrete state (contact modes) at located crossings;
        default :func:`~drillwhirl.integrate.kernels.no_freeze`.
    monitor : numba dispatcher, optional
        Called after every accepted step (diagnostics accumulated by the model); default
        :func:`~drillwhirl.integrate.kernels.no_monitor`.
    step_limit : numba dispatcher, optional
        The largest step the model allows in its current regime (``rk4r``, ``rk4w``);
        default :func:`~drillwhirl.integrate.kernels.no_step_limit` (the base step).
    chart, chart_step, chart_rhs, chart_wprep, chart_wsolve : numba dispatchers, optional
        The model's contact frame, the W step it allows there and the system in it
        (``rk4w``); default: the do-nothing callables of :mod:`.kernels` (no W steps).
    args : tuple
        Passed unchanged to every callable.
    n_switch : int
        Number of switching functions.
    scale : ndarray
        Typical magnitude of each state component; absolute tolerance is
        ``atol * scale``.
    wprep, wsolve : numba dispatchers, optional
        W-operator for the Rosenbrock-W method.
    work : ndarray, optional
        Scratch space for ``wprep``/``wsolve``.
    module : str, optional
        Importable module that defines the callables under the names ``rhs``, ``switch``,
        ``guard``, ``wprep``, ``wsolve`` (and optionally ``freeze``, ``monitor``,
        ``step_limit``): the integrators are then specialised for it and cached on disk (:mod:`.specialise`); otherwise the generic kernels are compiled
        for the callables in each process.
    """

    rhs: Callable
    switch: Callable
    guard: Callable
    args: tuple
    n_switch: int
    scale: np.ndarray
    wprep: Callable | None = None
    wsolve: Callable | None = None
    work: np.ndarray | None = None
    module: str | None = None
    freeze: Callable = kernels.no_freeze
    monitor: Callable = kernels.no_monitor
    step_limit: Callable = kernels.no_step_limit
    chart: Callable = kernels.no_chart
    chart_step: Callable = kernels.no_chart_step
    chart_rhs: Callable = kernels.no_chart_rhs
    chart_wprep: Callable = kernels.no_wprep
    chart_wsolve: Callable = kernels.no_wsolve
    rhs_stage: Callable | None = None


@dataclass(frozen=True)
class SolverOptions(Validated):
    """How to integrate (independent of the model); the integrator part of ``[run]``.

    Attributes
    ----------
    method : {'rk4', 'dopri5', 'rosw3', 'rodas5', 'rk4r', 'rk4w'}
        ``rk4`` (default): classical fixed step, order 4.  ``rk4r``: RK4 with
        regime-aware steps, multiples of ``dt`` that the model allows in its current regime
        (free flight, impacts, sustained contact), landing on the output times.  ``rk4w``:
        ``rk4r`` plus linearly implicit Rosenbrock-W steps (ROS34PW2, order 3) in the
        model's contact frame in sustained contact, where the wall mode no longer limits
        the step.  ``dopri5``: adaptive
        Dormand-Prince 5(4).  ``rosw3``: Rosenbrock-W ROS34PW2, order 3(2).  ``rodas5``:
        adaptive Rosenbrock Rodas5P, order 5(4), L-stable, stiffly accurate (the wall and
        friction stiffness are treated implicitly, so the step follows accuracy, not the
        explicit stability limit).
    dt : float, optional
        Step of ``rk4`` and base step of ``rk4r`` (s); initial step of the adaptive methods.  None (``"auto"`` in
        case files): the automatic step of the model (for ``rk4``) or 1e-3 s.
    rtol : float
        Relative tolerance of the adaptive methods.
    atol : float
        Absolute tolerance in units of the problem's state scale.
    h_max : float, optional
        Largest step of the adaptive methods (s); default: the output interval.
    max_steps : int
        Step budget per call.
    """

    TABLE = "run"

    method: str = option("choice", doc="integrator", default="rk4", choices=METHODS)
    dt: float | None = option("float", "s", "time step of rk4 (initial step of adaptive methods)", default=None,
                              key="dt_s", lo=0, lo_open=True, auto=True)
    rtol: float = option("float", "1", "relative tolerance (adaptive methods)", default=1e-6, lo=0, hi=1,
                         lo_open=True, hi_open=True)
    atol: float = option("float", "1", "absolute tolerance in units of the state scale", default=1e-6, lo=0,
                         lo_open=True)
    h_max: float | None = option("float", "s", "largest step of the adaptive methods (default: output interval)",
                                 default=None, lo=0, lo_open=True, in_files=False)
    max_steps: int = option("int", "1", "step budget per call", default=2_000_000_000, lo=1, in_files=False)

    @property
    def order(self) -> int:
        return METHOD_ORDER[self.method]


@dataclass
class Trajectory:
    """Samples of one integration: ``u[k]`` is the state at ``t[k]``.

    ``status`` is 0 on success, else a kernel status code; ``n_done`` counts the samples
    that were written; ``stats`` holds accepted/rejected steps, rhs evaluations and
    located events.
    """

    t: np.ndarray
    u: np.ndarray
    status: int
    n_done: int
    stats: dict = field(default_factory=dict)
    final: np.ndarray | None = None


STATUS_TEXT = {
    kernels.OK: "ok",
    kernels.NONFINITE: "non-finite state",
    kernels.GUARD: "state left its admissible region",
    kernels.MAXSTEPS: "step budget exhausted",
    kernels.UNDERFLOW: "step size underflow",
}


FIXED_STEP = GRID_METHODS
"""The methods on a grid of base steps (driver :func:`.fixed.run_rk4`)."""

RK4R_SUBDIVISION = 8
"""``rk4r`` lays its grid at dt/8 and takes steps of at least 8 grid steps (= rk4's step
dt), at most 16 dt and one output interval: the model's ``step_limit`` lengthens them in
eighths of dt."""


def _grid(options, dt_out: float) -> tuple[int, int]:
    """(grid steps per output interval, smallest step in grid steps) of a fixed-step method."""
    if options.dt is None:
        raise InputError("run.dt", None, f"{options.method} needs a fixed time step dt > 0 s")
    stride = max(1, int(math.ceil(dt_out / options.dt - 1e-9)))
    if options.method in ("rk4r", "rk4w"):
        return stride * RK4R_SUBDIVISION, RK4R_SUBDIVISION
    return stride, 1


def _generic(problem, options, t0, u, dt_out, n_out, atol, out_t, out_u, st):
    """The generic kernels, compiled for the problem's callables (not cached)."""
    if options.method in FIXED_STEP:
        stride, m_min = _grid(options, dt_out)
        wprep = problem.wprep if problem.wprep is not None else kernels.no_wprep
        wsolve = problem.wsolve if problem.wsolve is not None else kernels.no_wsolve
        work = problem.work if problem.work is not None else np.zeros((1, 1, 1))
        stage = problem.rhs_stage if problem.rhs_stage is not None else problem.rhs
        return fixed.run_rk4(problem.rhs, stage, wprep, wsolve, problem.switch, problem.guard, problem.freeze,
                             problem.monitor, problem.step_limit, problem.chart, problem.chart_step, problem.chart_rhs,
                             problem.chart_wprep, problem.chart_wsolve, problem.args, work,
                             _PLACEHOLDER, problem.n_switch, float(t0), u, dt_out / stride, stride, n_out,
                             m_min, options.method == "rk4w", out_t, out_u, st)
    hmax = options.h_max if options.h_max is not None else dt_out
    h0 = options.dt if options.dt is not None else min(hmax, 1e-3)
    method, tab = _adaptive(options.method)
    if method == kernels.ADAPTIVE_ROSENBROCK and problem.wprep is None:
        raise InputError("run.method", options.method, "this problem provides no Jacobian; use rk4 or dopri5")
    wprep = problem.wprep if problem.wprep is not None else kernels.no_wprep
    wsolve = problem.wsolve if problem.wsolve is not None else kernels.no_wsolve
    work = problem.work if problem.work is not None else np.zeros((1, 1, 1))
    return kernels.run_adaptive(method, problem.rhs, wprep, wsolve, problem.switch, problem.guard, problem.freeze,
                                problem.monitor, problem.args, work, tab, problem.n_switch, float(t0), u, dt_out, n_out,
                                options.rtol, atol, h0, hmax, options.max_steps, out_t, out_u, st)


_PLACEHOLDER = TABLEAUS["rosw3"]
"""The tableau argument of the kernels for rk4 and dopri5, which bake their coefficients
in (unused: it keeps one compiled signature for every method), and the W steps' tableau
of rk4w (ROS34PW2, a W-method: any Jacobian approximation keeps its order)."""


def _adaptive(method: str):
    """Kernel method code and tableau of an adaptive method."""
    tab = TABLEAUS[method]
    if isinstance(tab, RosenbrockTableau):
        return kernels.ADAPTIVE_ROSENBROCK, tab
    return kernels.ADAPTIVE_DOPRI5, _PLACEHOLDER


def n_samples(duration: float, samples_per_s: float) -> tuple[int, float]:
    """Number of output samples in ``duration`` and the exact output interval."""
    n = max(1, int(round(duration * samples_per_s)))
    return n, duration / n


def solve(problem: Problem, t0: float, u0: np.ndarray, duration: float, samples_per_s: float,
          options: SolverOptions) -> Trajectory:
    """Integrate ``problem`` from ``(t0, u0)`` over ``duration`` seconds.

    Samples are taken every ``duration/n`` seconds, n = round(duration*samples_per_s),
    excluding t0 and including the end.  For ``rk4`` the step is the largest step not
    above ``options.dt`` that divides the output interval.
    """
    n_out, dt_out = n_samples(duration, samples_per_s)
    u = np.array(u0, dtype=np.float64, copy=True)
    out_t = np.empty(n_out)
    out_u = np.empty((n_out, u.size))
    st = np.zeros(6)
    atol = options.atol * np.asarray(problem.scale, dtype=np.float64)
    if problem.module is not None:
        from .specialise import specialise

        S = specialise(problem.module)
        if options.method in FIXED_STEP:
            stride, m_min = _grid(options, dt_out)
            work = problem.work if problem.work is not None else np.zeros((1, 1, 1))
            status, done = S.run_rk4(problem.args, work, _PLACEHOLDER, problem.n_switch, float(t0), u, dt_out / stride,
                                     stride, n_out, m_min, options.method == "rk4w", out_t, out_u, st)
        else:
            hmax = options.h_max if options.h_max is not None else dt_out
            h0 = options.dt if options.dt is not None else min(hmax, 1e-3)
            method, tab = _adaptive(options.method)
            status, done = S.run_adaptive(method, problem.args, problem.work, tab, problem.n_switch, float(t0), u,
                                          dt_out, n_out, options.rtol, atol, h0, hmax, options.max_steps, out_t,
                                          out_u, st)
    else:
        status, done = _generic(problem, options, t0, u, dt_out, n_out, atol, out_t, out_u, st)
    stats = {"accepted_steps": int(st[0]), "rejected_steps": int(st[1]), "rhs_evaluations": int(st[2]),
             "located_events": int(st[3]), "last_step_s": float(st[4]), "t_reached_s": float(st[5])}
    return Trajectory(t=out_t[:done], u=out_u[:done], status=int(status), n_done=int(done), stats=stats,
                      final=u)
