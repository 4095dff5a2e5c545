"""Compiled integration kernels (Numba).

The kernels integrate a generic first-order system ``du/dt = f(t, u)`` given by compiled
callables; they know nothing about drillstrings.  The contract of the callables:

``rhs(t, u, args, out)``
    writes f(t, u) into ``out``.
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

Caching: the kernels that take callables are not cached here (Numba cannot find a
callable of an earlier process again).  :func:`drillwhirl.integrate.specialise.specialise`
writes this same source with the callables bound as globals of a model module, which is
cached on disk; foreign callables (a user's or a test's) run these generic kernels.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .tableaus import DP5_A, DP5_C, DP5_E

OK, NONFINITE, GUARD, MAXSTEPS, UNDERFLOW = 0, 1, 2, 3, 4
ST_ACCEPTED, ST_REJECTED, ST_RHS, ST_EVENTS, ST_H, ST_T = 0, 1, 2, 3, 4, 5

# constants baked into the kernels
_A21 = DP5_A[1, 0]
_A31, _A32 = DP5_A[2, 0], DP5_A[2, 1]
_A41, _A42, _A43 = DP5_A[3, 0], DP5_A[3, 1], DP5_A[3, 2]
_A51, _A52, _A53, _A54 = DP5_A[4, 0], DP5_A[4, 1], DP5_A[4, 2], DP5_A[4, 3]
_A61, _A62, _A63, _A64, _A65 = DP5_A[5, 0], DP5_A[5, 1], DP5_A[5, 2], DP5_A[5, 3], DP5_A[5, 4]
_A71, _A73, _A74, _A75, _A76 = DP5_A[6, 0], DP5_A[6, 2], DP5_A[6, 3], DP5_A[6, 4], DP5_A[6, 5]
_C2, _C3, _C4, _C5 = DP5_C[1], DP5_C[2], DP5_C[3], DP5_C[4]
_E1, _E3, _E4, _E5, _E6, _E7 = DP5_E[0], DP5_E[2], DP5_E[3], DP5_E[4], DP5_E[5], DP5_E[6]

_THETA_EPS = 1e-9      # crossings closer than this (fraction of the step) to an end are not split
_MAX_SPLITS = 16       # located events per fixed step at most


# ----------------------------------------------------------------------------- helpers
@njit(cache=True)
def _hermite(u0, f0, u1, f1, h, th, out):
    """Cubic Hermite interpolant of the step at fraction ``th`` (4th-order accurate)."""
    th2 = th * th
    th3 = th2 * th
    h00 = 2.0 * th3 - 3.0 * th2 + 1.0
    h10 = th3 - 2.0 * th2 + th
    h01 = -2.0 * th3 + 3.0 * th2
    h11 = th3 - th2
    for i in range(u0.size):
        out[i] = h00 * u0[i] + h10 * h * f0[i] + h01 * u1[i] + h11 * h * f1[i]


@njit
def _locate(switch, args, t, h, u0, f0, u1, f1, g0, g1, ui, gi):
    """Earliest sign change of any switching function inside the step.

    Returns (theta, k): the crossing as a fraction of the step and the index of the
    switching function, or (-1.0, -1) when no function changes sign.  Illinois
    (modified regula falsi) on the Hermite interpolant, to |Δθ| < 1e-12.
    """
    best = 2.0
    kbest = -1
    for k in range(g0.size):
        if g0[k] * g1[k] < 0.0:
            a, b = 0.0, 1.0
            fa, fb = g0[k], g1[k]
            side = 0
            c = 0.5
            for _ in range(80):
                c = (a * fb - b * fa) / (fb - fa)
                _hermite(u0, f0, u1, f1, h, c, ui)
                switch(t + c * h, ui, args, gi)
                fc = gi[k]
                if fc * fb > 0.0:
                    b, fb = c, fc
                    if side == -1:
                        fa *= 0.5
                    side = -1
                elif fc * fa > 0.0:
                    a, fa = c, fc
                    if side == 1:
                        fb *= 0.5
                    side = 1
                else:
                    break
                if b - a < 1e-12:
                    break
            if c < best:
                best = c
                kbest = k
    if kbest < 0:
        return -1.0, -1
    return best, kbest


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


@njit(cache=True)
def _record(g0, g1):
    """Record the switching functions of an accepted step without a crossing.  An exact
    zero keeps the previous side (a sign is never lost: a zero in the record would hide
    every later crossing of that function)."""
    for j in range(g0.size):
        if g1[j] != 0.0:
            g0[j] = g1[j]


@njit(cache=True)
def _force_sign(g0, g1, k, gprev_k):
    """After landing on crossing k, record the post-crossing side for function k (and for
    any other function that is exactly zero there: it crossed at the same instant)."""
    for j in range(g0.size):
        if j == k or g1[j] == 0.0:
            mag = max(abs(g1[j]), 1e-300)
            old = gprev_k if j == k else g0[j]
            g0[j] = -mag if old > 0.0 else mag
        else:
            g0[j] = g1[j]


@njit(cache=True)
def _start_record(g0):
    """A switching function exactly zero at the start counts as negative (inactive)."""
    for j in range(g0.size):
        if g0[j] == 0.0:
            g0[j] = -1e-300


@njit(cache=True)
def no_freeze(t, u, g, args):
    """A ``freeze`` that keeps no discrete state."""
    return None


@njit(cache=True)
def _illinois_next(a, fa, b, fb, c, fc, side):
    """One Illinois update of the bracket [a, b] with the new point (c, fc)."""
    if fc * fb > 0.0:
        b, fb = c, fc
        if side == -1:
            fa *= 0.5
        side = -1
    else:
        a, fa = c, fc
        if side == 1:
            fb *= 0.5
        side = 1
    return a, fa, b, fb, side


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


# ----------------------------------------------------------------------------- RK4
@njit(fastmath={"contract"})
def _rk4_step(rhs, args, t, u, f0, h, k2, k3, k4, tmp, out):
    n = u.size
    for i in range(n):
        tmp[i] = u[i] + 0.5 * h * f0[i]
    rhs(t + 0.5 * h, tmp, args, k2)
    for i in range(n):
        tmp[i] = u[i] + 0.5 * h * k2[i]
    rhs(t + 0.5 * h, tmp, args, k3)
    for i in range(n):
        tmp[i] = u[i] + h * k3[i]
    rhs(t + h, tmp, args, k4)
    for i in range(n):
        out[i] = u[i] + h / 6.0 * (f0[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit
def run_rk4(rhs, switch, guard, freeze, args, n_switch, t0, u, h, stride, n_out, out_t, out_u, stats):
    """Classical fixed-step RK4 (order 4) with located switching events.

    Takes ``n_out*stride`` steps of size ``h`` from ``t0``; stores every ``stride``-th
    state.  ``u`` holds the initial state on entry and the final state on exit.
    """
    n = u.size
    f0 = np.empty(n)
    f1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    un = np.empty(n)
    ui = np.empty(n)
    g0 = np.empty(n_switch)
    g1 = np.empty(n_switch)
    gi = np.empty(n_switch)
    _begin(rhs, switch, freeze, args, t0, u, g0, f0)
    nrhs = 1
    t = t0
    for k in range(n_out):
        for s in range(stride):
            tg = t0 + (k * stride + s + 1) * h
            nsplit = 0
            while True:
                hh = tg - t
                _rk4_step(rhs, args, t, u, f0, hh, k2, k3, k4, tmp, un)
                rhs(t + hh, un, args, f1)
                switch(t + hh, un, args, g1)
                nrhs += 4
                changed = False
                for j in range(n_switch):
                    if g0[j] * g1[j] < 0.0:
                        changed = True
                if changed:
                    th, kk = _locate(switch, args, t, hh, u, f0, un, f1, g0, g1, ui, gi)
                else:
                    th, kk = -1.0, -1
                if kk >= 0 and th > _THETA_EPS and th < 1.0 - _THETA_EPS and nsplit < _MAX_SPLITS:
                    # land on the crossing: iterate the sub-step length with the RK4 step itself
                    a, fa, b, fb, side = 0.0, g0[kk], hh, g1[kk], 0
                    hs = th * hh
                    for _ in range(16):
                        _rk4_step(rhs, args, t, u, f0, hs, k2, k3, k4, tmp, un)
                        switch(t + hs, un, args, g1)
                        nrhs += 3
                        fc = g1[kk]
                        if fc == 0.0:
                            break
                        a, fa, b, fb, side = _illinois_next(a, fa, b, fb, hs, fc, side)
                        if b - a <= 1e-13 * hh:
                            break
                        hs = (a * fb - b * fa) / (fb - fa)
                    gprev = g0[kk]
                    _force_sign(g0, g1, kk, gprev)
                    t = t + hs
                    for i in range(n):
                        u[i] = un[i]
                    freeze(t, u, g0, args)
                    rhs(t, u, args, f0)
                    nrhs += 1
                    nsplit += 1
                    stats[ST_EVENTS] += 1
                    continue
                if kk >= 0:
                    _force_sign(g0, g1, kk, g0[kk])
                    freeze(tg, un, g0, args)
                    rhs(tg, un, args, f1)
                    nrhs += 1
                else:
                    _record(g0, g1)
                t = tg
                for i in range(n):
                    u[i] = un[i]
                    f0[i] = f1[i]
                break
            stats[ST_ACCEPTED] += 1
        bad = _admissible(guard, t, u, args)
        if bad != OK:
            stats[ST_RHS] += nrhs
            stats[ST_T] = t
            return bad, k
        out_t[k] = t
        for i in range(n):
            out_u[k, i] = u[i]
    stats[ST_RHS] += nrhs
    stats[ST_H] = h
    stats[ST_T] = t
    return OK, n_out


# ----------------------------------------------------------------------------- DOPRI5
@njit
def _dp5_step(rhs, args, t, u, f0, h, k2, k3, k4, k5, k6, k7, tmp, out, err):
    n = u.size
    for i in range(n):
        tmp[i] = u[i] + h * _A21 * f0[i]
    rhs(t + _C2 * h, tmp, args, k2)
    for i in range(n):
        tmp[i] = u[i] + h * (_A31 * f0[i] + _A32 * k2[i])
    rhs(t + _C3 * h, tmp, args, k3)
    for i in range(n):
        tmp[i] = u[i] + h * (_A41 * f0[i] + _A42 * k2[i] + _A43 * k3[i])
    rhs(t + _C4 * h, tmp, args, k4)
    for i in range(n):
        tmp[i] = u[i] + h * (_A51 * f0[i] + _A52 * k2[i] + _A53 * k3[i] + _A54 * k4[i])
    rhs(t + _C5 * h, tmp, args, k5)
    for i in range(n):
        tmp[i] = u[i] + h * (_A61 * f0[i] + _A62 * k2[i] + _A63 * k3[i] + _A64 * k4[i] + _A65 * k5[i])
    rhs(t + h, tmp, args, k6)
    for i in range(n):
        out[i] = u[i] + h * (_A71 * f0[i] + _A73 * k3[i] + _A74 * k4[i] + _A75 * k5[i] + _A76 * k6[i])
    rhs(t + h, out, args, k7)
    for i in range(n):
        err[i] = h * (_E1 * f0[i] + _E3 * k3[i] + _E4 * k4[i] + _E5 * k5[i] + _E6 * k6[i] + _E7 * k7[i])


# ----------------------------------------------------------------------------- Rosenbrock
@njit
def _rb_step(rhs, wprep, wsolve, args, work, tab, t, u, f0, h, Us, tmp, fs, r, dfdt, out, err):
    """One Rosenbrock(-W) step in transformed form (see :mod:`.tableaus`):
    (I − hγW) U_i = hγ [f(t + c_i h, u + Σ a_ij U_j) + Σ C_ij U_j / h + h d_i ∂f/∂t].
    Returns False if the W-operator could not be prepared (singular)."""
    A = tab.a
    C = tab.c
    M = tab.m
    E = tab.e
    CS = tab.stage_c
    D = tab.d
    gam = tab.gamma
    n = u.size
    ns = M.size
    hg = h * gam
    if not wprep(t, u, f0, hg, args, work, dfdt):
        return False
    for i in range(ns):
        if i == 0:
            for k in range(n):
                r[k] = f0[k] + h * D[0] * dfdt[k]
        else:
            for k in range(n):
                tmp[k] = u[k]
            for j in range(i):
                a = A[i, j]
                if a != 0.0:
                    for k in range(n):
                        tmp[k] += a * Us[j, k]
            rhs(t + CS[i] * h, tmp, args, fs)
            for k in range(n):
                r[k] = fs[k] + h * D[i] * dfdt[k]
            for j in range(i):
                c = C[i, j] / h
                if c != 0.0:
                    for k in range(n):
                        r[k] += c * Us[j, k]
        for k in range(n):
            r[k] *= hg
        wsolve(work, r, Us[i], args)
    for k in range(n):
        o = u[k]
        e = 0.0
        for i in range(ns):
            o += M[i] * Us[i, k]
            e += E[i] * Us[i, k]
        out[k] = o
        err[k] = e
    return True


# ----------------------------------------------------------------------------- adaptive driver
ADAPTIVE_DOPRI5, ADAPTIVE_ROSENBROCK = 0, 1


@njit(cache=True)
def no_wprep(t, u, f, hg, args, work, dfdt):
    """A ``wprep`` for problems without a Jacobian (explicit methods only)."""
    return False


@njit(cache=True)
def no_wsolve(work, r, out, args):
    """A ``wsolve`` for problems without a Jacobian (explicit methods only)."""
    return None


@njit
def _adaptive_step(method, rhs, wprep, wsolve, args, work, tab, t, u, f0, h, B, out, err, f1):
    """One step of the adaptive ``method`` (DOPRI5, or Rosenbrock with ``tab``) from
    (t, u): the new state ``out``, the error estimate ``err`` and f1 = f(t+h, out).
    Returns False if the step could not be taken (singular W-operator)."""
    n = u.size
    if method == ADAPTIVE_DOPRI5:
        _dp5_step(rhs, args, t, u, f0, h, B[0], B[1], B[2], B[3], B[4], B[5], B[6], out, err)
        for i in range(n):
            f1[i] = B[5, i]           # FSAL: the last stage is f(t+h, out)
        return True
    ns = tab.m.size
    if not _rb_step(rhs, wprep, wsolve, args, work, tab, t, u, f0, h, B[:ns], B[ns], B[ns + 1], B[ns + 2],
                    B[ns + 3], out, err):
        return False
    rhs(t + h, out, args, f1)
    return True


@njit
def run_adaptive(method, rhs, wprep, wsolve, switch, guard, freeze, args, work, tab, n_switch, t0, u, dt_out, n_out,
                 rtol, atol, h0, hmax, max_steps, out_t, out_u, stats):
    """Adaptive integration with step-size control, located events and exact landing on
    the output times ``t0 + k*dt_out``.

    ``method``: :data:`ADAPTIVE_DOPRI5` (Dormand-Prince 5(4), FSAL) or
    :data:`ADAPTIVE_ROSENBROCK` (the linearly implicit Rosenbrock(-W) tableau ``tab``:
    ``rosw3`` = ROS34PW2, order 3(2), W-method, L-stable; ``rodas5`` = Rodas5P, order
    5(4), both solutions stiffly accurate, needs the exact Jacobian).  The error norm is
    the RMS of e_i / (atol_i + rtol·max(|u_i|, |u_new,i|)); a step is accepted when it is
    ≤ 1, and the next step is h·min(fac_max, max(0.2, 0.9·err^(−1/(q+1)))) with q the
    order of the embedded solution.
    """
    n = u.size
    if method == ADAPTIVE_DOPRI5:
        ns, q, facmax = 7, 4, 5.0
    else:
        ns, q, facmax = tab.m.size, tab.embedded_order, 4.0 if tab.embedded_order < 3 else 5.0
    expo = -1.0 / (q + 1.0)
    f0 = np.empty(n)
    f1 = np.empty(n)
    B = np.empty((ns + 4, n))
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
        if t + hh >= t_next - 1e-12 * dt_out:
            hh = t_next - t
            landing = True
        ok = _adaptive_step(method, rhs, wprep, wsolve, args, work, tab, t, u, f0, hh, B, un, err, f1)
        nrhs += ns - 1
        nsteps += 1
        en = _err_norm(err, u, un, rtol, atol) if ok else np.inf
        if not (en <= 1.0):
            stats[ST_REJECTED] += 1
            if not np.isfinite(en):
                h = hh * 0.2
            else:
                h = hh * max(0.2, 0.9 * en ** expo)
            if h < 1e-14 * max(1.0, abs(t)):
                stats[ST_RHS] += nrhs
                stats[ST_T] = t
                return UNDERFLOW, k
            continue
        switch(t + hh, un, args, g1)
        th, kk = _locate(switch, args, t, hh, u, f0, un, f1, g0, g1, ui, gi)
        event = False
        if kk >= 0 and th > _THETA_EPS and th < 1.0 - _THETA_EPS:
            # land on the crossing: iterate the step length with the method's own step
            landing = False
            a, fa, b, fb, side = 0.0, g0[kk], hh, g1[kk], 0
            hs = th * hh
            for _ in range(16):
                _adaptive_step(method, rhs, wprep, wsolve, args, work, tab, t, u, f0, hs, B, un, err, f1)
                switch(t + hs, un, args, g1)
                nrhs += ns - 1
                fc = g1[kk]
                if fc == 0.0:
                    break
                a, fa, b, fb, side = _illinois_next(a, fa, b, fb, hs, fc, side)
                if b - a <= 1e-13 * hh:
                    break
                hs = (a * fb - b * fa) / (fb - fa)
            hh = hs
            _force_sign(g0, g1, kk, g0[kk])
            stats[ST_EVENTS] += 1
            event = True
        elif kk >= 0:
            _force_sign(g0, g1, kk, g0[kk])
            event = True
        else:
            _record(g0, g1)
        fac = facmax if en < 1e-12 else min(facmax, max(0.2, 0.9 * en ** expo))
        hnew = min(hh * fac, hmax)
        h = max(h, hnew) if landing else hnew
        h = min(h, hmax)
        t = t_next if landing else t + hh
        for i in range(n):
            u[i] = un[i]
            f0[i] = f1[i]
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
