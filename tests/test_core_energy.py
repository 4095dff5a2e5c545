"""Energy through wall contact: conservation, the work balance, and friction dissipation.

E = kinetic (absolute) + lateral and torsional springs + wall spring ½ k_s max(ρ−δ, 0)².
The state carries W_f (friction work) and W_o (work of all other non-conservative forces
and of the drive), and the ODE satisfies E(t) − E(0) = W_f + W_o identically, so any
residual is integration error.

Conservative setup: torsional springs to the drive set to 0 (the drive then does no work:
its power is Ψ̇ Σ_i (K_t θ)_i and the rows of a chain matrix without ground springs sum to
0), c = c_t = c_s = 0, μ_d = 0.  The discs are thrown at the wall and bounce ~80 times in
20 s (impact time π√(M̃/k_s) ≈ 10 ms, wall mode ω_c ≈ 309 rad/s, so dt = 1e-4 … 4e-4 s
gives h ω_c = 0.03 … 0.12, the asymptotic range of RK4).

Expected rate.  RK4 is 4th order; on the linear pieces of the motion (the wall spring, the
lateral springs) its energy error is even one order higher, because its amplification
factor on the imaginary axis is |R(iz)|² = 1 − z⁶/72 + …, i.e. an energy error O(h⁶) per
step, O(h⁵) over a fixed time.  The mix gives a slope between 4 and 5.  Without located
contact events the wall kink alone would give O(h²)–O(h³) (the solution's second
derivative jumps at onset), so a fitted slope ≥ 3.5 shows the events are handled.  Upper
bound 5.5: the fit over 5 steps (factor 4 in dt) has an uncertainty of about ±0.3.
"""
import math

import numpy as np

from drillwhirl.integrate.solver import SolverOptions, solve
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.layout import split_state
from drillwhirl.model.observe import energy, observe

DTS = (4e-4, 2.8e-4, 2e-4, 1.4e-4, 1e-4)
F0_HZ = 0.2
PSI0 = 0.3


def thrown_state():
    """Both discs thrown from the centre (disc 1 at (5, 4) cm/s, disc 2 at (−2, 3) cm/s)
    and a relative spin on disc 1 (excites the torsional coupling)."""
    u = np.zeros(dyn.state_size(2))
    p = split_state(u)
    p.vx[:] = 0.05, -0.02         # ẋ1, ẋ2
    p.vy[:] = 0.04, 0.03          # ẏ1, ẏ2
    p.theta_rate[0] = 0.3         # θ̇1
    return u


def run(chain, dt, T, alpha=0.0, samples_per_s=100.0, method="rk4"):
    omega0 = 2 * math.pi * F0_HZ
    prob = dyn.make_problem(chain, 1.0)
    dyn.set_drive(prob.args, 0.0, PSI0, omega0, alpha)
    u0 = thrown_state()
    opts = SolverOptions(method, dt=dt) if method == "rk4" else SolverOptions(method, rtol=1e-10, atol=1e-10)
    tr = solve(prob, 0.0, u0, T, samples_per_s, opts)
    assert tr.status == 0
    t = np.concatenate([[0.0], tr.t])
    U = np.vstack([u0, tr.u])
    psi = PSI0 + omega0 * t + 0.5 * alpha * t**2
    psid = omega0 + alpha * t
    E = energy(U, psi, psid, prob.args)
    return tr, t, U, psi, psid, E, prob


def slope(dts, errs):
    return float(np.polyfit(np.log(dts), np.log(errs), 1)[0])


def test_energy_conserved_through_impacts_at_rk4_rate(conservative_chain):
    errs = []
    for dt in DTS:
        tr, t, U, psi, psid, E, prob = run(conservative_chain, dt, 20.0)
        errs.append(np.abs(E - E[0]).max() / E[0])
        obs = observe(U, psi, psid, prob.args)
        assert tr.stats["located_events"] >= 50          # the discs really bounce
        assert (obs["fn"] > 0).mean() > 0.01
        # nothing non-conservative acted: the work accumulators stay at round-off (a wall
        # force held to its branch up to a located crossing may leave ~1e-12 of E there)
        W = split_state(U)
        assert max(np.abs(W.friction_work).max(), np.abs(W.other_work).max()) <= 1e-9 * E[0]
    p = slope(DTS, errs)
    assert 3.5 <= p <= 5.5, (p, errs)
    assert errs[-1] < 1e-7


