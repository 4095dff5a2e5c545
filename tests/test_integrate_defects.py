"""Defects of the event landing (issue 15), each with a problem that exposes it.

* When the landing iteration runs all its iterations, ``t`` must advance by the length of
  the step that produced the state (it advanced by the next secant estimate).
* A redone step that fails (singular W-operator) inside the landing must not be used:
  the step is rejected and retried (it was ignored, and the stale state steered the root
  iteration to a wrong crossing).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from drillwhirl.integrate.solver import Problem, SolverOptions, solve
from drillwhirl.integrate.tableaus import TABLEAUS


# ----------------------------------------------------------------------------- t advanced by the produced step
@njit
def _wave_rhs(t, u, args, du):
    du[0] = math.cos(20.0 * t)      # RK4 at h = 1 is far from exact: the interpolant's root is a poor first guess
    du[1] = 1.0                     # u[1] = t exactly: the clock of the state


@njit
def _rough_switch(t, u, args, g):
    # a switching function with thousands of roots in the step: the landing iteration,
    # started from one located root, wanders between the others and runs out of
    # iterations before its bracket is 1e-13 h
    g[0] = math.sin(1.0e5 * u[0] + 2.5)   # + at the start, - at the end of the step


@njit
def _log_freeze(t, u, g, args):
    log = args[0]
    n = int(log[0, 0]) + 1
    if n < log.shape[0]:
        log[n, 0], log[n, 1] = t, u[1]
        log[0, 0] = n


@njit
def _no_guard(t, u, args):
    return -1


def test_landing_advances_t_by_the_step_that_produced_the_state():
    log = np.zeros((40, 2))
    prob = Problem(rhs=_wave_rhs, switch=_rough_switch, guard=_no_guard, freeze=_log_freeze, args=(log,),
                   n_switch=1, scale=np.ones(2))
    tr = solve(prob, 0.0, np.zeros(2), 1.0, 1.0, SolverOptions("rk4", dt=1.0))
    assert tr.status == 0 and tr.stats["located_events"] >= 1
    n = int(log[0, 0])
    t_ev, u_ev = log[2:n + 1, 0], log[2:n + 1, 1]    # row 1: the start; then the landed crossings
    assert n >= 2
    # t is the end of the step that gave u (its clock u[1] = t to rounding; the defect left
    # them 3e-6 s apart)
    np.testing.assert_allclose(u_ev, t_ev, rtol=0, atol=1e-15)
    assert tr.t[-1] == 1.0


# ----------------------------------------------------------------------------- failed redone step
G = 9.81
K = 1.0e4
X0 = 1.0
T1 = math.sqrt(2 * X0 / G)        # the exact onset of a ball dropped from X0


@njit
def _ball_rhs(t, u, args, du):
    mode = args[0]
    du[0] = u[1]
    du[1] = -G - (K * u[0] if mode[0] > 0.0 else 0.0)


@njit
def _ball_switch(t, u, args, g):
    g[0] = -u[0]


@njit
def _ball_freeze(t, u, g, args):
    mode, log, ctl = args
    mode[0] = 1.0 if g[0] > 0.0 else 0.0
    n = int(log[0, 0]) + 1
    if n < log.shape[0]:
        log[n, 0], log[n, 1], log[n, 2] = t, u[0], u[1]
        log[0, 0] = n


@njit
def _failing_wprep(t, u, f, hg, args, work, dfdt):
    """The W-operator of the ball, reported singular once: for the first step that would
    end within 1e-6 s before the onset (a trial step of the landing iteration)."""
    mode, log, ctl = args
    h = hg / ctl[0]
    if ctl[1] == 0.0 and t + h < T1 and t + h > T1 - 1e-6:
        ctl[1] = 1.0
        return False
    k = K if mode[0] > 0.0 else 0.0
    det = 1.0 + hg * hg * k
    M = work[0]
    M[0, 0], M[0, 1], M[1, 0], M[1, 1] = 1.0 / det, hg / det, -hg * k / det, 1.0 / det
    dfdt[0] = 0.0
    dfdt[1] = 0.0
    return True


@njit
def _wsolve(work, r, out, args):
    M = work[0]
    out[0] = M[0, 0] * r[0] + M[0, 1] * r[1]
    out[1] = M[1, 0] * r[0] + M[1, 1] * r[1]


def test_a_failed_redone_step_rejects_the_step():
    for method in ("rosw3", "rodas5"):
        log = np.zeros((8, 3))
        ctl = np.array([TABLEAUS[method].gamma, 0.0])
        prob = Problem(rhs=_ball_rhs, switch=_ball_switch, guard=_no_guard, freeze=_ball_freeze,
                       args=(np.zeros(1), log, ctl), n_switch=1, scale=np.ones(2), wprep=_failing_wprep,
                       wsolve=_wsolve, work=np.zeros((1, 2, 2)))
        tr = solve(prob, 0.0, np.array([X0, 0.0]), 0.5, 50.0, SolverOptions(method, rtol=1e-10, atol=1e-10))
        assert tr.status == 0, method
        assert ctl[1] == 1.0, method                      # the singular trial did happen
        t_on, x_on, v_on = log[2]
        assert abs(x_on) < 1e-12, (method, x_on)           # landed on the crossing of its own solution
        assert abs(t_on - T1) < 1e-12, (method, t_on - T1)
        assert abs(v_on + G * T1) < 1e-9, method
