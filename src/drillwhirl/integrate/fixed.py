"""The fixed-grid driver (Numba): ``rk4``, ``rk4r`` and ``rk4w``.

:func:`run_rk4` takes steps on a grid of base steps and lands on every output time;
the callables' contract is in :mod:`.kernels`.  ``rk4`` takes one base step per step,
``rk4r`` multiples of it that the model's ``step_limit`` allows, and ``rk4w`` in addition
linearly implicit Rosenbrock-W steps in the model's ``chart`` (``chart_rhs``, ``chart_wprep``,
``chart_wsolve``) where its ``chart_step``
allows them.
"""
from __future__ import annotations

import numpy as np
from .._jit import njit

from .events import MAX_SPLITS, _crossed, _force_sign, _interior, _land, _locate, _record
from .kernels import (OK, RK4_STAGE_RHS, REGIME_MAX_RATIO, ST_ACCEPTED, ST_EVENTS, ST_H, ST_REJECTED, ST_RHS, ST_T,
                      _admissible, _all_finite, _begin)
from .steps import RK4, _rb_step, _rk4_step


@njit(cache=True)
def _sign_changed(g0, g1):
    """Whether a switching function has a different sign at the two ends of a step (an
    exact zero at the end counts as a change: the step is redone and lands on it)."""
    for j in range(g0.size):
        if g1[j] == 0.0 or (g0[j] > 0.0) != (g1[j] > 0.0):
            return True
    return False


