"""Exact Jacobian of the disc chain's right-hand side, for the Rosenbrock methods.

:func:`wprep` and :func:`wsolve` implement the ``wprep``/``wsolve`` part of the kernel
contract (:mod:`drillwhirl.integrate.kernels`) for :func:`drillwhirl.model.dynamics.rhs`:
the Jacobian J = ∂f/∂u of the equations of motion without the work accumulators, the
factorised operator (I − hg J) and the explicit time derivative ∂f/∂t.  The wall and
friction terms differentiate the same compiled contact laws the right-hand side calls
(:func:`~drillwhirl.contact.laws.pushing_normal_force`,
:func:`~drillwhirl.contact.laws.friction_force`,
:func:`~drillwhirl.contact.laws.friction_slope`), in the same frozen contact mode.  What
differs from the right-hand side is rounding only: the Jacobian forms the normalised slip
as V_rel/V_0 and the unit normal as x/ρ where the right-hand side multiplies by 1/V_0 and
1/ρ, and it is compiled without the right-hand side's fastmath contraction.  So J is the
exact Jacobian to round-off, which is what the order conditions of Rodas5P ask.

The state is ordered positions q = (x, y, θ) (3N), velocities v = (ẋ, ẏ, θ̇) (3N), then
the accumulators (see :mod:`.layout`); the solve uses that block structure.
:func:`dense_jacobian` writes J itself (for tests).
"""
from __future__ import annotations

import math

import numpy as np
from .._jit import njit

from ..contact.laws import friction_force, friction_slope, pushing_normal_force
from .layout import state_offsets


@njit(cache=True)
def _lu_factor(a, piv, m):
    """In-place LU with partial pivoting of the leading m×m block of ``a``; the pivot
    rows are stored (as floats) in ``piv``."""
    for k in range(m):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, m):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        piv[k] = p
        if not (big > 1e-300) or not np.isfinite(big):
            return False
        if p != k:
            for j in range(m):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + 1, m):
            a[i, k] *= inv
            f = a[i, k]
            if f != 0.0:
                for j in range(k + 1, m):
                    a[i, j] -= f * a[k, j]
    return True


