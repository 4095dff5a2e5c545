"""Equations of motion of the disc chain, compiled for the integrators.

Derived from the Lagrangian of the paper (Eq. 1-7, with the ½ of Eq. 3 restored).  With
a_i = Ψ + θ_i + φ_i, Ω_i = Ψ̇ + θ̇_i (absolute spin), ε_i = m_i e_i (the unbalance),
M̃_i = M_i + m_i and J̃_i = J_i + m_i e_i², per disc

    M̃ ẍ − ε sin a θ̈ = ε Ω² cos a + ε Ψ̈ sin a + F_x
    M̃ ÿ + ε cos a θ̈ = ε Ω² sin a − ε Ψ̈ cos a + F_y
    −ε sin a ẍ + ε cos a ÿ + J̃ θ̈ = −J̃ Ψ̈ + M_θ

where F = F_c − K x − c ẋ + wall force, M_θ = −K_t θ − c_t θ̇ + R F_t, and F_c the constant
lateral force of the disc (its weight component toward the low side in an inclined hole,
zero in a vertical one).  The 3×3 inertia block
is solved in closed form (its Schur complement J̃ − ε²/M̃ = J + m e² M/M̃ is > 0).

State vector (length 6N+2, named by :func:`~drillwhirl.model.layout.split_state`):
x(N), y(N), θ(N), ẋ(N), ẏ(N), θ̇(N), W_f, W_o, where W_f is the work done by friction and
W_o the work of every other non-conservative force and of the drive, so that
E(t) − E(0) = W_f + W_o holds exactly for the ODE (E = kinetic + lateral and torsional
springs + wall spring − F_c·r, the constant force being conservative).

The compiled functions take the :class:`~drillwhirl.model.layout.KernelArgs` built by
:func:`pack`.  The drive angle is Ψ(t) = ψ₀ + Ω₀ (t − t₀) + ½ α (t − t₀)² within a
segment; the segment constants live in ``args.drive`` (:func:`set_drive`).

**Contact mode** (``args.contact_mode``): whether the wall pushes disc i is a discrete
state, frozen over each integrator step by :func:`freeze` from the sign of the switching
function at the step start.  Within a step the wall force is the smooth branch of the
active mode -- :func:`~drillwhirl.contact.laws.pushing_normal_force` k_s(ρ−δ) + c_s ρ̇
when pushing, 0 when not -- so the right-hand side is smooth inside every step even
though the physical force jumps by c_s ρ̇ at onset; the kernels end a step exactly where
a switching function changes sign, and the next step starts in the new mode.  Friction
is :func:`~drillwhirl.contact.laws.friction_force`, the law the Jacobian
(:mod:`.jacobian`) and the diagnostics (:mod:`.observe`) use too.

The exact Jacobian (``wprep``, ``wsolve``) lives in :mod:`.jacobian`; this module
re-exports it, so that it defines every callable of the kernel contract under its name
(:mod:`drillwhirl.integrate.specialise` imports them from here).
"""
from __future__ import annotations

import math

import numpy as np
from .._jit import njit

from ..contact.laws import contact_switch, friction_force, normal_force, pushing_normal_force
from .chain import DiscChain
from .jacobian import make_work, wprep, wsolve
from .chart import chart, chart_step, chart_wprep, chart_wsolve, contact_frame_rates, contact_frame_to_cartesian
from .stability import free_rate, free_step
from .layout import (DIAG_CONTACT_TIME, DIAG_MAX_FN, DIAG_MAX_RHO, DIAG_ONSETS, pack, set_drive, split_state,
                     state_offsets, state_size)

__all__ = ["rhs", "switch", "guard", "freeze", "monitor", "step_limit", "chart", "chart_step", "chart_rhs",
           "chart_wprep", "chart_wsolve", "wprep", "wsolve", "make_work", "pack", "set_drive", "state_size",
           "state_scale", "make_problem"]


