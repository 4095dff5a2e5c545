"""Compiled integration kernels (Numba).

The kernels integrate a generic first-order system ``du/dt = f(t, u)`` given by compiled
callables; they know nothing about drillstrings.  The contract of the callables:

``rhs(t, u, args, out)``
    writes f(t, u) into ``out``.
``rhs_stage(t, u, args, out)``
    (optional; the fixed-grid driver) the same f(t, u), as the RK4 step calls it for its
    three stages (one call site, in a loop).  A model gives a copy of ``rhs`` compiled
    inline there (``inline="always"``): the step then holds no call, and the rest of the
    kernels call ``rhs``.  Default: ``rhs``.
``switch(t, u, args, g)``
    writes the *switching functions* g_k(t, u) into ``g``.  The right-hand side must be
    smooth wherever no g_k changes sign; a sign change marks a non-smooth point
    (contact onset, force clipping).  After every step the kernel checks the signs and,
    if one changed, locates the earliest crossing on the cubic Hermite interpolant of
    the step, then iterates the length of a redone step (Illinois, with the method's own
    step) until it ends on the crossing; the model's ``freeze`` then switches its mode
    and the next step starts on the other side, so the method keeps its order across the
    non-smooth point.
``freeze(t, u, g, args)``
    called at the start of the integration and after every located crossing with the
    kernel's record ``g`` of the switching functions (after a crossing it holds the
    post-crossing side): the model may freeze discrete state used by ``rhs`` during the
    following steps (e.g. whether the wall pushes), so that ``rhs`` is smooth inside every
    step.  :func:`no_freeze` does nothing.
``monitor(t_prev, t, u, g, args)``
    called after every accepted step (and every step that ends on a located crossing)
    [t_prev, t], with the state ``u`` at t and the kernel's record ``g`` of the switching
    functions there (after a crossing: the post-crossing side), *before* ``freeze``
    switches the mode: so the model's frozen mode is still the one the step was taken
    in.  The model may accumulate diagnostics from it (e.g. contact onsets, time in
    contact, largest force); it must not change anything ``rhs`` reads.
    :func:`no_monitor` does nothing.
``chart(t, u, f, args, v, fv, direction)``, ``chart_rhs``, ``chart_wprep``, ``chart_wsolve``, ``chart_step(t, u, f, args) -> float``
    (``rk4w`` only) a change of coordinates in which the model's stiff part has a fixed
    direction (frozen with the mode over a step): ``direction`` > 0 maps (u, f) to
    (v, fv), ``direction`` ≤ 0 maps a state v back to u.  ``chart_rhs``, ``chart_wprep``
    and ``chart_wsolve`` are ``rhs``, ``wprep`` and ``wsolve`` of the system in that
    frame.  ``chart_step`` is the largest linearly implicit step [s] the model allows
    from (t, u) (f = f(t, u)) in that frame, 0 where none should be taken (then the ``rk4r`` steps
    are).  :func:`no_chart`, :func:`no_chart_rhs`, :func:`no_chart_step` for models
    without one.
``step_limit(t, u, args) -> float``
    (``rk4r`` and ``rk4w``) the largest step [s] the model allows from (t, u) in its frozen mode
    (stability and accuracy of the current regime: free flight, impacts, sustained
    contact); :func:`no_step_limit` returns 0 (the base step).
``guard(t, u, args)``
    returns -1 when the state is admissible, else the index (>= 0) of the offending
    component group (the caller decodes it, e.g. "disc 1 radius").
``wprep(t, u, f, hg, args, work, dfdt) -> bool`` and ``wsolve(work, r, out, args)``
    (Rosenbrock methods only) prepare and apply the solve ``(I - hg W) out = r`` with W
    the Jacobian ∂f/∂u (any approximation for the W-method ``rosw3``; exact for
    ``rodas5``), and write the explicit time derivative ∂f/∂t into ``dfdt``; ``f`` is
    f(t, u); ``work`` is scratch space owned by the caller.

Output: samples of the state at ``t0 + k*dt_out`` for k = 1..n_out (the kernels land
exactly on those times).  Statistics in ``stats``: [accepted steps, rejected steps,
rhs evaluations, located events, last step size, time reached].

Status codes: 0 ok, 1 non-finite state, 2 guard violated, 3 step budget exhausted,
4 step size underflow.

Layout: this module holds the adaptive driver :func:`run_adaptive`, the step-size
control and the do-nothing callables; :mod:`.fixed` the fixed-grid driver ``run_rk4``
(``rk4``, ``rk4r``, ``rk4w``); :mod:`.steps` the single steps and their dispatcher; :mod:`.events`
the records of the switching functions, their location and the landing (one root
iteration for both).

Caching: the kernels that take callables (every njit function with a parameter named
like a callable above) are not cached here (Numba cannot find a callable of an earlier
process again).  :func:`drillwhirl.integrate.specialise.specialise` writes this same
source with the callables bound as globals of a model module, which is cached on disk;
foreign callables (a user's or a test's) run these generic kernels.
"""
from __future__ import annotations

