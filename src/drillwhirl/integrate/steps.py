"""Single steps of the integrators (Numba) and the one dispatcher over them, :func:`_step`.

A step goes from (t, u) with f0 = f(t, u) over a length h and writes the new state; the
adaptive methods also write an error estimate and f(t + h, new state).  The callables'
contract is in :mod:`.kernels`.  The explicit coefficients are baked in as constants
from :mod:`.tableaus`; a Rosenbrock tableau is an argument, read by field name.
"""
from __future__ import annotations

from .._jit import njit

from .tableaus import DP5

# method codes of :func:`_step` (and of the drivers' ``method`` argument)
DOPRI5 = 0          # Dormand-Prince 5(4), FSAL
ROSENBROCK = 1      # the Rosenbrock(-W) tableau passed as ``tab``
RK4 = None          # the classical fixed-step RK4 (no error estimate).  None, not a number: Numba prunes
                    # ``method is None`` branches at compile time (it never prunes on an integer's value),
                    # so the fixed-grid driver's landing compiles the RK4 step only

DP5_STAGES = DP5.a.shape[0]                 # 7 stages (6 new right-hand sides per step: FSAL)
DP5_EMBEDDED_ORDER = DP5.embedded_order     # 4: sets the step-size exponent of DOPRI5

# DOPRI5 coefficients baked into the kernel
_A21 = DP5.a[1, 0]
_A31, _A32 = DP5.a[2, 0], DP5.a[2, 1]
_A41, _A42, _A43 = DP5.a[3, 0], DP5.a[3, 1], DP5.a[3, 2]
_A51, _A52, _A53, _A54 = DP5.a[4, 0], DP5.a[4, 1], DP5.a[4, 2], DP5.a[4, 3]
_A61, _A62, _A63, _A64, _A65 = DP5.a[5, 0], DP5.a[5, 1], DP5.a[5, 2], DP5.a[5, 3], DP5.a[5, 4]
_A71, _A73, _A74, _A75, _A76 = DP5.a[6, 0], DP5.a[6, 2], DP5.a[6, 3], DP5.a[6, 4], DP5.a[6, 5]
_C2, _C3, _C4, _C5 = DP5.c[1], DP5.c[2], DP5.c[3], DP5.c[4]
_E1, _E3, _E4, _E5, _E6, _E7 = DP5.e[0], DP5.e[2], DP5.e[3], DP5.e[4], DP5.e[5], DP5.e[6]


# ----------------------------------------------------------------------------- RK4
@njit(fastmath={"contract"})
def _rk4_step(rhs, args, t, u, f0, h, k2, k3, k4, tmp, out):
    """The classical RK4 step (tableau :data:`.tableaus.RK4`, written out)."""
    n = u.size
    for i in range(n):
        tmp[i] = u[i] + 0.5 * h * f0[i]
    for s in range(3):
        c = 1.0 if s == 2 else 0.5
        rhs(t + c * h, tmp, args, out)
        if s == 0:
            for i in range(n):
                k2[i] = out[i]
                tmp[i] = u[i] + 0.5 * h * out[i]
        elif s == 1:
            for i in range(n):
                k3[i] = out[i]
                tmp[i] = u[i] + h * out[i]
        else:
            for i in range(n):
                k4[i] = out[i]
    for i in range(n):
        out[i] = u[i] + h / 6.0 * (f0[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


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
    # one exit (no early return): an early exit with the reference counts of ``args``
    # makes Numba keep them, ~0.4 µs per step (measured)
    ok = wprep(t, u, f0, hg, args, work, dfdt)
    for i in range(ns if ok else 0):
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
        wsolve(work, r, fs, args)       # into fs, then copied: a view Us[i] per stage costs
        for k in range(n):              # reference counts Numba cannot prune around the step
            Us[i, k] = fs[k]
    for k in range(n if ok else 0):
        o = u[k]
        e = 0.0
        for i in range(ns):
            o += M[i] * Us[i, k]
            e += E[i] * Us[i, k]
        out[k] = o
        err[k] = e
    return ok


# ----------------------------------------------------------------------------- dispatcher
@njit
def _step(method, rhs, wprep, wsolve, args, work, tab, t, u, f0, h, B, out, err, f1):
    """One step of ``method`` (:data:`RK4`, :data:`DOPRI5` or :data:`ROSENBROCK` with
    ``tab``) of length ``h`` from (t, u): the new state ``out``; for the adaptive methods
    also the error estimate ``err`` and f1 = f(t+h, out) (RK4 leaves both alone: its
    drivers evaluate f1 themselves when they need it).  ``B`` is stage scratch: 4 rows
    for RK4, 7 for DOPRI5, stages + 4 for a Rosenbrock tableau.  Returns False if the step
    could not be taken (singular W-operator)."""
    # ``method is None`` (RK4) is decided at compile time, and one exit: the fixed-grid
    # driver compiles only the RK4 step, the adaptive one only DOPRI5's and the Rosenbrock
    # step (measured: ~7 s of a cold start went to the two steps rk4 never takes)
    n = u.size
    ok = True
    if method is None:
        _rk4_step(rhs, args, t, u, f0, h, B[0], B[1], B[2], B[3], out)
    elif method == DOPRI5:
        _dp5_step(rhs, args, t, u, f0, h, B[0], B[1], B[2], B[3], B[4], B[5], B[6], out, err)
        for i in range(n):
            f1[i] = B[5, i]           # FSAL: the last stage is f(t+h, out)
    else:
        ns = tab.m.size
        ok = _rb_step(rhs, wprep, wsolve, args, work, tab, t, u, f0, h, B[:ns], B[ns], B[ns + 1], B[ns + 2],
                      B[ns + 3], out, err)
        if ok:
            rhs(t + h, out, args, f1)
    return ok
