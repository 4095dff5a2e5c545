"""Theory, wall-free limit: the equations in rotating frames, the forced response, the
contact onset and the transient from rest.

Tolerances come from the method: round-off for identities (1e-12 relative), the Newton
and brentq tolerances for roots, and for a simulated steady amplitude the bound on what
is left of the start-up transient at the start of the compared window,
Σ_k |a_k v_k| e^{Re λ_k t} (the free phasors of the start from rest), plus the
integrator's error (RK4 at the automatic step, < 1e-6 of the amplitude).
"""
import math

import numpy as np
import pytest

from drillwhirl.errors import InputError
from drillwhirl.integrate.solver import SolverOptions
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.stability import auto_time_step
from drillwhirl.sweep.programme import hold
from drillwhirl import RunOptions, run_programme
from drillwhirl.theory.frame import rotating_rhs
from drillwhirl.theory.linear import (_free_parts, contact_intervals_hz, forward_contact_onset_hz, steady_response,
                                      transient_reaches)
from drillwhirl.theory.params import lateral_force_array, stack, static_offset

TWO_PI = 2 * math.pi


def test_rotating_rhs_is_the_model(paper_chain):
    """In the inertial frame (ϖ = 0) the theory's equations are the compiled model's
    right-hand side, to round-off, with and without contact; in a frame rotating at ϖ
    they are its transform (ẅ = e^{−iϖt} z̈ − 2iϖẇ + ϖ²w)."""
    ch = paper_chain.with_(phase=np.array([0.3, 1.1]))
    n = ch.n
    rng = np.random.default_rng(0)
    p = stack(ch)
    for _ in range(6):
        u = np.zeros(6 * n + 2)
        u[:2 * n] = rng.normal(0, 0.008, 2 * n)
        u[2 * n:6 * n] = rng.normal(0, 0.05, 4 * n)
        om, t = 0.9, rng.uniform(0, 10)
        args = dyn.pack(ch)
        dyn.set_drive(args, 0.0, 0.0, om, 0.0)
        on = np.hypot(u[:n], u[n:2 * n]) > ch.clearance
        args[4][:] = on
        du = np.zeros_like(u)
        dyn.rhs(t, u, args, du)
        dq = rotating_rhs(p, u[None, :6 * n], 0.0, om, t, contact=on[None])[0]
        assert np.max(np.abs(dq - du[:6 * n])) <= 1e-12 * np.max(np.abs(du[:6 * n]))
        # the same state seen from a frame at ϖ: w = e^{-iϖt} z, ẇ = e^{-iϖt} ż - iϖ w
        w_f = -1.7
        e = np.exp(-1j * w_f * t)
        z, zd = u[:n] + 1j * u[n:2 * n], u[3 * n:4 * n] + 1j * u[4 * n:5 * n]
        w, wd = e * z, e * zd - 1j * w_f * e * z
        q = np.concatenate([w.real, w.imag, u[2 * n:3 * n], wd.real, wd.imag, u[5 * n:6 * n]])
        dr = rotating_rhs(p, q[None], w_f, om, t, contact=on[None])[0]
        zdd = du[3 * n:4 * n] + 1j * du[4 * n:5 * n]
        wdd = e * zdd - 2j * w_f * wd + w_f ** 2 * w
        np.testing.assert_allclose(dr[3 * n:4 * n] + 1j * dr[4 * n:5 * n], wdd, rtol=0, atol=1e-12 * np.abs(zdd).max())


def test_linear_limit_matches_simulation(paper_chain):
    """Wall off: the steady orbit radius of every disc in a constant-speed run equals the
    closed-form |Z| (below, near and above the first resonance), within the bound on the
    start-up transient left at the start of the compared window."""
    ch = paper_chain.with_contact(enabled=False)
    p = stack(ch)
    for f in (0.10, 0.15, 0.25):
        T, window = 1000.0, 100.0
        opts = RunOptions(solver=SolverOptions("rk4", dt=auto_time_step(ch, f)), save_samples_per_s=2.0)
        ds = run_programme(ch, hold(f, T), opts)
        keep = ds.time.values >= T - window
        rho = ds.rho_over_clearance.values[keep] * ch.clearance
        om = np.array([TWO_PI * f])
        Z, *_ = steady_response(p, om)
        Zs, zs, z0, lam, amp = _free_parts(p, om, None)
        left = (np.abs(amp[0]) * np.exp(lam[0].real * (T - window))[None, :]).sum(axis=1)
        tol = left + 1e-6 * np.abs(Z[0])
        assert np.all(np.abs(rho.max(axis=0) - np.abs(Z[0])) <= tol), (f, rho.max(axis=0), np.abs(Z[0]), tol)
        assert np.all(np.abs(rho.min(axis=0) - np.abs(Z[0])) <= tol), (f, rho.min(axis=0), np.abs(Z[0]), tol)


