"""Quantities derived from sampled states: wall forces, slip, spin, energy.

Compiled with the same contact laws the right-hand side uses, so a diagnostic can never
disagree with the dynamics.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..contact.laws import friction_force, normal_force
from .dynamics import P_CS, P_DELTA, P_JT, P_KS, P_MT, P_MU, P_MUD, P_ON, P_PHI, P_R, P_V0


@njit(cache=True)
def _observe(U, psi, psid, P, rho, fn, ft, vrel, spin):
    ns = U.shape[0]
    n = P.shape[0]
    for k in range(ns):
        for i in range(n):
            x = U[k, i]
            y = U[k, n + i]
            vx = U[k, 3 * n + i]
            vy = U[k, 4 * n + i]
            w = U[k, 5 * n + i]
            r = math.sqrt(x * x + y * y)
            om = psid[k] + w
            rho[k, i] = r
            spin[k, i] = om
            f = 0.0
            vr = om * P[i, P_R]
            if r > 1e-300:
                vr += (x * vy - y * vx) / r
            t = 0.0
            if P[i, P_ON] > 0.0 and r > P[i, P_DELTA]:
                rd = (x * vx + y * vy) / r
                f = normal_force(r - P[i, P_DELTA], rd, P[i, P_KS], P[i, P_CS])
                t = friction_force(vr, f, P[i, P_MUD], P[i, P_V0])
            fn[k, i] = f
            ft[k, i] = t
            vrel[k, i] = vr


def observe(U: np.ndarray, psi: np.ndarray, psid: np.ndarray, args: tuple) -> dict[str, np.ndarray]:
    """Per sample and disc: radius ρ [m], wall force F_n [N], friction F_t [N] (along
    t̂), slip speed V_rel [m/s] and absolute spin Ψ̇+θ̇ [rad/s]."""
    P = args[0]
    ns, n = U.shape[0], P.shape[0]
    out = {k: np.empty((ns, n)) for k in ("rho", "fn", "ft", "vrel", "spin")}
    _observe(np.ascontiguousarray(U), np.ascontiguousarray(psi, dtype=float),
             np.ascontiguousarray(psid, dtype=float), P, out["rho"], out["fn"], out["ft"], out["vrel"], out["spin"])
    return out


def energy(U: np.ndarray, psi: np.ndarray, psid: np.ndarray, args: tuple) -> np.ndarray:
    """Mechanical energy E [J] per sample: kinetic (absolute) + lateral and torsional
    springs + wall spring ½ k_s max(ρ−δ, 0)²."""
    P, K, Kt = args[0], args[1], args[2]
    n = P.shape[0]
    U = np.atleast_2d(U)
    x, y, th = U[:, :n], U[:, n:2 * n], U[:, 2 * n:3 * n]
    vx, vy, w = U[:, 3 * n:4 * n], U[:, 4 * n:5 * n], U[:, 5 * n:6 * n]
    spin = psid[:, None] + w
    a = psi[:, None] + th + P[:, P_PHI]
    mt, mu, jt = P[:, P_MT], P[:, P_MU], P[:, P_JT]
    T = 0.5 * mt * (vx**2 + vy**2) + 0.5 * jt * spin**2 + mu * spin * (-vx * np.sin(a) + vy * np.cos(a))
    V = 0.5 * (np.einsum("ki,ij,kj->k", x, K, x) + np.einsum("ki,ij,kj->k", y, K, y)
               + np.einsum("ki,ij,kj->k", th, Kt, th))
    rho = np.hypot(x, y)
    pen = np.where(P[:, P_ON] > 0, np.maximum(rho - P[:, P_DELTA], 0.0), 0.0)
    Vc = 0.5 * P[:, P_KS] * pen**2
    return T.sum(axis=1) + V + Vc.sum(axis=1)
