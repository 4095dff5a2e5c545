"""Stability and first-order forced response of a whirl equilibrium.

An equilibrium q₀ of the ω-frame (rolling backward whirl without unbalance) is
linearised, q = q₀ + q₁: q̇₁ = A q₁ + Re(G e^{iνt}) with A the 6N×6N Jacobian (central
differences of :func:`drillwhirl.theory.frame.rotating_rhs`, frozen contact mode) and G
the first harmonic of the periodic forcing that the equilibrium leaves out — the
unbalance, seen at the rate ν = Ω − ω, and a constant lateral force, at ν = −ω.

* **Stability**: the eigenvalues of A.  A whirl on a circle is a relative equilibrium:
  rotating it gives another one, so A has the eigenvalue 0 with the eigenvector
  v₀ = (−w_y, w_x, 0, −ẇ_y, ẇ_x, 0) (an infinitesimal rotation).  By Brauer's theorem
  A − s v₀v₀ᵀ/|v₀|² has the same eigenvalues with that one moved to −s; s beyond the
  Gershgorin radius keeps it out of the way, exactly, even at a fold where a second
  eigenvalue crosses zero.
* **Forced response**: Q = (iν − A)⁻¹ G, and the amplitudes of the normal force and the
  slip it causes, |∂F_n/∂q · Q| and |∂V/∂q · Q| [N, m/s].
"""
from __future__ import annotations

import numpy as np

from .frame import first_harmonic, jacobian, rotating_rhs, state_scale
from .params import ChainArrays


def stability_and_modulation(pa: ChainArrays, p0: ChainArrays, q, om_w, om_d, contact):
    """Stability and first-order forced response of equilibria of the ω-frame.

    Parameters
    ----------
    pa, p0 : ChainArrays
        The chains with their unbalance and lateral force, and without them.
    q : ndarray (B, 6N)
        Equilibrium states (rotating frame) of ``p0``.
    om_w, om_d : ndarray (B,)
        Whirl (frame) rate and drive speed [rad/s].
    contact : ndarray (B, N) bool
        Contact mode.

    Returns
    -------
    max_real_eig : (B,) [1/s]
        Largest real part of the 6N×6N Jacobian's eigenvalues, the rotational-symmetry
        zero deflated.
    fn_modulation, slip_modulation : (B, N) [N], [m/s]
        |∂F_n/∂q·Q| and |∂V_rel/∂q·Q| summed over the unbalance (rate Ω − ω) and the
        lateral force (rate −ω), with (iν − A) Q = G the first-order response to the
        first harmonic G of the forcing (DFT of f(t; μ, F) − f(t; 0, 0) over a period).
    """
    n = p0.n
    sc = state_scale(p0, om_w)
    m = 6 * n

    def f_all(qq):                     # state derivative, F_n and V_rel in one evaluation
        dq, pt = rotating_rhs(p0, qq, om_w, om_d, 0.0, contact, parts=True)
        return np.concatenate([dq, pt["fn"], pt["vrel"]], axis=1)
    Jall = jacobian(f_all, q, sc)
    A, Jfv = Jall[:, :m], Jall[:, m:]
    f = lambda qq: rotating_rhs(p0, qq, om_w, om_d, 0.0, contact)
    # deflate the zero eigenvalue of the rotational symmetry (eigenvector v0: an
    # infinitesimal rotation of the state) by Brauer's theorem: A - s v0 v0^T/|v0|^2 has
    # the eigenvalues of A with that one moved from 0 to -s, the others unchanged
    v0 = np.concatenate([-q[:, n:2 * n], q[:, :n], np.zeros_like(q[:, :n]),
                         -q[:, 4 * n:5 * n], q[:, 3 * n:4 * n], np.zeros_like(q[:, :n])], axis=1)
    shift = 1.0 + np.abs(A).sum(axis=2).max(axis=1)          # beyond every eigenvalue (Gershgorin)
    Ad = A - shift[:, None, None] * v0[:, :, None] * v0[:, None, :] / np.einsum("bi,bi->b", v0, v0)[:, None, None]
    maxre = np.linalg.eigvals(Ad).real.max(axis=1)
    # first-order response to the unbalance (rate Ω − ω) and the lateral force (rate −ω)
    base = f(q)
    mod = np.zeros((q.shape[0], n))
    vmod = np.zeros((q.shape[0], n))
    eye = np.eye(6 * n)
    for kind, rate in (("unbalance", om_d - om_w), ("lateral", -om_w)):
        if kind == "unbalance":
            if not np.any(pa.mu):
                continue
            pk = pa.without_lateral_force()
        else:
            if not np.any(pa.F):
                continue
            pk = pa.without_unbalance()
        G = first_harmonic(lambda t: rotating_rhs(pk, q, om_w, om_d, t, contact) - base, rate)
        Q = np.linalg.solve(1j * rate[:, None, None] * eye - A, G[..., None])[..., 0]
        d = np.abs(np.einsum("bij,bj->bi", Jfv, Q))
        mod += d[:, :n]
        vmod += d[:, n:]
    return maxre, mod, vmod