def test_onset_is_where_the_orbit_reaches_the_clearance(paper_chain, paper_case):
    """The onset root satisfies |Z| = δ to brentq's tolerance, the orbit is inside just
    below it, and it moves with the unbalance the way |Z| ∝ m e says (a larger unbalance
    reaches the wall earlier, below the resonance)."""
    on = forward_contact_onset_hz(paper_chain, 0.01, 0.4)
    p = stack(paper_chain)
    for i, f in enumerate(on):
        r = np.abs(steady_response(p, np.array([TWO_PI * f]))[0][0, i])
        assert r == pytest.approx(paper_chain.clearance[i], rel=1e-9)
        below = np.abs(steady_response(p, np.array([TWO_PI * f * (1 - 1e-6)]))[0][0, i])
        assert below < paper_chain.clearance[i]
    big = paper_chain.with_(eccentric_mass=2 * paper_chain.eccentric_mass)
    assert forward_contact_onset_hz(big, 0.01, 0.4)[0] < on[0]
    # above the resonance the orbit leaves the wall again (the interval closes)
    iv = contact_intervals_hz(paper_chain, 0.01, 0.4)
    assert len(iv[0]) == 1 and iv[0][0][1] > 0.155 > iv[0][0][0]
    # no contact below 0.1 Hz: onset None
    assert forward_contact_onset_hz(paper_chain, 0.01, 0.1) == [None, None]


def test_lateral_force_offsets_the_orbit(paper_chain):
    """A constant lateral force shifts the orbit statically by K⁻¹F and the onset falls:
    the orbit's largest radius is |z_s| + |Z|."""
    F = np.array([[0.004, 0.0], [0.004, 0.0]])
    p = stack(paper_chain, F)
    zs = static_offset(p)[0]
    np.testing.assert_allclose(paper_chain.lateral_stiffness @ zs, F[:, 0] + 1j * F[:, 1], rtol=1e-12)
    on0 = forward_contact_onset_hz(paper_chain, 0.01, 0.4)[0]
    on1 = forward_contact_onset_hz(paper_chain, 0.01, 0.4, lateral_force_n=F)[0]
    assert on1 < on0
    Z = steady_response(p, np.array([TWO_PI * on1]))[0][0]
    assert np.abs(zs[0]) + np.abs(Z[0]) == pytest.approx(paper_chain.clearance[0], rel=1e-9)
    with pytest.raises(InputError, match="lateral_force_n"):
        lateral_force_array([[1.0, 2.0, 3.0]], 2)
    with pytest.raises(InputError, match="lateral_force_n"):
        lateral_force_array([np.nan, 0.0], 2)


def test_transient_decision_is_exact(paper_chain):
    """transient_reaches decides 'reaches' just below the sampled peak and 'does not' just
    above it (the classifier can fail both ways), and its peak agrees with brute-force
    sampling of the closed-form solution to the stated sampling error (3.4 %)."""
    p = stack(paper_chain).take([0, 0, 0])
    om = TWO_PI * np.array([0.13, 0.21, 0.30])
    off = np.full((3, 2), 1e-4)
    _, peak = transient_reaches(p, om, None, 1000.0, off)
    yes, _ = transient_reaches(p, om, 0.999 * peak, 1000.0, off)
    no, _ = transient_reaches(p, om, 1.04 * peak, 1000.0, off)
    assert yes.all() and not no.any()
    Z, zs, z0, lam, amp = _free_parts(p, om, off)
    t = np.arange(0.0, 1000.0, 0.005)
    for b in range(3):
        z = Z[b][None] * np.exp(1j * om[b] * t)[:, None] + np.exp(np.outer(t, lam[b])) @ amp[b].T
        brute = np.abs(z).max(axis=0)
        assert np.all(peak[b] <= brute * (1 + 1e-9)) and np.all(peak[b] >= brute * (1 - 0.034))