def state_scale(chain: DiscChain, frequency_hz: float = 1.0) -> np.ndarray:
    """Typical magnitude of each state component (for absolute tolerances).

    The work integrals W_f, W_o get an infinite scale: they are outside the error norm of
    the adaptive methods.  They feed nothing back into the dynamics, and under ``rodas5``
    (whose order conditions need the exact Jacobian) they are only 2nd order, because
    their rows of the Jacobian are left zero: in the norm they made the step control
    follow the bookkeeping instead of the motion (steps ~3 ms at rtol 1e-4 in rolling
    contact).  So with ``rodas5`` the energy-balance residual E − E₀ − W_f − W_o is O(h²);
    the fixed-step and W-methods integrate them to their full order."""
    n = chain.n
    d = np.maximum(np.asarray(chain.clearance, dtype=float), 1e-6)
    w = 2 * math.pi * max(frequency_hz, 1e-3)
    s = np.empty(state_size(n))
    p = split_state(s)
    p.x[:] = d
    p.y[:] = d
    p.theta[:] = 1e-2
    p.vx[:] = d * w
    p.vy[:] = d * w
    p.theta_rate[:] = 1e-2 * w
    p.friction_work[...] = np.inf     # out of the error norm (see above)
    p.other_work[...] = np.inf
    return s


@njit(cache=True, fastmath={"contract", "arcp", "nsz"})
def rhs(t, u, args, du):
    """du/dt for the disc chain (see module docstring)."""
    tab, K, Kt = args.table, args.lateral_stiffness, args.torsional_stiffness
    drive, mode = args.drive, args.contact_mode
    n = tab.size
    o = state_offsets(n)
    tau = t - drive[0].t0
    psi = drive[0].psi0 + drive[0].omega0 * tau + 0.5 * drive[0].alpha * tau * tau
    psid = drive[0].omega0 + drive[0].alpha * tau
    psidd = drive[0].alpha
    wf = 0.0
    wo = 0.0
    tq_el_sum = 0.0
    for i in range(n):
        x = u[o.x + i]
        y = u[o.y + i]
        th = u[o.theta + i]
        vx = u[o.vx + i]
        vy = u[o.vy + i]
        w = u[o.theta_rate + i]
        fx = tab[i].force_x      # the constant lateral force (0 in a vertical hole)
        fy = tab[i].force_y
        tq = 0.0
        for j in range(n):
            fx -= K[i, j] * u[o.x + j]
            fy -= K[i, j] * u[o.y + j]
            tq -= Kt[i, j] * u[o.theta + j]
        tq_el_sum += tq
        c = tab[i].lateral_damping
        ct = tab[i].torsional_damping
        fx -= c * vx
        fy -= c * vy
        tq -= ct * w
        spin = psid + w
        wo -= c * (vx * vx + vy * vy) + ct * w * spin
        if tab[i].contact_on > 0.0:
            r2 = x * x + y * y
            dl = tab[i].clearance
            pushing = mode[i] > 0.0
            if (pushing or r2 > dl * dl) and r2 > 0.0:
                rho = math.sqrt(r2)
                gap = rho - dl
                irho = 1.0 / rho
                nx = x * irho
                ny = y * irho
                rhod = nx * vx + ny * vy
                if pushing:
                    fn = pushing_normal_force(gap, rhod, tab[i].contact_stiffness, tab[i].contact_damping)
                    wo -= tab[i].contact_damping * rhod * rhod     # = (k_s gap − F_n) ρ̇: the dashpot
                elif gap > 0.0:
                    wo += tab[i].contact_stiffness * gap * rhod     # released while penetrating: E holds ½k_s gap²
                if pushing:
                    R = tab[i].radius
                    vrel = spin * R + nx * vy - ny * vx
                    ft = friction_force(vrel * tab[i].inv_slip_velocity, fn, tab[i].friction)
                    fx += -fn * nx - ft * ny
                    fy += -fn * ny + ft * nx
                    tq += R * ft
                    wf += ft * vrel
        imt = tab[i].inv_lateral_mass
        ub = tab[i].unbalance
        jt = tab[i].torsional_inertia
        a = psi + th + tab[i].phase
        s = math.sin(a)
        co = math.cos(a)
        mo2 = ub * spin * spin
        mpp = ub * psidd
        b1 = mo2 * co + mpp * s + fx
        b2 = mo2 * s - mpp * co + fy
        b3 = -jt * psidd + tq
        thdd = (b3 + ub * (s * b1 - co * b2) * imt) * tab[i].inv_effective_inertia
        du[o.x + i] = vx
        du[o.y + i] = vy
        du[o.theta + i] = w
        du[o.vx + i] = (b1 + ub * s * thdd) * imt
        du[o.vy + i] = (b2 - ub * co * thdd) * imt
        du[o.theta_rate + i] = thdd
    du[o.friction_work] = wf
    du[o.other_work] = wo + psid * tq_el_sum


