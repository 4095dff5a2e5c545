"""The named interface between the model and its compiled kernels.

Everything the compiled functions of :mod:`.dynamics`, :mod:`.jacobian` and
:mod:`.observe` read is a :class:`KernelArgs`: a named tuple of NumPy arrays, with the
parameters in record arrays (one named float64 field per quantity), so no kernel indexes
a table column or a drive slot by number: a kernel reads ``tab[i].clearance``,
``drive[0].omega0``; Python reads the same fields as arrays, ``args.table.clearance``
(:class:`numpy.recarray`).

* :class:`DiscTable` -- the per-disc parameters, one record per disc (N records of the
  fields of :class:`DiscTable`), named as on :class:`~drillwhirl.model.chain.DiscChain` and
  :class:`~drillwhirl.model.chain.ContactLaw`, plus precomputed inverses (``inv_``).
* :class:`Drive` -- the constants of the current drive segment
  Ψ(t) = ψ₀ + Ω₀ (t − t₀) + ½ α (t − t₀)², one record, so that
  :func:`set_drive` rewrites them in place between calls of the integrators.
* :class:`KernelArgs` -- the ``args`` of the kernel contract (see
  :mod:`drillwhirl.integrate.kernels`): table, lateral and torsional stiffness, drive,
  the frozen contact mode (1.0 while the wall pushes disc i, else 0.0) and the exact
  contact diagnostics that :func:`drillwhirl.model.dynamics.monitor` accumulates after
  every integrator step (columns :data:`DIAG_COLUMNS`, from the time in
  ``diagnostics_from`` on; :func:`reset_diagnostics`, :func:`read_diagnostics`).
* :class:`StateParts` -- the state layout.  The state vector (length 6N+2) is
  x(N), y(N), θ(N), ẋ(N), ẏ(N), θ̇(N), W_f, W_o (W_f: work of friction, W_o: work of every
  other non-conservative force and of the drive).  :func:`split_state` names its parts
  in Python (one state or a sample array); compiled code indexes it through the
  :class:`StateOffsets` of :func:`state_offsets`, from the same definition.

Numba types these named tuples by their class, so the classes live at module level
here: a compiled function taking them is cached on disk and found again by a later
process.

Why records and not one array per quantity: Numba passes every array of ``args`` to
every compiled call as 7 (1-D) to 11 (3-D) machine arguments.  With the 29 arrays the
table, the drive and the step rule used to be, ``args`` was 262 machine arguments (80
now); LLVM's inliner counts each as a saving of inlining, so it inlined the right-hand
side into every caller, cold event code included.  Together with the RK4 stages' own
inline right-hand side (``dynamics.rhs_stage``) the first compilation went from
17.2–18.7 s to 14.2–15.6 s (``benchmarks/bench_compile.py``, alternating runs); the
record fields cost nothing per step (``benchmarks/bench_step.py``).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from .._jit import njit

N_DISC_BLOCKS = 6      # x, y, θ, ẋ, ẏ, θ̇: N values each, in this order; then W_f, W_o
N_ACCUMULATORS = 2

# columns of KernelArgs.diagnostics (one row per disc), accumulated over the analysed window
DIAG_ONSETS = 0          # contact onsets (located crossings into the pushing mode)
DIAG_CONTACT_TIME = 1    # time with the wall pushing [s]
DIAG_MAX_FN = 2          # largest wall force F_n at a step end [N]
DIAG_MAX_RHO = 3         # largest radius ρ at a step end [m]
DIAG_COLUMNS = ("onsets", "contact_time_s", "max_normal_force_n", "max_rho_m")


class DiscTable(NamedTuple):
    """The fields of the per-disc records ``KernelArgs.table`` (float64, SI units)."""

    lateral_mass: np.ndarray          # M̃ = M + m [kg]
    unbalance: np.ndarray             # m e [kg m]
    torsional_inertia: np.ndarray     # J̃ = J + m e² [kg m²]
    phase: np.ndarray                 # φ [rad]
    lateral_damping: np.ndarray       # c [N s/m]
    torsional_damping: np.ndarray     # c_t [N m s/rad]
    radius: np.ndarray                # R [m]
    clearance: np.ndarray             # δ [m]
    max_radius: np.ndarray            # runaway limit of ρ [m] (the guard)
    contact_stiffness: np.ndarray     # k_s [N/m]
    contact_damping: np.ndarray       # c_s [N s/m]
    friction: np.ndarray              # μ_d [-]
    slip_velocity: np.ndarray         # V_0 [m/s]
    contact_on: np.ndarray            # 1.0 with a wall, 0.0 without
    inv_lateral_mass: np.ndarray      # 1/M̃ [1/kg]
    inv_effective_inertia: np.ndarray  # 1/(J̃ − (m e)²/M̃) = 1/(J + m e² M/M̃) [1/(kg m²)]
    inv_slip_velocity: np.ndarray     # 1/V_0 [s/m]
    force_x: np.ndarray               # constant lateral force F_x (gravity toward the low side) [N]
    force_y: np.ndarray               # constant lateral force F_y [N]
    wall_rate: np.ndarray             # ω_c = √((k_s + K_ii)/M̃), the wall mode [rad/s] (rk4r's step rule)
    friction_rate_per_n: np.ndarray   # μ_d/V_0 (1/M̃ + R²/J_eff): friction damper rate per newton [1/(N s)]


class Drive(NamedTuple):
    """The fields of the drive record ``KernelArgs.drive`` (one record, float64)."""

    t0: np.ndarray        # segment start t₀ [s]
    psi0: np.ndarray      # Ψ(t₀) [rad]
    omega0: np.ndarray    # Ψ̇(t₀) [rad/s]
    alpha: np.ndarray     # Ψ̈ [rad/s²]


class StepRule(NamedTuple):
    """The fields of the step-rule record ``KernelArgs.steps``: what
    :func:`drillwhirl.model.dynamics.step_limit` needs beside the table (one record,
    float64; ``last_event`` is rewritten by ``freeze``)."""

    free_step: np.ndarray     # largest step in free flight from the free modes [s]
    free_rate: np.ndarray     # fastest free (wall-less) lateral or torsional angular frequency [rad/s] (rk4w)
    memory: np.ndarray        # after a located crossing, this long at the smallest step [s]
    last_event: np.ndarray    # time of the last located crossing (or integration start) [s]


class KernelArgs(NamedTuple):
    """The ``args`` every compiled callable of the model receives."""

    table: np.recarray                # N records of the DiscTable fields
    lateral_stiffness: np.ndarray     # K, N×N [N/m]
    torsional_stiffness: np.ndarray   # K_t, N×N [N m/rad]
    drive: np.recarray                # 1 record of the Drive fields
    contact_mode: np.ndarray          # N: 1.0 while the wall pushes disc i (frozen per step)
    diagnostics: np.ndarray           # N×4: the DIAG_* columns, written by dynamics.monitor
    diagnostics_from: np.ndarray      # length 1: start of the analysed window [s]
    steps: np.recarray                # 1 record of the StepRule fields: the regime-aware step rule of rk4r and rk4w
    chart_state: np.ndarray           # 6N+2: scratch, the x, y state of a contact-frame state
    chart_lu: np.ndarray              # (2N, 6, 6): the contact-frame W operator's LU per disc, then scratch


class StateParts(NamedTuple):
    """Named parts of a state vector (views of it)."""

    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    theta_rate: np.ndarray            # θ̇, relative to the drive
    friction_work: np.ndarray         # W_f [J]
    other_work: np.ndarray            # W_o [J]


def state_size(n: int) -> int:
    """Length of the state vector of an N-disc chain."""
    return N_DISC_BLOCKS * n + N_ACCUMULATORS


def disc_count(size: int) -> int:
    """N from the length of a state vector (6N+2)."""
    n, rest = divmod(size - N_ACCUMULATORS, N_DISC_BLOCKS)
    if rest or n < 1:
        raise ValueError(f"a state of length {size} is not 6N+2 for any N >= 1")
    return n


class StateOffsets(NamedTuple):
    """Where each part of a state vector starts (the per-disc parts are N long)."""

    x: int
    y: int
    theta: int
    vx: int
    vy: int
    theta_rate: int
    friction_work: int
    other_work: int


def _state_offsets(n):
    return StateOffsets(0, n, 2 * n, 3 * n, 4 * n, 5 * n, 6 * n, 6 * n + 1)


# The compiled twin: the same offsets inside the kernels (``u[o.vx + i]`` is ẋ_i).  The
# kernels index the state through offsets, not through views: a view is an array struct
# built at every call, and slicing the state into views in rhs, switch and guard made the
# rk4 integration about twice as slow (benchmarks/bench_sweep.py, part a).
state_offsets = njit(cache=True, inline="always")(_state_offsets)
state_offsets.__doc__ = """Compiled :class:`StateOffsets` of an ``n``-disc state (the layout
:func:`split_state` slices by)."""


def split_state(u: np.ndarray) -> StateParts:
    """Views of the parts of a state ``u`` (shape (6N+2,)) or of a sample array (shape
    (..., 6N+2), the state along the last axis).

    The per-disc parts have shape (..., N); the accumulators ``friction_work`` and
    ``other_work`` have shape (...): a 0-d view for a single state (``float()`` reads
    it; ``p.friction_work[...] = w`` writes it).  Writing to a part writes to ``u``.
    """
    n = disc_count(u.shape[-1])
    o = _state_offsets(n)
    return StateParts(u[..., o.x:o.x + n], u[..., o.y:o.y + n], u[..., o.theta:o.theta + n], u[..., o.vx:o.vx + n],
                      u[..., o.vy:o.vy + n], u[..., o.theta_rate:o.theta_rate + n], u[..., o.friction_work],
                      u[..., o.other_work])


def records(values: NamedTuple) -> np.recarray:
    """The record array of ``values`` (a :class:`DiscTable`, :class:`Drive` or
    :class:`StepRule` of equal-length float64 columns): one aligned float64 field per
    name, in order."""
    dtype = np.dtype([(name, np.float64) for name in values._fields], align=True)
    out = np.zeros(len(values[0]), dtype=dtype)
    for name in values._fields:
        out[name] = getattr(values, name)
    return out.view(np.recarray)


def _column(values, n: int) -> np.ndarray:
    a = np.empty(n)
    a[:] = values
    return a


def pack(chain, max_radius_factor: float | None = None, free_step: float = 0.05, memory: float = 2.0,
         free_rate: float = 0.0) -> KernelArgs:
    """The :class:`KernelArgs` of ``chain`` (drive zero, every disc free of the wall).

    ``max_radius_factor``: a disc farther than this many clearances from the axis stops
    a run as diverged (default 10 with contact, 1e4 without).  ``free_step`` and
    ``memory`` [s] set rk4r's step rule and ``free_rate`` [rad/s] rk4w's (:class:`StepRule`; see
    :func:`drillwhirl.model.dynamics.step_limit` and :func:`drillwhirl.model.chart.chart_step`).
    """
    n = chain.n
    c = chain.contact
    on = bool(c.enabled)
    if max_radius_factor is None:
        max_radius_factor = 10.0 if on else 1e4
    lateral_mass = _column(chain.lateral_mass, n)
    unbalance = _column(chain.unbalance, n)
    torsional_inertia = _column(chain.torsional_inertia, n)
    slip_velocity = _column(c.slip_velocity, n)
    table = DiscTable(
        lateral_mass=lateral_mass,
        unbalance=unbalance,
        torsional_inertia=torsional_inertia,
        phase=_column(chain.phase, n),
        lateral_damping=_column(chain.lateral_damping, n),
        torsional_damping=_column(chain.torsional_damping, n),
        radius=_column(chain.radius, n),
        clearance=_column(chain.clearance, n),
        max_radius=_column(max_radius_factor * np.maximum(np.asarray(chain.clearance), 1e-12), n),
        contact_stiffness=_column(c.stiffness, n),
        contact_damping=_column(c.damping, n),
        friction=_column(c.friction, n),
        slip_velocity=slip_velocity,
        contact_on=_column(1.0 if on else 0.0, n),
        inv_lateral_mass=1.0 / lateral_mass,
        inv_effective_inertia=1.0 / (torsional_inertia - unbalance ** 2 / lateral_mass),
        inv_slip_velocity=1.0 / slip_velocity,
        force_x=_column(chain.force_x, n),
        force_y=_column(chain.force_y, n),
        wall_rate=np.sqrt((_column(c.stiffness, n) + np.diag(np.asarray(chain.lateral_stiffness, float)))
                          / lateral_mass),
        friction_rate_per_n=_column(c.friction, n) / slip_velocity
        * (1.0 / lateral_mass + _column(chain.radius, n) ** 2
           / (torsional_inertia - unbalance ** 2 / lateral_mass)),
    )
    drive = Drive(np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1))
    return KernelArgs(table=records(table),
                      lateral_stiffness=np.array(chain.lateral_stiffness, dtype=np.float64, order="C"),
                      torsional_stiffness=np.array(chain.torsional_stiffness, dtype=np.float64, order="C"),
                      drive=records(drive), contact_mode=np.zeros(n), diagnostics=np.zeros((n, len(DIAG_COLUMNS))),
                      diagnostics_from=np.zeros(1),
                      steps=records(StepRule(np.array([float(free_step)]), np.array([float(free_rate)]),
                                             np.array([float(memory)]), np.zeros(1))),
                      chart_state=np.zeros(state_size(n)), chart_lu=np.zeros((2 * n, 6, 6)))


def set_drive(args: KernelArgs, t0: float, psi0: float, omega0: float, alpha: float = 0.0) -> None:
    """Set the drive segment Ψ(t) = ψ₀ + Ω₀(t−t₀) + ½α(t−t₀)² (rad, rad/s, rad/s²) in place."""
    args.drive[0] = Drive(t0, psi0, omega0, alpha)


def reset_diagnostics(args: KernelArgs, t_from: float) -> None:
    """Zero the contact diagnostics and start their window at ``t_from`` [s] (in place)."""
    args.diagnostics[:] = 0.0
    args.diagnostics_from[0] = t_from


def read_diagnostics(args: KernelArgs) -> dict[str, np.ndarray]:
    """The contact diagnostics accumulated since :func:`reset_diagnostics`, per disc
    (names :data:`DIAG_COLUMNS`; copies)."""
    return {name: args.diagnostics[:, k].copy() for k, name in enumerate(DIAG_COLUMNS)}