@njit
def run_rk4(rhs, rhs_stage, wprep, wsolve, switch, guard, freeze, monitor, step_limit, chart, chart_step, chart_rhs,
            chart_wprep, chart_wsolve, args, work, tab, n_switch, t0, u, h, stride, n_out, m_min, w_steps, out_t, out_u,
            stats):
    """Classical RK4 (order 4) on a grid of base steps ``h``, with located switching events.

    Covers ``n_out*stride`` base steps from ``t0``; stores the state every ``stride``
    base steps.  With ``m_min`` = 1 every step is one base step (``rk4``).  With
    ``m_min`` > 1 (``rk4r``, regime-aware steps) each step spans m base steps,
    the output interval cut into the fewest steps whose mean is ≤ max(m_min·h,
    step_limit(t, u)) and ≤ REGIME_MAX_RATIO·m_min·h, equal to within a grid step (the
    limit asked at the start of every output interval; after a located event, m_min grid
    steps up to the output time), so the step
    follows the regime the model reports (long in free flight and sustained contact,
    m_min base steps around impacts) and every step still ends on the base grid.  ``u`` holds
    the initial state on entry and the final state on exit.  A step with a crossing inside
    is split there (at most MAX_SPLITS times).  The RK4 step's three stages evaluate
    ``rhs_stage`` (the model's inline copy of ``rhs``, see the kernel contract); everything
    else calls ``rhs``.

    With ``w_steps`` (``rk4w``) the model's ``chart_step`` is asked too, at the start of
    every output interval: where it allows a longer step than ``step_limit``, the
    interval is cut the same way by that limit (≤ REGIME_MAX_RATIO·m_min·h too, so the
    method converges as h → 0) and each step is the Rosenbrock-W step of
    ``tab`` (ROS34PW2, order 3, L-stable) taken in the model's ``chart``, from the x, y
    state and back.  A W step whose switching functions change
    sign between its ends (an onset, a release), or that fails, is discarded, and the
    rest of the output interval is taken by RK4 at m_min grid steps, which locates the
    crossing as ``rk4`` does.  Without ``w_steps`` ``wprep``, ``wsolve``, ``chart``,
    ``chart_step``, ``work`` and ``tab`` are unused.
    """
    n = u.size
    f0 = np.empty(n)
    f1 = np.empty(n)
    ns = tab.m.size
    B = np.empty((ns + 4, n))     # RK4: stages k2, k3, k4 and the stage argument; W: its stages
    k2, k3, k4, ks = B[0], B[1], B[2], B[3]     # (views made once: a view per step costs reference counts)
    Us, wtmp, wfs, wr, wdfdt = B[:ns], B[ns], B[ns + 1], B[ns + 2], B[ns + 3]
    vq = np.empty(n)              # W steps: the state and its rate in the chart
    fq = np.empty(n)
    err = np.empty(n)             # (no error estimate: untouched)
    un = np.empty(n)
    ui = np.empty(n)
    g0 = np.empty(n_switch)
    g1 = np.empty(n_switch)
    gi = np.empty(n_switch)
    _begin(rhs, switch, freeze, args, t0, u, g0, f0)
    nrhs = 1
    t = t0
    nsub = stride          # rk4r: steps in this output interval (equal to within a grid step)
    j = 0                  # rk4r: steps taken of them
    wmode = False          # rk4w: this interval's steps are W steps in the chart
    for k in range(n_out):
        s = 0
        if m_min > 1:
            # the model's limit, asked once per output interval (and reset after every event):
            # the fewest steps of at most that many grid steps, as equal as the grid allows
            mlim = float(min(REGIME_MAX_RATIO * m_min, stride))
            lw = chart_step(t, u, f0, args) if w_steps else 0.0
            wmode = lw >= mlim * h          # W steps of the cap (16 dt: convergence as dt -> 0): nothing is longer
            if wmode:
                lim = lw
            else:
                lim = step_limit(t, u, args)
                if lw > lim and lw > m_min * h:
                    lim = lw
                    wmode = True
            if lim < mlim * h:
                mlim = max(float(m_min), lim / h)
            nsub = int(np.ceil(stride / mlim))      # mean step ≤ the limit, each within a grid step of it
            j = 0
        while s < stride:
            m = 1
            if m_min > 1:
                if nsub > 0:
                    m = (stride * (j + 1)) // nsub - s
                    j += 1
                else:
                    m = min(m_min, stride - s)      # after an event: rk4's step to the output time
            tg = t0 + (k * stride + s + m) * h
            if wmode and nsub > 0:
                hh = tg - t
                # the W step in the model's chart: (u, f0) -> (v, f_v), the W step of v, back to the x, y
                # state un.  Written out here: in a function of its own (or one inlined by Numba), its
                # call of the W step kept the reference counts of all its arguments, ~0.5 us per step
                chart(t, u, f0, args, vq, fq, 1)
                ok = _rb_step(chart_rhs, chart_wprep, chart_wsolve, args, work, tab, t, vq, fq, hh, Us, wtmp, wfs, wr,
                              wdfdt, un, err)
                for i in range(n):
                    vq[i] = un[i]
                chart(tg, vq, fq, args, un, fq, -1)
                ok = ok and _all_finite(un)
                if ok:
                    rhs(tg, un, args, f1)
                    switch(tg, un, args, g1)
                nrhs += ns                  # the W stages after the first, and f(t + h)
                if not ok or _sign_changed(g0, g1):
                    # an onset or a release inside (or a failed step): RK4 at the base step locates it
                    stats[ST_REJECTED] += 1
                    wmode = False
                    nsub = 0
                    continue
                _record(g0, g1)
                monitor(t, tg, un, g0, args)
                t = tg
                for i in range(n):
                    u[i] = un[i]
                    f0[i] = f1[i]
                stats[ST_ACCEPTED] += 1
                s += m
                continue
            nsplit = 0
            while True:
                hh = tg - t
                _rk4_step(rhs_stage, args, t, u, f0, hh, k2, k3, k4, ks, un)
                rhs(t + hh, un, args, f1)
                switch(t + hh, un, args, g1)
                nrhs += RK4_STAGE_RHS + 1
                th, kk = -1.0, -1
                if _crossed(g0, g1):        # (the test first: a call of _locate costs reference counts)
                    th, kk = _locate(rhs, wprep, wsolve, switch, args, work, tab, t, hh, u, f0, un, f1, g0, g1, B, err,
                                     ui, gi)
                if kk >= 0 and _interior(th) and nsplit < MAX_SPLITS:
                    # land on the crossing with the RK4 step itself, then start the rest of the step
                    hs, mm = _land(RK4, rhs, wprep, wsolve, switch, args, work, tab, t, hh, th, kk, u, f0, g0, B, un,
                                   f1, err, g1)
                    nrhs += RK4_STAGE_RHS * mm
                    monitor(t, t + hs, un, g0, args)
                    t = t + hs
                    for i in range(n):
                        u[i] = un[i]
                    freeze(t, u, g0, args)
                    rhs(t, u, args, f0)
                    nrhs += 1
                    nsplit += 1
                    stats[ST_EVENTS] += 1
                    nsub = 0                    # rk4r: the smallest steps up to the next output time
                    continue
                if kk >= 0:
                    _force_sign(g0, g1, kk, g0[kk])
                    monitor(t, tg, un, g0, args)
                    freeze(tg, un, g0, args)
                    rhs(tg, un, args, f1)
                    nrhs += 1
                    nsub = 0
                else:
                    _record(g0, g1)
                    monitor(t, tg, un, g0, args)
                t = tg
                for i in range(n):
                    u[i] = un[i]
                    f0[i] = f1[i]
                break
            stats[ST_ACCEPTED] += 1
            s += m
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