rhs_stage = njit(cache=True, inline="always", fastmath={"contract", "arcp", "nsz"})(rhs.py_func)
"""The same :func:`rhs`, compiled inline where it is called: into the RK4 step's stage
loop (the kernel contract's ``rhs_stage``) and into :func:`chart_rhs`.  A call of
:func:`rhs` that LLVM does not inline keeps the reference counts of every array of
``args`` around it (~0.2 µs per RK4 step, measured); inlined once here, the rest of the
kernels can call :func:`rhs` without inlining it (see :mod:`.layout` for what that saves
of the first compilation).
"""


@njit(cache=True, inline="always")
def chart_rhs(t, v, args, dv):
    """The rates of a contact-frame state ``v`` (``rk4w``'s W steps, see
    :mod:`~drillwhirl.model.chart`): :func:`rhs` at its x, y state, turned into
    contact-frame rates."""
    u = args.chart_state
    contact_frame_to_cartesian(v, args, u)
    rhs_stage(t, u, args, dv)
    contact_frame_rates(v, u, args, dv)


@njit(cache=True)
def switch(t, u, args, g):
    """Two switching functions per disc.  g[i]: > 0 exactly while the wall pushes
    (:func:`~drillwhirl.contact.laws.contact_switch`); g[N+i] = ρ − δ, whose crossings
    bound the stretches where the wall spring holds energy without pushing (just after a
    release), so that the energy bookkeeping is smooth inside every step too."""
    tab = args.table
    n = tab.size
    o = state_offsets(n)
    for i in range(n):
        if tab[i].contact_on > 0.0:
            x = u[o.x + i]
            y = u[o.y + i]
            rho = math.sqrt(x * x + y * y)
            rhod = 0.0
            if rho > 1e-300:
                rhod = (x * u[o.vx + i] + y * u[o.vy + i]) / rho
            gap = rho - tab[i].clearance
            g[i] = contact_switch(gap, rhod, tab[i].contact_stiffness, tab[i].contact_damping)
            g[n + i] = gap
        else:
            g[i] = -1.0
            g[n + i] = -1.0


@njit(cache=True)
def freeze(t, u, g, args):
    """Freeze the contact mode of every disc for the coming step: pushing iff g_i > 0
    (``g`` is the kernel's record of the switching functions, which after a located
    crossing holds the post-crossing side).  Records t as the last event for
    :func:`step_limit` (it is called at the start and after every located crossing)."""
    mode = args.contact_mode
    for i in range(mode.size):
        mode[i] = 1.0 if g[i] > 0.0 else 0.0
    args.steps[0].last_event = t


WALL_SAFETY = 0.8        # rk4r: fraction of RK4's stability limit of the wall mode / friction damper
RADIUS_ERROR = 0.03      # rk4r: (ω_c h)⁴ F_n/(k_s δ) at most this (a rolling radius, hence whirl, error ~6e-4)
NEAR_WALL = 0.9          # rk4r: a free disc beyond this fraction of its clearance takes rk4's step
WHIRL_STEPS = 40.0       # rk4r: steps per period of the fastest whirl (R/δ·spin in contact, spin in free flight)