@njit(cache=True, inline="always")
def _blocks(t, u, f, hg, args, S, Bq, Ab, dfdt):
    """A, B_q and −hg B_v (into ``S``) of the velocity rows A(θ) v̇ = b(t, q, v), and
    ∂f/∂t into ``dfdt`` (see :func:`wprep`).  Inlined into :func:`wprep`: as a call it
    cost rodas5 a few per cent (the argument bundle is passed member by member)."""
    tab, K, Kt = args.table, args.lateral_stiffness, args.torsional_stiffness
    drive, mode = args.drive, args.contact_mode
    n = tab.size
    m = 3 * n
    o = state_offsets(n)
    tau = t - drive[0].t0
    psi = drive[0].psi0 + drive[0].omega0 * tau + 0.5 * drive[0].alpha * tau * tau
    psid = drive[0].omega0 + drive[0].alpha * tau
    psidd = drive[0].alpha
    for i in range(m):
        for j in range(m):
            Bq[i, j] = 0.0
            Ab[i, j] = 0.0
            S[i, j] = 0.0
    for i in range(n):
        for j in range(n):
            Bq[i, j] = -K[i, j]
            Bq[n + i, n + j] = -K[i, j]
            Bq[2 * n + i, 2 * n + j] = -Kt[i, j]
    for k in range(dfdt.size):
        dfdt[k] = 0.0
    for i in range(n):
        ix, iy, it = i, n + i, 2 * n + i        # rows of x_i, y_i, θ_i within q (and of ẋ_i, ẏ_i, θ̇_i within v)
        x = u[o.x + i]
        y = u[o.y + i]
        th = u[o.theta + i]
        vx = u[o.vx + i]
        vy = u[o.vy + i]
        w = u[o.theta_rate + i]
        ax_ = f[o.vx + i]
        ay_ = f[o.vy + i]
        at_ = f[o.theta_rate + i]
        mt = tab[i].lateral_mass
        ub = tab[i].unbalance
        jt = tab[i].torsional_inertia
        a = psi + th + tab[i].phase
        s = math.sin(a)
        co = math.cos(a)
        om = psid + w
        Ab[ix, ix] = mt
        Ab[iy, iy] = mt
        Ab[ix, it] = -ub * s
        Ab[it, ix] = -ub * s
        Ab[iy, it] = ub * co
        Ab[it, iy] = ub * co
        Ab[it, it] = jt
        # unbalance terms depending on the angle a (dθ and dΨ alike)
        da0 = -ub * om * om * s + ub * psidd * co + ub * co * at_
        da1 = ub * om * om * co + ub * psidd * s + ub * s * at_
        da2 = ub * (co * ax_ + s * ay_)
        Bq[ix, it] += da0
        Bq[iy, it] += da1
        Bq[it, it] += da2
        # velocity block (local)
        cv00 = -tab[i].lateral_damping; cv01 = 0.0; cv02 = 2.0 * ub * om * co
        cv10 = 0.0; cv11 = -tab[i].lateral_damping; cv12 = 2.0 * ub * om * s
        cv20 = 0.0; cv21 = 0.0; cv22 = -tab[i].torsional_damping
        # ∂b/∂Ψ̇ (for ramps): the Ω-dependent part
        dp0 = 2.0 * ub * om * co
        dp1 = 2.0 * ub * om * s
        dp2 = 0.0
        if mode[i] > 0.0:
            rho = math.sqrt(x * x + y * y)
            gap = rho - tab[i].clearance
            if rho > 0.0:
                nx = x / rho
                ny = y / rho
                rhod = nx * vx + ny * vy
                ks = tab[i].contact_stiffness
                cs = tab[i].contact_damping
                fn = pushing_normal_force(gap, rhod, ks, cs)
                R = tab[i].radius
                vrel = om * R + nx * vy - ny * vx
                mud = tab[i].friction
                v0 = tab[i].slip_velocity
                slip = vrel / v0                                 # (the rhs: vrel · 1/V_0; see contact.laws)
                kap = friction_slope(slip, fn, mud, v0)          # −∂F_t/∂V_rel
                ft = friction_force(slip, fn, mud)
                ftn = friction_force(slip, 1.0, mud)            # ∂F_t/∂F_n (F_t is linear in F_n)
                dfx = ks * nx + cs * (vx - nx * rhod) / rho     # ∂F_n/∂x, ∂F_n/∂y, ∂F_n/∂ẋ, ∂F_n/∂ẏ
                dfy = ks * ny + cs * (vy - ny * rhod) / rho
                dfvx = cs * nx
                dfvy = cs * ny
                dvx = ny * rhod / rho                            # ∂V_rel/∂x, ∂V_rel/∂y
                dvy = -nx * rhod / rho
                dtx = -kap * dvx + ftn * dfx
                dty = -kap * dvy + ftn * dfy
                dtvx = kap * ny + ftn * dfvx
                dtvy = -kap * nx + ftn * dfvy
                dtw = -kap * R
                gxx = ny * ny / rho
                gxy = -nx * ny / rho
                gyy = nx * nx / rho
                Bq[ix, ix] += -nx * dfx - ny * dtx - fn * gxx - ft * gxy
                Bq[ix, iy] += -nx * dfy - ny * dty - fn * gxy - ft * gyy
                Bq[iy, ix] += -ny * dfx + nx * dtx - fn * gxy + ft * gxx
                Bq[iy, iy] += -ny * dfy + nx * dty - fn * gyy + ft * gxy
                Bq[it, ix] += R * dtx
                Bq[it, iy] += R * dty
                cv00 += -nx * dfvx - ny * dtvx
                cv01 += -nx * dfvy - ny * dtvy
                cv02 += -ny * dtw
                cv10 += -ny * dfvx + nx * dtvx
                cv11 += -ny * dfvy + nx * dtvy
                cv12 += nx * dtw
                cv20 += R * dtvx
                cv21 += R * dtvy
                cv22 += R * dtw
                dp0 += -ny * dtw
                dp1 += nx * dtw
                dp2 += R * dtw
        # S = -hg Bv here; wprep adds A - hg^2 Bq
        S[ix, ix] -= hg * cv00
        S[ix, iy] -= hg * cv01
        S[ix, it] -= hg * cv02
        S[iy, ix] -= hg * cv10
        S[iy, iy] -= hg * cv11
        S[iy, it] -= hg * cv12
        S[it, ix] -= hg * cv20
        S[it, iy] -= hg * cv21
        S[it, it] -= hg * cv22
        # explicit time derivative: a = Ψ + θ + φ and Ω = Ψ̇ + θ̇
        g0 = psid * da0 + psidd * dp0
        g1 = psid * da1 + psidd * dp1
        g2 = psid * da2 + psidd * dp2
        # solve the 3x3 inertia block for dv̇/dt
        det = mt * (mt * jt - ub * ub * co * co) - ub * s * (mt * ub * s)
        # A^-1 via cofactors (A symmetric)
        i00 = (mt * jt - ub * ub * co * co) / det
        i01 = (-(ub * s) * (ub * co)) / det
        i02 = (mt * ub * s) / det
        i11 = (mt * jt - ub * ub * s * s) / det
        i12 = (-mt * ub * co) / det
        i22 = (mt * mt) / det
        dfdt[o.vx + i] = i00 * g0 + i01 * g1 + i02 * g2
        dfdt[o.vy + i] = i01 * g0 + i11 * g1 + i12 * g2
        dfdt[o.theta_rate + i] = i02 * g0 + i12 * g1 + i22 * g2