def test_energy_balance_with_damping_friction_and_drive(paper_chain):
    """Everything on except the wall dashpot: lateral and torsional damping, μ_d = 0.3,
    the drive spring k_t1 and a ramp Ψ̈ ≠ 0 (exercises the (J + m e²) Ψ̈ terms of the
    erratum to Eq. 11).  E(t) − E(0) − (W_f + W_o) must vanish at the integrator's rate.
    The friction regularisation tanh(V_rel/V_0) is smooth; the wall force with c_s = 0 is
    continuous (kink at onset), so the located events keep the order (≥ 3.5, see the
    module docstring)."""
    chain = paper_chain.with_contact(damping=0.0)
    alpha = 2 * math.pi * 0.01
    res, work = [], []
    for dt in (4e-4, 2e-4, 1e-4):
        tr, t, U, psi, psid, E, prob = run(chain, dt, 30.0, alpha=alpha)
        W = split_state(U)
        r = E - E[0] - (W.friction_work + W.other_work)
        res.append(np.abs(r).max())
        work.append(abs(W.friction_work[-1]) + abs(W.other_work[-1]))
        assert tr.stats["located_events"] > 100
    assert work[-1] > 0.5 * E[0]            # the balance is not trivially small
    assert W.friction_work[-1] < 0          # friction removed energy
    p = slope((4e-4, 2e-4, 1e-4), res)
    assert p >= 3.5, (p, res)
    assert res[-1] < 1e-7 * work[-1]


def test_energy_balance_with_wall_dashpot_closes(paper_chain):
    """The paper's wall (c_s = 0.1 N s/m): the balance closes to 1e-4 of the work done
    at dt = 2e-4 s (its convergence rate is tested below)."""
    alpha = 2 * math.pi * 0.01
    tr, t, U, psi, psid, E, prob = run(paper_chain, 2e-4, 30.0, alpha=alpha)
    W = split_state(U)
    r = E - E[0] - (W.friction_work + W.other_work)
    work = abs(W.friction_work[-1]) + abs(W.other_work[-1])
    assert np.abs(r).max() < 1e-4 * work
    # an accurate adaptive run closes it much better (same identity, smaller error)
    tr, t, U, psi, psid, E, prob = run(paper_chain, None, 30.0, alpha=alpha, method="dopri5")
    W = split_state(U)
    r = E - E[0] - (W.friction_work + W.other_work)
    assert np.abs(r).max() < 1e-5 * work


def test_energy_balance_with_wall_dashpot_keeps_rk4_order(paper_chain):
    """With the wall dashpot the physical force jumps by c_s·ρ̇ at onset; the contact
    mode is frozen within each step and switched at the located crossing, so RK4 keeps
    its order through ~2200 impacts (slope of the balance residual ≥ 3.5)."""
    alpha = 2 * math.pi * 0.01
    res = []
    for dt in (4e-4, 2e-4, 1e-4):
        tr, t, U, psi, psid, E, prob = run(paper_chain, dt, 30.0, alpha=alpha)
        W = split_state(U)
        res.append(np.abs(E - E[0] - (W.friction_work + W.other_work)).max())
    assert slope((4e-4, 2e-4, 1e-4), res) >= 3.5, res


# ----------------------------------------------------------------------------- friction
def slip_speed(U, psid, radius):
    """V_rel of each disc recomputed here from the state, independently of ``observe``:
    the contact point moves with the spin, (Ψ̇ + θ̇) R, plus the tangential speed of the
    centre, (x ẏ − y ẋ)/ρ (PHYSICS.md, Eq. 13 corrected)."""
    s = split_state(U)
    rho = np.hypot(s.x, s.y)
    orbit = np.where(rho > 0, (s.x * s.vy - s.y * s.vx) / np.where(rho > 0, rho, 1.0), 0.0)
    return (psid[:, None] + s.theta_rate) * radius + orbit