@njit(cache=True)
def step_limit(t, u, args):
    r"""The largest RK4 step [s] of the regime at (t, u) (``rk4r``, see the kernel contract).

    * Within ``args.steps.memory`` of the last located crossing (impacts, bouncing, a
      release, the start of an integration): 0, i.e. the kernel's smallest step, rk4's
      accuracy step (1/6 of the wall period: impacts stay resolved as with ``rk4``).
    * Otherwise the smallest over the discs of

      - free flight: ``args.steps.free_step`` (the free modes) and 1/40 of the spin period,
        but 0 (rk4's step) as soon as a free disc is beyond 0.9 of its clearance: the
        approach to the wall decides whether a marginal orbit touches it at all;
      - sustained contact (frozen to pushing): 0.8 × RK4's stability limit of the wall
        mode, 2√2/ω_c, and of the friction damper at the present force,
        2.785/λ_f with λ_f = μ_d F_n/V_0 (1/M̃ + R²/J_eff); the accuracy of the pressed
        radius, (ω_c h)⁴ ≤ 0.03 k_s δ/F_n (RK4 at ω_c h misplaces it by
        ≈ 0.02 (ω_c h)⁴ F_n/k_s, measured on rolling runs of both modes, so the whirl ratio
        −R/ρ·spin stays within ~6e-4); and 1/40 of the rolling whirl period δ/(R·spin).

    In sustained contact the 49 Hz wall mode is not resolved (it is quasi-static there,
    and RK4 at ω_c h ≈ 2 damps what rings of it); the onsets and releases are located as
    with rk4 and followed by the small step.
    """
    rule = args.steps
    near = t - rule[0].last_event < rule[0].memory     # (one exit: see monitor)
    tab = args.table
    drive = args.drive
    mode = args.contact_mode
    n = tab.size
    o = state_offsets(n)
    lim = rule[0].free_step
    tau = t - drive[0].t0
    psid = drive[0].omega0 + drive[0].alpha * tau
    for i in range(n):
        spin = abs(psid + u[o.theta_rate + i])
        if spin > 0.0:
            lim = min(lim, 2.0 * math.pi / (WHIRL_STEPS * spin))
        if tab[i].contact_on > 0.0 and mode[i] <= 0.0:
            x = u[o.x + i]
            y = u[o.y + i]
            if x * x + y * y > (NEAR_WALL * tab[i].clearance) ** 2:
                near = True         # free but near the wall: whether and how it touches decides the outcome
        if tab[i].contact_on > 0.0 and mode[i] > 0.0:
            x = u[o.x + i]
            y = u[o.y + i]
            rho = math.sqrt(x * x + y * y)
            lim = min(lim, WALL_SAFETY * 2.0 * math.sqrt(2.0) / tab[i].wall_rate)
            if rho > 0.0:
                rhod = (x * u[o.vx + i] + y * u[o.vy + i]) / rho
                fn = pushing_normal_force(rho - tab[i].clearance, rhod, tab[i].contact_stiffness,
                                          tab[i].contact_damping)
                lam = tab[i].friction_rate_per_n * abs(fn)
                if lam > 0.0:
                    lim = min(lim, WALL_SAFETY * 2.785 / lam)
                    # RK4 misplaces the pressed radius by ≈ 0.02 (ω_c h)⁴ F_n/k_s (measured): keep
                    # 0.02 (ω_c h)⁴ F_n/(k_s δ), the whirl ratio's error, within 0.02·RADIUS_ERROR
                    r4 = RADIUS_ERROR * tab[i].contact_stiffness * tab[i].clearance / abs(fn)
                    lim = min(lim, math.sqrt(math.sqrt(r4)) / tab[i].wall_rate)
            if spin > 0.0:
                lim = min(lim, 2.0 * math.pi * tab[i].clearance / (WHIRL_STEPS * spin * tab[i].radius))
    return 0.0 if near else lim