@njit(cache=True)
def wprep(t, u, f, hg, args, work, dfdt):
    """Exact Jacobian of :func:`~drillwhirl.model.dynamics.rhs` (without the work
    accumulators) and the factorised operator (I − hg J), plus the explicit time
    derivative ∂f/∂t.

    Writing the velocity rows as A(θ) v̇ = b(t, q, v), with B_q = ∂b/∂q − (∂A/∂q) v̇ and
    B_v = ∂b/∂v, the solve (I − hg J) d = r reduces to the 3N×3N system
    (A − hg B_v − hg² B_q) d_v = A r_v + hg B_q r_q,  d_q = r_q + hg d_v.
    ``work`` (see :func:`make_work`) receives the LU factors, pivots, A and B_q.
    """
    m = 3 * args.table.size
    S = work[0]
    Bq = work[1]
    Ab = work[2]
    aux = work[3, 0]
    _blocks(t, u, f, hg, args, S, Bq, Ab, dfdt)
    h2 = hg * hg
    for i in range(m):
        for j in range(m):
            S[i, j] += Ab[i, j] - h2 * Bq[i, j]
    aux[0] = hg
    return _lu_factor(S, aux[1:], m)


@njit(cache=True)
def wsolve(work, r, out, args):
    """Apply (I − hg J)⁻¹ prepared by :func:`wprep`; the work accumulators pass through."""
    m = 3 * args.table.size
    S = work[0]
    Bq = work[1]
    Ab = work[2]
    aux = work[3, 0]
    hg = aux[0]
    b = work[4, 0]
    for i in range(m):
        acc = 0.0
        for j in range(m):
            acc += Ab[i, j] * r[m + j] + hg * Bq[i, j] * r[j]
        b[i] = acc
    _lu_solve_pivf(S, aux[1:], b, m)
    for i in range(m):
        out[m + i] = b[i]
        out[i] = r[i] + hg * b[i]
    for k in range(2 * m, r.size):
        out[k] = r[k]


@njit(cache=True)
def _lu_solve_pivf(a, pivf, b, m):
    for k in range(m):
        p = int(pivf[k])
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(1, m):
        s = b[i]
        for j in range(i):
            s -= a[i, j] * b[j]
        b[i] = s
    for i in range(m - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, m):
            s -= a[i, j] * b[j]
        b[i] = s / a[i, i]


def make_work(n: int) -> np.ndarray:
    """Scratch for :func:`wprep`/:func:`wsolve`: 5 planes of (3N)×(3N): LU of S, B_q, A,
    [hg, pivots...], a solve buffer."""
    m = 3 * n
    return np.zeros((5, m, max(m, 1) + 1))


def dense_jacobian(t: float, u: np.ndarray, f: np.ndarray, args) -> np.ndarray:
    """The Jacobian J = ∂f/∂u that :func:`wprep` factorises, as a dense (6N+2)×(6N+2)
    matrix (``f`` = rhs(t, u); the rows and columns of the accumulators are zero).  For
    tests: it assembles the blocks of :func:`wprep` as J = [[0, I], [A⁻¹ B_q, A⁻¹ B_v]]."""
    n = args.table.size
    m = 3 * n
    S, Bq, Ab = np.zeros((m, m)), np.zeros((m, m)), np.zeros((m, m))
    _blocks(float(t), np.ascontiguousarray(u, dtype=np.float64), np.ascontiguousarray(f, dtype=np.float64), 1.0,
            args, S, Bq, Ab, np.zeros(u.size))
    Bv = -S                                         # S = −hg B_v with hg = 1
    J = np.zeros((u.size, u.size))
    J[:m, m:2 * m] = np.eye(m)                      # q̇ = v
    J[m:2 * m, :m] = np.linalg.solve(Ab, Bq)        # A v̇ = b  ⇒  ∂v̇/∂q = A⁻¹ B_q
    J[m:2 * m, m:2 * m] = np.linalg.solve(Ab, Bv)   #             ∂v̇/∂v = A⁻¹ B_v
    return J
