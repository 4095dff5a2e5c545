"""Equations of motion of the disc chain, compiled for the integrators.

Derived from the Lagrangian of the paper (Eq. 1-7, with the ½ of Eq. 3 restored).  With
a_i = Ψ + θ_i + φ_i, Ω_i = Ψ̇ + θ̇_i (absolute spin), μ_i = m_i e_i, M̃_i = M_i + m_i and
J̃_i = J_i + m_i e_i², per disc

    M̃ ẍ − μ sin a θ̈ = μ Ω² cos a + μ Ψ̈ sin a + F_x
    M̃ ÿ + μ cos a θ̈ = μ Ω² sin a − μ Ψ̈ cos a + F_y
    −μ sin a ẍ + μ cos a ÿ + J̃ θ̈ = −J̃ Ψ̈ + M_θ

where F = −K x − c ẋ + wall force, M_θ = −K_t θ − c_t θ̇ + R F_t.  The 3×3 inertia block
is solved in closed form (its Schur complement J̃ − μ²/M̃ = J + m e² M/M̃ is > 0).

State vector (length 6N+2): x(N), y(N), θ(N), ẋ(N), ẏ(N), θ̇(N), W_f, W_o, where W_f
is the work done by friction and W_o the work of every other non-conservative force and
of the drive, so that E(t) − E(0) = W_f + W_o holds exactly for the ODE
(E = kinetic + lateral and torsional springs + wall spring).

The drive angle is Ψ(t) = ψ₀ + Ω₀ (t − t₀) + ½ α (t − t₀)² within a segment; the
segment constants live in ``args[3]`` (``drive``).

**Contact mode** (``args[4]``): whether the wall pushes disc i is a discrete state,
frozen over each integrator step by :func:`freeze` from the sign of the switching
function at the step start.  Within a step the wall force is the smooth branch of the
active mode — F_n = k_s(ρ−δ) + c_s ρ̇ when pushing, 0 when not — so the right-hand side
is smooth inside every step even though the physical force jumps by c_s ρ̇ at onset; the
kernels end a step exactly where a switching function changes sign, and the next step
starts in the new mode.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..contact.laws import contact_switch, friction_force, friction_slope, normal_force
from .chain import DiscChain

# columns of the per-disc parameter table
P_MT, P_MU, P_JT, P_PHI, P_C, P_CT, P_R, P_DELTA, P_RMAX, P_KS, P_CS, P_MUD, P_V0, P_ON, P_IMT, P_ISCHUR, P_IV0 = range(17)
N_PCOL = 17
D_T0, D_PSI0, D_OMEGA0, D_ALPHA = range(4)


def state_size(n: int) -> int:
    return 6 * n + 2


def pack(chain: DiscChain, max_radius_factor: float | None = None) -> tuple:
    """Argument tuple ``(P, K, K_t, drive, mode)`` of the compiled functions for ``chain``."""
    n = chain.n
    P = np.zeros((n, N_PCOL))
    P[:, P_MT] = chain.lateral_mass
    P[:, P_MU] = chain.unbalance
    P[:, P_JT] = chain.torsional_inertia
    P[:, P_PHI] = chain.phase
    P[:, P_C] = chain.lateral_damping
    P[:, P_CT] = chain.torsional_damping
    P[:, P_R] = chain.radius
    P[:, P_DELTA] = chain.clearance
    on = bool(chain.contact.enabled)
    if max_radius_factor is None:
        max_radius_factor = 10.0 if on else 1e4
    P[:, P_RMAX] = max_radius_factor * np.maximum(np.asarray(chain.clearance), 1e-12)
    P[:, P_KS] = chain.contact.stiffness
    P[:, P_CS] = chain.contact.damping
    P[:, P_MUD] = chain.contact.friction
    P[:, P_V0] = chain.contact.slip_velocity
    P[:, P_ON] = 1.0 if on else 0.0
    P[:, P_IMT] = 1.0 / P[:, P_MT]
    P[:, P_ISCHUR] = 1.0 / (P[:, P_JT] - P[:, P_MU] ** 2 / P[:, P_MT])   # 1/(J̃ − μ²/M̃)
    P[:, P_IV0] = 1.0 / P[:, P_V0]
    K = np.ascontiguousarray(chain.lateral_stiffness, dtype=np.float64)
    Kt = np.ascontiguousarray(chain.torsional_stiffness, dtype=np.float64)
    drive = np.zeros(4)
    mode = np.zeros(n)
    return (P, K, Kt, drive, mode)


def set_drive(args: tuple, t0: float, psi0: float, omega0: float, alpha: float = 0.0) -> None:
    """Set the drive segment Ψ(t) = ψ₀ + Ω₀(t−t₀) + ½α(t−t₀)² (rad, rad/s, rad/s²)."""
    d = args[3]
    d[D_T0], d[D_PSI0], d[D_OMEGA0], d[D_ALPHA] = t0, psi0, omega0, alpha


def state_scale(chain: DiscChain, frequency_hz: float = 1.0) -> np.ndarray:
    """Typical magnitude of each state component (for absolute tolerances)."""
    n = chain.n
    d = np.maximum(np.asarray(chain.clearance, dtype=float), 1e-6)
    w = 2 * math.pi * max(frequency_hz, 1e-3)
    s = np.empty(state_size(n))
    s[0:n] = d
    s[n:2 * n] = d
    s[2 * n:3 * n] = 1e-2
    s[3 * n:4 * n] = d * w
    s[4 * n:5 * n] = d * w
    s[5 * n:6 * n] = 1e-2 * w
    s[6 * n:] = 1.0
    return s


@njit(cache=True, fastmath={"contract", "arcp", "nsz"})
def rhs(t, u, args, du):
    """du/dt for the disc chain (see module docstring)."""
    P, K, Kt, drive, mode = args
    n = P.shape[0]
    tau = t - drive[0]
    psi = drive[1] + drive[2] * tau + 0.5 * drive[3] * tau * tau
    psid = drive[2] + drive[3] * tau
    psidd = drive[3]
    wf = 0.0
    wo = 0.0
    tq_el_sum = 0.0
    for i in range(n):
        x = u[i]
        y = u[n + i]
        th = u[2 * n + i]
        vx = u[3 * n + i]
        vy = u[4 * n + i]
        w = u[5 * n + i]
        fx = 0.0
        fy = 0.0
        tq = 0.0
        for j in range(n):
            fx -= K[i, j] * u[j]
            fy -= K[i, j] * u[n + j]
            tq -= Kt[i, j] * u[2 * n + j]
        tq_el_sum += tq
        c = P[i, P_C]
        ct = P[i, P_CT]
        fx -= c * vx
        fy -= c * vy
        tq -= ct * w
        spin = psid + w
        wo -= c * (vx * vx + vy * vy) + ct * w * spin
        if P[i, P_ON] > 0.0:
            r2 = x * x + y * y
            dl = P[i, P_DELTA]
            pushing = mode[i] > 0.0
            if (pushing or r2 > dl * dl) and r2 > 0.0:
                rho = math.sqrt(r2)
                gap = rho - dl
                irho = 1.0 / rho
                nx = x * irho
                ny = y * irho
                rhod = nx * vx + ny * vy
                if pushing:
                    fn = P[i, P_KS] * gap + P[i, P_CS] * rhod   # the pushing branch (frozen mode)
                    wo -= P[i, P_CS] * rhod * rhod              # = (k_s gap − F_n) ρ̇: the dashpot
                elif gap > 0.0:
                    wo += P[i, P_KS] * gap * rhod       # released while penetrating: E holds ½k_s gap²
                if pushing:
                    vrel = spin * P[i, P_R] + nx * vy - ny * vx
                    ft = -P[i, P_MUD] * math.tanh(vrel * P[i, P_IV0]) * fn
                    fx += -fn * nx - ft * ny
                    fy += -fn * ny + ft * nx
                    tq += P[i, P_R] * ft
                    wf += ft * vrel
        imt = P[i, P_IMT]
        mu = P[i, P_MU]
        jt = P[i, P_JT]
        a = psi + th + P[i, P_PHI]
        s = math.sin(a)
        co = math.cos(a)
        mo2 = mu * spin * spin
        mpp = mu * psidd
        b1 = mo2 * co + mpp * s + fx
        b2 = mo2 * s - mpp * co + fy
        b3 = -jt * psidd + tq
        thdd = (b3 + mu * (s * b1 - co * b2) * imt) * P[i, P_ISCHUR]
        du[i] = vx
        du[n + i] = vy
        du[2 * n + i] = w
        du[3 * n + i] = (b1 + mu * s * thdd) * imt
        du[4 * n + i] = (b2 - mu * co * thdd) * imt
        du[5 * n + i] = thdd
    du[6 * n] = wf
    du[6 * n + 1] = wo + psid * tq_el_sum


@njit(cache=True)
def switch(t, u, args, g):
    """Two switching functions per disc.  g[i]: > 0 exactly while the wall pushes
    (:func:`~drillwhirl.contact.laws.contact_switch`); g[N+i] = ρ − δ, whose crossings
    bound the stretches where the wall spring holds energy without pushing (just after a
    release), so that the energy bookkeeping is smooth inside every step too."""
    P = args[0]
    n = P.shape[0]
    for i in range(n):
        if P[i, P_ON] > 0.0:
            x = u[i]
            y = u[n + i]
            rho = math.sqrt(x * x + y * y)
            rhod = 0.0
            if rho > 1e-300:
                rhod = (x * u[3 * n + i] + y * u[4 * n + i]) / rho
            gap = rho - P[i, P_DELTA]
            g[i] = contact_switch(gap, rhod, P[i, P_KS], P[i, P_CS])
            g[n + i] = gap
        else:
            g[i] = -1.0
            g[n + i] = -1.0


@njit(cache=True)
def freeze(t, u, g, args):
    """Freeze the contact mode of every disc for the coming step: pushing iff g_i > 0
    (``g`` is the kernel's record of the switching functions, which after a located
    crossing holds the post-crossing side)."""
    mode = args[4]
    for i in range(mode.size):
        mode[i] = 1.0 if g[i] > 0.0 else 0.0


@njit(cache=True)
def guard(t, u, args):
    """Index of the first disc whose radius exceeds its runaway limit, else -1."""
    P = args[0]
    n = P.shape[0]
    for i in range(n):
        x = u[i]
        y = u[n + i]
        if x * x + y * y > P[i, P_RMAX] * P[i, P_RMAX]:
            return i
    return -1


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


@njit(cache=True)
def wprep(t, u, f, hg, args, work, dfdt):
    """Exact Jacobian of :func:`rhs` (without the work accumulators) and the factorised
    operator (I − hg J), plus the explicit time derivative ∂f/∂t.

    Writing the velocity rows as A(θ) v̇ = b(t, q, v), with B_q = ∂b/∂q − (∂A/∂q) v̇ and
    B_v = ∂b/∂v, the solve (I − hg J) d = r reduces to the 3N×3N system
    (A − hg B_v − hg² B_q) d_v = A r_v + hg B_q r_q,  d_q = r_q + hg d_v.
    ``work`` (see :func:`make_work`) receives the LU factors, pivots, A and B_q.
    """
    P, K, Kt, drive, mode = args
    n = P.shape[0]
    m = 3 * n
    S = work[0]
    Bq = work[1]
    Ab = work[2]
    aux = work[3, 0]
    tau = t - drive[0]
    psi = drive[1] + drive[2] * tau + 0.5 * drive[3] * tau * tau
    psid = drive[2] + drive[3] * tau
    psidd = drive[3]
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
        ix, iy, it = i, n + i, 2 * n + i
        x = u[i]
        y = u[n + i]
        th = u[2 * n + i]
        vx = u[3 * n + i]
        vy = u[4 * n + i]
        w = u[5 * n + i]
        ax_ = f[3 * n + i]
        ay_ = f[4 * n + i]
        at_ = f[5 * n + i]
        mt = P[i, P_MT]
        mu = P[i, P_MU]
        jt = P[i, P_JT]
        a = psi + th + P[i, P_PHI]
        s = math.sin(a)
        co = math.cos(a)
        om = psid + w
        Ab[ix, ix] = mt
        Ab[iy, iy] = mt
        Ab[ix, it] = -mu * s
        Ab[it, ix] = -mu * s
        Ab[iy, it] = mu * co
        Ab[it, iy] = mu * co
        Ab[it, it] = jt
        # unbalance terms depending on the angle a (dθ and dΨ alike)
        da0 = -mu * om * om * s + mu * psidd * co + mu * co * at_
        da1 = mu * om * om * co + mu * psidd * s + mu * s * at_
        da2 = mu * (co * ax_ + s * ay_)
        Bq[ix, it] += da0
        Bq[iy, it] += da1
        Bq[it, it] += da2
        # velocity block (local)
        cv00 = -P[i, P_C]; cv01 = 0.0; cv02 = 2.0 * mu * om * co
        cv10 = 0.0; cv11 = -P[i, P_C]; cv12 = 2.0 * mu * om * s
        cv20 = 0.0; cv21 = 0.0; cv22 = -P[i, P_CT]
        # ∂b/∂Ψ̇ (for ramps): the Ω-dependent part
        dp0 = 2.0 * mu * om * co
        dp1 = 2.0 * mu * om * s
        dp2 = 0.0
        if mode[i] > 0.0:
            rho = math.sqrt(x * x + y * y)
            gap = rho - P[i, P_DELTA]
            if rho > 0.0:
                nx = x / rho
                ny = y / rho
                rhod = nx * vx + ny * vy
                ks = P[i, P_KS]
                cs = P[i, P_CS]
                fn = ks * gap + cs * rhod
                if True:
                    R = P[i, P_R]
                    vrel = om * R + nx * vy - ny * vx
                    mud = P[i, P_MUD]
                    v0 = P[i, P_V0]
                    kap = friction_slope(vrel, fn, mud, v0)
                    tnh = math.tanh(vrel / v0)
                    ft = friction_force(vrel, fn, mud, v0)
                    dfx = ks * nx + cs * (vx - nx * rhod) / rho
                    dfy = ks * ny + cs * (vy - ny * rhod) / rho
                    dfvx = cs * nx
                    dfvy = cs * ny
                    dvx = ny * rhod / rho
                    dvy = -nx * rhod / rho
                    dtx = -kap * dvx - mud * tnh * dfx
                    dty = -kap * dvy - mud * tnh * dfy
                    dtvx = kap * ny - mud * tnh * dfvx
                    dtvy = -kap * nx - mud * tnh * dfvy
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
        # S = A - hg Bv (local part here; -hg^2 Bq added below)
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
        det = mt * (mt * jt - mu * mu * co * co) - mu * s * (mt * mu * s)
        # A^-1 via cofactors (A symmetric)
        i00 = (mt * jt - mu * mu * co * co) / det
        i01 = (-(mu * s) * (mu * co)) / det
        i02 = (mt * mu * s) / det
        i11 = (mt * jt - mu * mu * s * s) / det
        i12 = (-mt * mu * co) / det
        i22 = (mt * mt) / det
        dfdt[3 * n + i] = i00 * g0 + i01 * g1 + i02 * g2
        dfdt[4 * n + i] = i01 * g0 + i11 * g1 + i12 * g2
        dfdt[5 * n + i] = i02 * g0 + i12 * g1 + i22 * g2
    h2 = hg * hg
    for i in range(m):
        for j in range(m):
            S[i, j] += Ab[i, j] - h2 * Bq[i, j]
    aux[0] = hg
    return _lu_factor(S, aux[1:], m)


@njit(cache=True)
def wsolve(work, r, out, args):
    """Apply (I − hg J)⁻¹ prepared by :func:`wprep`; the work accumulators pass through."""
    P = args[0]
    n = P.shape[0]
    m = 3 * n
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


def make_problem(chain: DiscChain, frequency_hz: float = 1.0, max_radius_factor: float | None = None):
    """A :class:`~drillwhirl.integrate.solver.Problem` for ``chain`` (drive set later
    with :func:`set_drive`).  ``frequency_hz`` sets the velocity scale of the absolute
    tolerances."""
    from ..integrate.solver import Problem

    args = pack(chain, max_radius_factor)
    # module=__name__: the integrators are specialised for this module's callables and
    # cached on disk (see drillwhirl.integrate.specialise)
    return Problem(rhs=rhs, switch=switch, guard=guard, freeze=freeze, args=args, n_switch=2 * chain.n,
                   scale=state_scale(chain, frequency_hz), wprep=wprep, wsolve=wsolve, work=make_work(chain.n),
                   module=__name__)
