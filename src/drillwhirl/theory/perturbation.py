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
  slip it causes, |∂F_n/∂q · Q| and |∂V/∂q · Q| [N, m/s].  When the slip swing exceeds
  V_0 the tanh law is out of its linear range; the response is then taken with
  saturated friction (the describing-function limit: the friction force keeps its
  steady level and loses its slope in V), which removes the friction's rolling
  constraint and with it the rolling-torsion resonance it creates.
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
    saturated : (B,) bool
        Where the slip swing of that response exceeds V_0 at a disc on the wall; there
        the response is recomputed with saturated friction (tanh frozen at its steady
        value, no slope in V: the large-amplitude limit of the tanh law) and the
        modulations above are that response's.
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
    # first-order response to the unbalance (rate Ω − ω) and the lateral force (rate −ω),
    # with the tanh slope (small slip swings) and with saturated friction (large ones)
    base = f(q)
    pt0 = rotating_rhs(p0, q, om_w, om_d, 0.0, contact, parts=True)[1]
    level = np.tanh(pt0["vrel"] / p0.V0[:, None])

    def f_sat(qq):
        dq, pt = rotating_rhs(p0, qq, om_w, om_d, 0.0, contact, parts=True, friction_level=level)
        return np.concatenate([dq, pt["fn"], pt["vrel"]], axis=1)

    forcing = []
    for kind, rate in (("unbalance", om_d - om_w), ("lateral", -om_w)):
        if kind == "unbalance" and np.any(pa.mu):
            pk = pa.without_lateral_force()
        elif kind == "lateral" and np.any(pa.F):
            pk = pa.without_unbalance()
        else:
            continue
        G = first_harmonic(lambda t: rotating_rhs(pk, q, om_w, om_d, t, contact) - base, rate)
        forcing.append((rate, G))
    B = q.shape[0]
    eye = np.eye(m)

    def response(Amat, Jmat):
        fn_amp, v_amp = np.zeros((B, n)), np.zeros((B, n))
        for rate, G in forcing:
            Q = np.linalg.solve(1j * rate[:, None, None] * eye - Amat, G[..., None])[..., 0]
            d = np.abs(np.einsum("bij,bj->bi", Jmat, Q))
            fn_amp += d[:, :n]
            v_amp += d[:, n:]
        return fn_amp, v_amp

    mod, vmod = response(A, Jfv)
    sat = np.any(contact & (vmod > p0.V0[:, None]), axis=1)
    if forcing and sat.any():
        # the slip swing leaves the linear range of tanh: friction acts as saturated
        # Coulomb friction (no slope in V), the describing-function limit
        k = np.flatnonzero(sat)
        sub = p0.take(k)
        lv = level[k]

        def f_sat_k(qq):
            dq, pt = rotating_rhs(sub, qq, om_w[k], om_d[k], 0.0, contact[k], parts=True, friction_level=lv)
            return np.concatenate([dq, pt["fn"], pt["vrel"]], axis=1)
        Js = jacobian(f_sat_k, q[k], sc[k])
        keep = forcing
        forcing = [(rate[k], G[k]) for rate, G in keep]
        B = k.size
        ms, vs = response(Js[:, :m], Js[:, m:])
        mod[k], vmod[k] = ms, vs
        forcing = keep
    return maxre, mod, vmod, sat
