"""Quantities derived from sampled states: wall forces, slip, spin, energy.

The forces are evaluated with the compiled contact laws of :mod:`drillwhirl.contact.laws`,
the functions the right-hand side (:func:`drillwhirl.model.dynamics.rhs`) and its
Jacobian call -- there is no copy of a law here:

* F_n is :func:`~drillwhirl.contact.laws.normal_force`, the physical (clipped) law of ρ
  and ρ̇ alone, independent of the integrator's frozen contact mode.  The right-hand
  side applies its unclipped branch :func:`~drillwhirl.contact.laws.pushing_normal_force`
  while a disc's mode is frozen to pushing, and 0 otherwise; the two agree wherever the
  frozen mode matches the sign of the switching function
  (:func:`~drillwhirl.contact.laws.contact_switch`), which the kernels maintain between
  located crossings.  Within the location tolerance of a crossing they can differ.
* F_t is :func:`~drillwhirl.contact.laws.friction_force` of that F_n.  What this module
  computes itself is only the kinematics, with its own rounding: the normalised slip is
  V_rel/V_0 here (a division) and V_rel·(1/V_0) in the right-hand side (the precomputed
  inverse); ρ̇ is (x ẋ + y ẏ)/ρ here and (x/ρ) ẋ + (y/ρ) ẏ there, V_rel likewise.  So
  away from crossings a diagnostic differs from the force the integrator applied in the
  last bits only.
"""
from __future__ import annotations

import math

import numpy as np
from .._jit import njit

from ..contact.laws import friction_force, normal_force
from .layout import KernelArgs, split_state, state_offsets


@njit(cache=True)
def _observe(U, psi, psid, tab, rho, fn, ft, vrel, spin):
    ns = U.shape[0]
    n = tab.size
    o = state_offsets(n)
    for k in range(ns):
        for i in range(n):
            x = U[k, o.x + i]
            y = U[k, o.y + i]
            vx = U[k, o.vx + i]
            vy = U[k, o.vy + i]
            w = U[k, o.theta_rate + i]
            r = math.sqrt(x * x + y * y)
            om = psid[k] + w
            rho[k, i] = r
            spin[k, i] = om
            f = 0.0
            vr = om * tab[i].radius
            if r > 1e-300:
                vr += (x * vy - y * vx) / r
            t = 0.0
            if tab[i].contact_on > 0.0 and r > tab[i].clearance:
                rd = (x * vx + y * vy) / r
                f = normal_force(r - tab[i].clearance, rd, tab[i].contact_stiffness, tab[i].contact_damping)
                t = friction_force(vr / tab[i].slip_velocity, f, tab[i].friction)
            fn[k, i] = f
            ft[k, i] = t
            vrel[k, i] = vr


def observe(U: np.ndarray, psi: np.ndarray, psid: np.ndarray, args: KernelArgs) -> dict[str, np.ndarray]:
    """Per sample and disc: radius ρ [m], wall force F_n [N], friction F_t [N] (along
    t̂), slip speed V_rel [m/s] and absolute spin Ψ̇+θ̇ [rad/s]."""
    tab = args.table
    ns, n = U.shape[0], tab.size
    out = {k: np.empty((ns, n)) for k in ("rho", "fn", "ft", "vrel", "spin")}
    _observe(np.ascontiguousarray(U), np.ascontiguousarray(psi, dtype=float),
             np.ascontiguousarray(psid, dtype=float), tab, out["rho"], out["fn"], out["ft"], out["vrel"], out["spin"])
    return out


def energy(U: np.ndarray, psi: np.ndarray, psid: np.ndarray, args: KernelArgs) -> np.ndarray:
    """Mechanical energy E [J] per sample: kinetic (absolute) + lateral and torsional
    springs + wall spring ½ k_s max(ρ−δ, 0)² + the potential −F·r of the constant lateral
    forces (gravity in an inclined hole)."""
    tab, K, Kt = args.table, args.lateral_stiffness, args.torsional_stiffness
    p = split_state(np.atleast_2d(U))
    x, y, th, vx, vy, w = p.x, p.y, p.theta, p.vx, p.vy, p.theta_rate
    spin = psid[:, None] + w
    a = psi[:, None] + th + tab.phase
    mt, ub, jt = tab.lateral_mass, tab.unbalance, tab.torsional_inertia
    T = 0.5 * mt * (vx**2 + vy**2) + 0.5 * jt * spin**2 + ub * spin * (-vx * np.sin(a) + vy * np.cos(a))
    V = 0.5 * (np.einsum("ki,ij,kj->k", x, K, x) + np.einsum("ki,ij,kj->k", y, K, y)
               + np.einsum("ki,ij,kj->k", th, Kt, th))
    rho = np.hypot(x, y)
    pen = np.where(tab.contact_on > 0, np.maximum(rho - tab.clearance, 0.0), 0.0)
    Vc = 0.5 * tab.contact_stiffness * pen**2
    Vg = -(x * tab.force_x + y * tab.force_y).sum(axis=1)
    return T.sum(axis=1) + V + Vc.sum(axis=1) + Vg