@njit(cache=True)
def monitor(t_prev, t, u, g, args):
    """Accumulate the exact contact diagnostics of the step [t_prev, t] into
    ``args.diagnostics`` (columns ``DIAG_*`` of :mod:`.layout`), over the part of it after
    ``args.diagnostics_from[0]``.

    Called by the kernels after every accepted step, before :func:`freeze` switches the
    mode at a located crossing, so ``args.contact_mode`` is the mode the step was taken
    in and ``g`` the side after the step's end:

    * **onset**: a disc not pushing during the step whose record says it pushes from t on
      (the kernels end a step on every located onset, so each onset is counted once);
    * **time in contact**: the step's length (after the window start) while pushing;
    * **largest wall force** F_n (the clipped law :func:`~drillwhirl.contact.laws.normal_force`)
      and **largest radius** ρ over the step ends.

    The step ends include every output sample, so these bound the sampled values from
    above and do not depend on the output rate for a step sequence that does not."""
    t_from = args.diagnostics_from[0]
    tab = args.table
    mode = args.contact_mode
    diag = args.diagnostics
    n = tab.size
    o = state_offsets(n)
    # no early return: in Numba a ``return`` before the end of a function that unpacks
    # ``args`` costs ~0.4 us per call (measured); an empty loop before the window does not
    for i in range(n if t > t_from else 0):
        x = u[o.x + i]
        y = u[o.y + i]
        rho = math.sqrt(x * x + y * y)
        if rho > diag[i, DIAG_MAX_RHO]:
            diag[i, DIAG_MAX_RHO] = rho
        if tab[i].contact_on > 0.0:
            if mode[i] > 0.0:
                diag[i, DIAG_CONTACT_TIME] += t - max(t_prev, t_from)
            elif g[i] > 0.0:
                diag[i, DIAG_ONSETS] += 1.0
            gap = rho - tab[i].clearance
            if gap > 0.0:
                rhod = (x * u[o.vx + i] + y * u[o.vy + i]) / rho
                fn = normal_force(gap, rhod, tab[i].contact_stiffness, tab[i].contact_damping)
                if fn > diag[i, DIAG_MAX_FN]:
                    diag[i, DIAG_MAX_FN] = fn


@njit(cache=True)
def guard(t, u, args):
    """Index of the first disc whose radius exceeds its runaway limit, else -1."""
    tab = args.table
    n = tab.size
    o = state_offsets(n)
    for i in range(n):
        x = u[o.x + i]
        y = u[o.y + i]
        if x * x + y * y > tab[i].max_radius * tab[i].max_radius:
            return i
    return -1


def make_problem(chain: DiscChain, frequency_hz: float = 1.0, max_radius_factor: float | None = None):
    """A :class:`~drillwhirl.integrate.solver.Problem` for ``chain`` (drive set later
    with :func:`set_drive`).  ``frequency_hz`` sets the velocity scale of the absolute
    tolerances."""
    from ..integrate.solver import Problem

    args = pack(chain, max_radius_factor, free_step=free_step(chain), free_rate=free_rate(chain))
    # module=__name__: the integrators are specialised for this module's callables and
    # cached on disk (see drillwhirl.integrate.specialise)
    return Problem(rhs=rhs, rhs_stage=rhs_stage, switch=switch, guard=guard, freeze=freeze, monitor=monitor,
                   step_limit=step_limit, chart=chart, chart_step=chart_step, chart_rhs=chart_rhs,
                   chart_wprep=chart_wprep, chart_wsolve=chart_wsolve, args=args, n_switch=2 * chain.n,
                   scale=state_scale(chain, frequency_hz), wprep=wprep, wsolve=wsolve, work=make_work(chain.n),
                   module=__name__)