import numpy as np
from .._jit import njit

from .events import _crossed, _force_sign, _interior, _land, _locate, _record, _start_record
from .steps import DOPRI5, DP5_EMBEDDED_ORDER, DP5_STAGES, ROSENBROCK, _dp5_step, _rb_step

OK, NONFINITE, GUARD, MAXSTEPS, UNDERFLOW = 0, 1, 2, 3, 4
ST_ACCEPTED, ST_REJECTED, ST_RHS, ST_EVENTS, ST_H, ST_T = 0, 1, 2, 3, 4, 5

ADAPTIVE_DOPRI5, ADAPTIVE_ROSENBROCK = DOPRI5, ROSENBROCK   # method codes of run_adaptive

# step-size control of run_adaptive (baked into the kernels as compile-time constants)
SAFETY = 0.9              # safety factor on the optimal step factor err^(-1/(q+1))
FAC_MIN = 0.2             # smallest step factor (also the factor after a non-finite error)
FAC_MAX_LOW = 4.0         # largest step factor for an embedded order q < FAC_MAX_ORDER
FAC_MAX = 5.0             # largest step factor otherwise
FAC_MAX_ORDER = 3         # embedded order from which FAC_MAX applies
ERR_TINY = 1e-12          # an error norm below this takes the largest factor
OUT_RTOL = 1e-12          # a step ending within this fraction of dt_out before an output time lands on it
H_MIN_RTOL = 1e-14        # step size underflow below this times max(1, |t|)
RK4_STAGE_RHS = 3         # new right-hand sides per RK4 step (f(t) is shared); +1 for f(t+h)
REGIME_MAX_RATIO = 16     # rk4r: a step spans at most this many times m_min base steps (16 dt), so
                          # every step is O(dt) and the method converges with RK4's order as dt -> 0


# ----------------------------------------------------------------------------- helpers
@njit(cache=True)
def no_freeze(t, u, g, args):
    """A ``freeze`` that keeps no discrete state."""
    return None


@njit(cache=True)
def no_monitor(t_prev, t, u, g, args):
    """A ``monitor`` that accumulates nothing."""
    return None


@njit(cache=True)
def no_step_limit(t, u, args):
    """A ``step_limit`` that allows only the base step."""
    return 0.0


@njit(cache=True)
def no_chart(t, u, f, args, v, fv, direction):
    """A ``chart`` for models without a contact frame (``rk4w`` then never asks it:
    :func:`no_chart_step` returns 0)."""
    return None


@njit(cache=True)
def no_chart_rhs(t, v, args, dv):
    """A ``chart_rhs`` for models without a contact frame (never called)."""
    return None


@njit(cache=True)
def no_chart_step(t, u, f, args):
    """A ``chart_step`` that never allows a W step."""
    return 0.0