def test_friction_power_never_positive(paper_chain):
    """F_t·V_rel ≤ 0 at every output sample of a contact run with the full paper wall, with
    V_rel recomputed in this test from the state (not taken from ``observe``); the friction
    work W_f carried by the state never increases and equals the integral of that power
    (trapezoid over 1 ms samples); in sliding (|V_rel| > 3 V_0) the friction is Coulomb:
    opposite to the slip with |F_t| = μ_d tanh(|V_rel|/V_0) F_n."""
    tr, t, U, psi, psid, E, prob = run(paper_chain, 2e-4, 30.0, alpha=2 * math.pi * 0.01, samples_per_s=1000.0)
    obs = observe(U, psi, psid, prob.args)
    fn, ft = obs["fn"], obs["ft"]
    vrel = slip_speed(U, psid, np.asarray(paper_chain.radius, float))
    np.testing.assert_allclose(obs["vrel"], vrel, rtol=1e-9, atol=1e-15)   # observe agrees with the formula
    contact = fn > 0
    assert contact.mean() > 0.1 and np.abs(ft).max() > 0
    assert np.all(ft * vrel <= 1e-12 * np.abs(ft) * paper_chain.contact.slip_velocity)
    wf = split_state(U).friction_work
    assert np.all(np.diff(wf) <= 0.0)
    power = (ft * vrel).sum(axis=1)
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    np.testing.assert_allclose(wf - wf[0], work, rtol=0, atol=2e-3 * abs(wf[-1] - wf[0]))
    mu, v0 = paper_chain.contact.friction, paper_chain.contact.slip_velocity
    sliding = contact & (np.abs(vrel) > 3 * v0)
    assert sliding.sum() >= 20
    assert np.all(np.sign(ft[sliding]) == -np.sign(vrel[sliding]))
    np.testing.assert_allclose(np.abs(ft[sliding]), mu * np.tanh(np.abs(vrel[sliding]) / v0) * fn[sliding], rtol=1e-9)
    # the wall only pushes
    assert np.all(fn >= 0)


def test_friction_brakes_the_spin_and_kicks_the_orbit_backward(paper_chain):
    """A spinning disc thrown radially at the wall: at the impact the contact point slips
    forward (V_rel = ΩR > 0), so friction — opposing the slip — brakes the spin (moment
    R·F_t < 0) and pushes the centre along −t̂: the orbit's angular momentum x ẏ − y ẋ
    becomes negative, the seed of backward whirl.  Free spin (no torsional springs, no
    damping, no unbalance), so friction is the only non-conservative force and
    E(t) − E(0) = W_f to integrator accuracy (RK4 at dt = 1e-4 s: ≲1e-9 relative, see above)."""
    chain = paper_chain.with_(lateral_damping=np.zeros(2), torsional_damping=np.zeros(2), eccentricity=np.zeros(2),
                              torsional_stiffness=np.zeros((2, 2))).with_contact(damping=0.0)
    prob = dyn.make_problem(chain, 1.0)
    omega0 = 2 * math.pi * 0.5
    dyn.set_drive(prob.args, 0.0, 0.0, omega0, 0.0)
    u0 = np.zeros(dyn.state_size(2))
    split_state(u0).vx[0] = 0.05              # disc 1 thrown along +x; disc 2 at rest, centred
    tr = solve(prob, 0.0, u0, 1.0, 1000.0, SolverOptions("rk4", dt=1e-4))
    t = np.concatenate([[0.0], tr.t])
    U = np.vstack([u0, tr.u])
    psi, psid = omega0 * t, np.full(t.size, omega0)
    obs = observe(U, psi, psid, prob.args)
    hit = np.flatnonzero(obs["fn"][:, 0] > 0)
    assert hit.size > 0
    after = hit[-1] + 1
    p = split_state(U)
    spin = omega0 + p.theta_rate
    assert spin[after, 0] < omega0 - 1e-3          # braked during the impact
    assert spin[after, 1] == omega0                # the untouched disc keeps its spin
    L = p.x[:, 0] * p.vy[:, 0] - p.y[:, 0] * p.vx[:, 0]    # x1 ẏ1 − y1 ẋ1 (orbital angular momentum / M̃)
    assert np.abs(L[: hit[0]]).max() == 0.0
    assert L[after] < 0                            # backward
    assert p.friction_work[-1] < 0 and np.all(p.other_work == 0.0)
    E = energy(U, psi, psid, prob.args)
    np.testing.assert_allclose(E - E[0], p.friction_work, rtol=0, atol=1e-9 * E[0])
