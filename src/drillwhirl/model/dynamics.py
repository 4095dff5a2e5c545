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
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..contact.laws import contact_switch, friction_force, friction_slope, normal_force
from .chain import DiscChain

# columns of the per-disc parameter table
P_MT, P_MU, P_JT, P_PHI, P_C, P_CT, P_R, P_DELTA, P_RMAX, P_KS, P_CS, P_MUD, P_V0, P_ON = range(14)
N_PCOL = 14
D_T0, D_PSI0, D_OMEGA0, D_ALPHA = range(4)
W_COLS = 28  # scratch per disc for the W-operator


def state_size(n: int) -> int:
    return 6 * n + 2


def pack(chain: DiscChain, max_radius_factor: float | None = None) -> tuple:
    """Argument tuple ``(P, K, K_t, drive)`` of the compiled functions for ``chain``."""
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
    K = np.ascontiguousarray(chain.lateral_stiffness, dtype=np.float64)
    Kt = np.ascontiguousarray(chain.torsional_stiffness, dtype=np.float64)
    drive = np.zeros(4)
    return (P, K, Kt, drive)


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


@njit(cache=True)
def rhs(t, u, args, du):
    """du/dt for the disc chain (see module docstring)."""
    P, K, Kt, drive = args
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
            rho = math.sqrt(x * x + y * y)
            gap = rho - P[i, P_DELTA]
            if gap > 0.0:
                nx = x / rho
                ny = y / rho
                rhod = nx * vx + ny * vy
                fn = normal_force(gap, rhod, P[i, P_KS], P[i, P_CS])
                vrel = spin * P[i, P_R] + nx * vy - ny * vx
                ft = friction_force(vrel, fn, P[i, P_MUD], P[i, P_V0])
                fx += -fn * nx - ft * ny
                fy += -fn * ny + ft * nx
                tq += P[i, P_R] * ft
                wf += ft * vrel
                wo += (P[i, P_KS] * gap - fn) * rhod
        mt = P[i, P_MT]
        mu = P[i, P_MU]
        jt = P[i, P_JT]
        a = psi + th + P[i, P_PHI]
        s = math.sin(a)
        co = math.cos(a)
        b1 = mu * spin * spin * co + mu * psidd * s + fx
        b2 = mu * spin * spin * s - mu * psidd * co + fy
        b3 = -jt * psidd + tq
        thdd = (b3 + mu * (s * b1 - co * b2) / mt) / (jt - mu * mu / mt)
        du[i] = vx
        du[n + i] = vy
        du[2 * n + i] = w
        du[3 * n + i] = (b1 + mu * s * thdd) / mt
        du[4 * n + i] = (b2 - mu * co * thdd) / mt
        du[5 * n + i] = thdd
    du[6 * n] = wf
    du[6 * n + 1] = wo + psid * tq_el_sum