@njit(cache=True)
def no_wprep(t, u, f, hg, args, work, dfdt):
    """A ``wprep`` for problems without a Jacobian (explicit methods only)."""
    return False


@njit(cache=True)
def no_wsolve(work, r, out, args):
    """A ``wsolve`` for problems without a Jacobian (explicit methods only)."""
    return None


@njit(cache=True)
def _all_finite(u):
    for i in range(u.size):
        if not np.isfinite(u[i]):
            return False
    return True


@njit(cache=True)
def _err_norm(e, u0, u1, rtol, atol):
    s = 0.0
    n = e.size
    for i in range(n):
        sc = atol[i] + rtol * max(abs(u0[i]), abs(u1[i]))
        r = e[i] / sc
        s += r * r
    return np.sqrt(s / n)


@njit
def _begin(rhs, switch, freeze, args, t0, u, g0, f0):
    """Start of an integration: record the switching functions, freeze the model's mode
    from them and evaluate f(t0, u)."""
    switch(t0, u, args, g0)
    _start_record(g0)
    freeze(t0, u, g0, args)
    rhs(t0, u, args, f0)


@njit
def _admissible(guard, t, u, args):
    """OK, NONFINITE (a non-finite component) or GUARD (the model's guard tripped)."""
    if not _all_finite(u):
        return NONFINITE
    if guard(t, u, args) >= 0:
        return GUARD
    return OK


# ----------------------------------------------------------------------------- adaptive
@njit
def run_adaptive(method, rhs, wprep, wsolve, switch, guard, freeze, monitor, args, work, tab, n_switch, t0, u, dt_out,
                 n_out, rtol, atol, h0, hmax, max_steps, out_t, out_u, stats):
    """Adaptive integration with step-size control, located events and exact landing on
    the output times ``t0 + k*dt_out``.

    ``method``: :data:`ADAPTIVE_DOPRI5` (Dormand-Prince 5(4), FSAL) or
    :data:`ADAPTIVE_ROSENBROCK` (the linearly implicit Rosenbrock(-W) tableau ``tab``:
    ``rosw3`` = ROS34PW2, order 3(2), W-method, L-stable; ``rodas5`` = Rodas5P, order
    5(4), both solutions stiffly accurate, needs the exact Jacobian).  The error norm is
    the RMS of e_i / (atol_i + rtol·max(|u_i|, |u_new,i|)); a step is accepted when it is
    ≤ 1, and the next step is h·min(fac_max, max(FAC_MIN, SAFETY·err^(−1/(q+1)))) with q
    the order of the embedded solution and fac_max = FAC_MAX_LOW for q < FAC_MAX_ORDER,
    else FAC_MAX.
    """
    n = u.size
    if method == ADAPTIVE_DOPRI5:
        ns, q = DP5_STAGES, DP5_EMBEDDED_ORDER
    else:
        ns, q = tab.m.size, tab.embedded_order
    facmax = FAC_MAX_LOW if q < FAC_MAX_ORDER else FAC_MAX
    expo = -1.0 / (q + 1.0)
    f0 = np.empty(n)
    f1 = np.empty(n)
    B = np.empty((max(ns, DP5_STAGES) + 4, n))
    # the stage views, made once, and the two methods' steps called here rather than through
    # the dispatcher steps._step (whose call costs the reference counts of every argument
    # Numba cannot prune; measured, two discs, 300 s: dopri5 1.77 -> 0.82 us per step,
    # rodas5 4.28 -> 3.49, rosw3 3.02 -> 2.21)
    d0, d1, d2, d3, d4, d5, d6 = B[0], B[1], B[2], B[3], B[4], B[5], B[6]
    Us, wtmp, wfs, wr, wdfdt = B[:ns], B[ns], B[ns + 1], B[ns + 2], B[ns + 3]
    un = np.empty(n)
    err = np.empty(n)
    ui = np.empty(n)
    g0 = np.empty(n_switch)
    g1 = np.empty(n_switch)
    gi = np.empty(n_switch)
    _begin(rhs, switch, freeze, args, t0, u, g0, f0)
    nrhs = 1
    t = t0
    h = min(h0, hmax)
    k = 0
    nsteps = 0
    while k < n_out:
        if nsteps >= max_steps:
            stats[ST_RHS] += nrhs
            stats[ST_T] = t
            return MAXSTEPS, k
        t_next = t0 + (k + 1) * dt_out
        hh = h
        landing = False
        if t + hh >= t_next - OUT_RTOL * dt_out:
            hh = t_next - t
            landing = True
        if method == ADAPTIVE_DOPRI5:
            _dp5_step(rhs, args, t, u, f0, hh, d0, d1, d2, d3, d4, d5, d6, un, err)
            for i in range(n):
                f1[i] = d5[i]           # FSAL: the last stage (k7) is f(t+h, un)
            ok = True
        else:
            ok = _rb_step(rhs, wprep, wsolve, args, work, tab, t, u, f0, hh, Us, wtmp, wfs, wr, wdfdt, un, err)
            if ok:
                rhs(t + hh, un, args, f1)
        nrhs += ns - 1
        nsteps += 1
        en = _err_norm(err, u, un, rtol, atol) if ok else np.inf
        if not (en <= 1.0):
            stats[ST_REJECTED] += 1
            if not np.isfinite(en):
                h = hh * FAC_MIN
            else:
                h = hh * max(FAC_MIN, SAFETY * en ** expo)
            if h < H_MIN_RTOL * max(1.0, abs(t)):
                stats[ST_RHS] += nrhs
                stats[ST_T] = t
                return UNDERFLOW, k
            continue
        switch(t + hh, un, args, g1)
        th, kk = -1.0, -1
        if _crossed(g0, g1):
            th, kk = _locate(rhs, wprep, wsolve, switch, args, work, tab, t, hh, u, f0, un, f1, g0, g1, B, err, ui, gi)
        event = False
        if kk >= 0 and _interior(th):
            # land on the crossing with the method's own step (it replaces this step)
            landing = False
            hl, m = _land(method, rhs, wprep, wsolve, switch, args, work, tab, t, hh, th, kk, u, f0, g0, B, un, f1,
                          err, g1)
            if m < 0:
                # a redone step failed (singular W-operator): reject the step, retry shorter
                nrhs += (ns - 1) * (-m)
                stats[ST_REJECTED] += 1
                h = hh * FAC_MIN
                if h < H_MIN_RTOL * max(1.0, abs(t)):
                    stats[ST_RHS] += nrhs
                    stats[ST_T] = t
                    return UNDERFLOW, k
                continue
            hh = hl
            nrhs += (ns - 1) * m
            stats[ST_EVENTS] += 1
            event = True
        elif kk >= 0:
            _force_sign(g0, g1, kk, g0[kk])
            event = True
        else:
            _record(g0, g1)
        fac = facmax if en < ERR_TINY else min(facmax, max(FAC_MIN, SAFETY * en ** expo))
        hnew = min(hh * fac, hmax)
        h = max(h, hnew) if landing else hnew
        h = min(h, hmax)
        t_prev = t
        t = t_next if landing else t + hh
        for i in range(n):
            u[i] = un[i]
            f0[i] = f1[i]
        monitor(t_prev, t, u, g0, args)
        if event:
            freeze(t, u, g0, args)
            rhs(t, u, args, f0)
            nrhs += 1
        stats[ST_ACCEPTED] += 1
        bad = _admissible(guard, t, u, args)
        if bad != OK:
            stats[ST_RHS] += nrhs
            stats[ST_T] = t
            return bad, k
        if landing:
            out_t[k] = t
            for i in range(n):
                out_u[k, i] = u[i]
            k += 1
    stats[ST_RHS] += nrhs
    stats[ST_H] = h
    stats[ST_T] = t
    return OK, n_out