@njit(cache=True)
def switch(t, u, args, g):
    """One switching function per disc: > 0 exactly while the wall pushes."""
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
            g[i] = contact_switch(rho - P[i, P_DELTA], rhod, P[i, P_KS], P[i, P_CS])
        else:
            g[i] = -1.0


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
def wprep(t, u, hg, args, work):
    """Prepare (I − hg W) per disc, W = the disc's own stiff terms (wall spring and
    dashpot, friction slope, own damping and diagonal stiffness) through its 3×3 inertia.

    Stores, per disc, S⁻¹ with S = A − hg C_v − hg² K_q, the inertia A and K_q.
    """
    P, K, Kt, drive = args
    n = P.shape[0]
    tau = t - drive[0]
    psi = drive[1] + drive[2] * tau + 0.5 * drive[3] * tau * tau
    psid = drive[2] + drive[3] * tau
    for i in range(n):
        wk = work[i]
        x = u[i]
        y = u[n + i]
        th = u[2 * n + i]
        vx = u[3 * n + i]
        vy = u[4 * n + i]
        w = u[5 * n + i]
        mt = P[i, P_MT]
        mu = P[i, P_MU]
        jt = P[i, P_JT]
        a = psi + th + P[i, P_PHI]
        s = math.sin(a)
        co = math.cos(a)
        # inertia A (row-major in wk[9:18])
        A00, A01, A02 = mt, 0.0, -mu * s
        A11, A12 = mt, mu * co
        A22 = jt
        # K_q and C_v (3x3), own terms
        kq00 = -K[i, i]; kq01 = 0.0; kq02 = 0.0
        kq10 = 0.0; kq11 = -K[i, i]; kq12 = 0.0
        kq20 = 0.0; kq21 = 0.0; kq22 = -Kt[i, i]
        cv00 = -P[i, P_C]; cv01 = 0.0; cv02 = 0.0
        cv10 = 0.0; cv11 = -P[i, P_C]; cv12 = 0.0
        cv20 = 0.0; cv21 = 0.0; cv22 = -P[i, P_CT]
        if P[i, P_ON] > 0.0:
            rho = math.sqrt(x * x + y * y)
            gap = rho - P[i, P_DELTA]
            if gap > 0.0:
                nx = x / rho
                ny = y / rho
                rhod = nx * vx + ny * vy
                ks = P[i, P_KS]
                cs = P[i, P_CS]
                fn = normal_force(gap, rhod, ks, cs)
                if fn > 0.0:
                    R = P[i, P_R]
                    vrel = (psid + w) * R + nx * vy - ny * vx
                    mud = P[i, P_MUD]
                    v0 = P[i, P_V0]
                    kap = friction_slope(vrel, fn, mud, v0)
                    tnh = math.tanh(vrel / v0)
                    # dF_n/d(x, y) and dF_n/d(vx, vy)
                    dfx = ks * nx + cs * (vx - nx * rhod) / rho
                    dfy = ks * ny + cs * (vy - ny * rhod) / rho
                    dfvx = cs * nx
                    dfvy = cs * ny
                    # dV/d(x, y) and dV/d(vx, vy, w)
                    dvx = ny * rhod / rho
                    dvy = -nx * rhod / rho
                    # dF_t = -kap dV - mud tanh dF_n
                    dtx = -kap * dvx - mud * tnh * dfx
                    dty = -kap * dvy - mud * tnh * dfy
                    dtvx = -kap * (-ny) - mud * tnh * dfvx
                    dtvy = -kap * nx - mud * tnh * dfvy
                    dtw = -kap * R
                    ft = friction_force(vrel, fn, mud, v0)
                    # geometric terms: d(n)/d(x, y) and d(t)/d(x, y), divided by rho
                    gxx = ny * ny / rho
                    gxy = -nx * ny / rho
                    gyy = nx * nx / rho
                    # G = -F_n (nx, ny, 0) + F_t (-ny, nx, R)
                    kq00 += -nx * dfx + (-ny) * dtx - fn * gxx - ft * gxy
                    kq01 += -nx * dfy + (-ny) * dty - fn * gxy - ft * gyy
                    kq10 += -ny * dfx + nx * dtx - fn * gxy + ft * gxx
                    kq11 += -ny * dfy + nx * dty - fn * gyy + ft * gxy
                    kq20 += R * dtx
                    kq21 += R * dty
                    cv00 += -nx * dfvx + (-ny) * dtvx
                    cv01 += -nx * dfvy + (-ny) * dtvy
                    cv02 += (-ny) * dtw
                    cv10 += -ny * dfvx + nx * dtvx
                    cv11 += -ny * dfvy + nx * dtvy
                    cv12 += nx * dtw
                    cv20 += R * dtvx
                    cv21 += R * dtvy
                    cv22 += R * dtw
        h2 = hg * hg
        s00 = A00 - hg * cv00 - h2 * kq00
        s01 = A01 - hg * cv01 - h2 * kq01
        s02 = A02 - hg * cv02 - h2 * kq02
        s10 = A01 - hg * cv10 - h2 * kq10
        s11 = A11 - hg * cv11 - h2 * kq11
        s12 = A12 - hg * cv12 - h2 * kq12
        s20 = A02 - hg * cv20 - h2 * kq20
        s21 = A12 - hg * cv21 - h2 * kq21
        s22 = A22 - hg * cv22 - h2 * kq22
        c00 = s11 * s22 - s12 * s21
        c01 = s12 * s20 - s10 * s22
        c02 = s10 * s21 - s11 * s20
        det = s00 * c00 + s01 * c01 + s02 * c02
        if not (abs(det) > 1e-300) or not np.isfinite(det):
            return False
        idet = 1.0 / det
        wk[0] = c00 * idet
        wk[1] = (s02 * s21 - s01 * s22) * idet
        wk[2] = (s01 * s12 - s02 * s11) * idet
        wk[3] = c01 * idet
        wk[4] = (s00 * s22 - s02 * s20) * idet
        wk[5] = (s02 * s10 - s00 * s12) * idet
        wk[6] = c02 * idet
        wk[7] = (s01 * s20 - s00 * s21) * idet
        wk[8] = (s00 * s11 - s01 * s10) * idet
        wk[9] = A00; wk[10] = A01; wk[11] = A02
        wk[12] = A01; wk[13] = A11; wk[14] = A12
        wk[15] = A02; wk[16] = A12; wk[17] = A22
        wk[18] = kq00; wk[19] = kq01; wk[20] = kq02
        wk[21] = kq10; wk[22] = kq11; wk[23] = kq12
        wk[24] = kq20; wk[25] = kq21; wk[26] = kq22
        wk[27] = hg
    return True


@njit(cache=True)
def wsolve(work, r, out, args):
    """Apply (I − hg W)⁻¹ prepared by :func:`wprep`: per disc
    S dv = A r_v + hg K_q r_q, dq = r_q + hg dv; the work accumulators pass through."""
    P = args[0]
    n = P.shape[0]
    for i in range(n):
        wk = work[i]
        hg = wk[27]
        rq0 = r[i]
        rq1 = r[n + i]
        rq2 = r[2 * n + i]
        rv0 = r[3 * n + i]
        rv1 = r[4 * n + i]
        rv2 = r[5 * n + i]
        b0 = wk[9] * rv0 + wk[10] * rv1 + wk[11] * rv2 + hg * (wk[18] * rq0 + wk[19] * rq1 + wk[20] * rq2)
        b1 = wk[12] * rv0 + wk[13] * rv1 + wk[14] * rv2 + hg * (wk[21] * rq0 + wk[22] * rq1 + wk[23] * rq2)
        b2 = wk[15] * rv0 + wk[16] * rv1 + wk[17] * rv2 + hg * (wk[24] * rq0 + wk[25] * rq1 + wk[26] * rq2)
        dv0 = wk[0] * b0 + wk[1] * b1 + wk[2] * b2
        dv1 = wk[3] * b0 + wk[4] * b1 + wk[5] * b2
        dv2 = wk[6] * b0 + wk[7] * b1 + wk[8] * b2
        out[3 * n + i] = dv0
        out[4 * n + i] = dv1
        out[5 * n + i] = dv2
        out[i] = rq0 + hg * dv0
        out[n + i] = rq1 + hg * dv1
        out[2 * n + i] = rq2 + hg * dv2
    for k in range(6 * n, r.size):
        out[k] = r[k]


def make_work(n: int) -> np.ndarray:
    return np.zeros((n, W_COLS))
