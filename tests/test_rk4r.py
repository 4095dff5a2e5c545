"""``rk4r``: RK4 with regime-aware steps (the model's ``step_limit``).

Its own tests, with the regime steps really taken (the event memory shortened so that
the runs below spend most of their time on long steps):

* declared order 4 on the smooth rolling problem of ``test_core_integrators`` (steps of
  16 dt, the cap, over a factor 8 in dt);
* energy conserved through impacts to order 4 with every damper, friction and drive off;
* friction power ≤ 0 at every sample;
* frame invariance (the step rule sees ρ, ρ̇, F_n and the spin only);
* the rolling relation whirl = −(R/δ)·spin;
* it takes fewer steps than rk4 in free flight and sustained contact, and the base step
  after every located event.
"""
from __future__ import annotations

import math

import numpy as np

from drillwhirl.integrate.solver import SolverOptions, solve
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.initial import initial_state
from drillwhirl.model.layout import split_state
from drillwhirl.model.observe import energy, observe
from drillwhirl.model.stability import auto_time_step

MEMORY = 0.2


def _problem(chain, f_hz, psi0=0.0, alpha=0.0, memory=MEMORY):
    prob = dyn.make_problem(chain, 1.0)
    dyn.set_drive(prob.args, 0.0, psi0, 2 * math.pi * f_hz, alpha)
    prob.args.steps.memory[0] = memory
    return prob


def _slope(dts, errs):
    return float(np.polyfit(np.log(dts), np.log(errs), 1)[0])


def test_declared_order_on_smooth_contact(paper_chain):
    from test_core_integrators import ALPHA, F_HZ, T, disc_error, rolling_start   # the order test's problem

    chain = paper_chain.with_contact(damping=0.0)
    u0 = rolling_start(chain)
    prob = _problem(chain, F_HZ, alpha=ALPHA, memory=0.0)
    ref = solve(prob, 0.0, u0, T, 10.0, SolverOptions("dopri5", rtol=1e-13, atol=1e-13))
    dts = (4e-4, 2e-4, 1e-4, 5e-5)
    errs = []
    for dt in dts:
        prob.args.steps.last_event[0] = -1e9
        tr = solve(prob, 0.0, u0, T, 10.0, SolverOptions("rk4r", dt=dt))
        assert tr.status == 0 and tr.stats["located_events"] == 0
        # the regime steps are taken: 16 dt each (the cap), not dt
        assert tr.stats["accepted_steps"] <= 1.1 * T / (16 * dt)
        errs.append(disc_error(tr.u, ref.u))
    p = _slope(dts, errs)
    assert 3.7 <= p <= 4.8, (p, errs)


def _thrown():
    from test_core_energy import thrown_state

    return thrown_state()


def test_energy_conserved_through_impacts_to_order_4(conservative_chain):
    dts = (4e-4, 2.8e-4, 2e-4, 1.4e-4)
    errs, steps = [], []
    for dt in dts:
        prob = _problem(conservative_chain, 0.2, psi0=0.3)
        u0 = _thrown()
        tr = solve(prob, 0.0, u0, 20.0, 100.0, SolverOptions("rk4r", dt=dt))
        assert tr.status == 0 and tr.stats["located_events"] >= 50
        t = np.concatenate([[0.0], tr.t])
        U = np.vstack([u0, tr.u])
        E = energy(U, 0.3 + 2 * math.pi * 0.2 * t, np.full(t.size, 2 * math.pi * 0.2), prob.args)
        errs.append(np.abs(E - E[0]).max() / E[0])
        steps.append(tr.stats["accepted_steps"] * dt / 20.0)     # steps against rk4's
    assert max(steps) < 0.85, steps                  # long steps between the impacts
    p = _slope(dts, errs)
    assert 3.5 <= p <= 5.5, (p, errs)


def test_friction_power_never_positive_and_rolling_relation(paper_chain):
    f = 0.3
    prob = _problem(paper_chain, f)
    u0 = initial_state(paper_chain, f, "backward-whirl")
    dt = auto_time_step(paper_chain, f)
    tr = solve(prob, 0.0, u0, 100.0, 20.0, SolverOptions("rk4r", dt=dt))
    assert tr.status == 0
    assert tr.stats["accepted_steps"] < 0.7 * 100.0 / dt          # sustained contact: long steps
    assert_dissipative_rolling(paper_chain, prob, tr, f)


def assert_dissipative_rolling(chain, prob, tr, f):
    """Friction power ≤ 0 at every sample, W_f never increasing, and the rolling relation
    whirl = −(R/ρ)·spin (within 1 %, the slip of order V_0) over the second half of ``tr``
    (rolling backward whirl at the constant drive speed ``f``)."""
    psid = np.full(tr.t.size, 2 * math.pi * f)
    obs = observe(tr.u, 2 * math.pi * f * tr.t, psid, prob.args)
    assert np.all(obs["ft"] * obs["vrel"] <= 0.0)
    assert np.all(np.diff(split_state(tr.u).friction_work) <= 0.0)
    k = tr.t > tr.t[-1] / 2
    q = split_state(tr.u[k])
    R, d = chain.radius[0], chain.clearance[0]
    for i in range(chain.n):
        ang = np.unwrap(np.arctan2(q.y[:, i], q.x[:, i]))
        whirl = (ang[-1] - ang[0]) / (tr.t[k][-1] - tr.t[k][0])
        spin = obs["spin"][k, i].mean()
        rho = obs["rho"][k, i].mean()
        assert abs(whirl / (-(R / rho) * spin) - 1) < 0.01        # rolling with a slip of order V_0
        assert abs(whirl / (-(R / d) * spin) - 1) < 0.02


def test_frame_invariance(paper_chain):
    from test_core_frame import start

    chain = paper_chain.with_(phase=np.array([0.0, 1.1]))
    u0 = start()
    f = 0.2

    def run(ch, u, dt):
        prob = _problem(ch, f)
        tr = solve(prob, 0.0, u, 20.0, 20.0, SolverOptions("rk4r", dt=dt))
        assert tr.status == 0
        return tr

    assert_frame_invariant(run, chain, u0, 1e-3)


def assert_frame_invariant(run, chain, u0, dt):
    """``run(chain, u0, dt)`` started rotated by β (state and unbalance phases) is the
    rotated run, to within the difference between ``dt`` and ``dt/2``, per part."""
    from test_core_frame import parts, rotate

    ref = run(chain, u0, dt)
    err_est = np.abs(run(chain, u0, dt / 2).u - ref.u)
    for beta in (0.7, -2.3):
        rot = run(chain.with_(phase=chain.phase + beta), rotate(u0, beta), dt)
        d = np.abs(rotate(ref.u, beta) - rot.u)
        for names in (("x", "y"), ("theta",), ("vx", "vy", "theta_rate")):
            assert parts(d, *names).max() <= parts(err_est, *names).max()


def test_base_step_after_every_event(paper_chain):
    """Within the memory after a located crossing rk4r takes rk4's step: on a bouncing
    run with a long memory it is rk4 (same step count, same result to the last bits of
    the landed events)."""
    f = 0.2
    u0 = _thrown()
    a = _problem(paper_chain, f, memory=1e9)
    b = _problem(paper_chain, f)
    ta = solve(a, 0.0, u0, 20.0, 20.0, SolverOptions("rk4r", dt=1e-3))
    tb = solve(b, 0.0, u0, 20.0, 20.0, SolverOptions("rk4", dt=1e-3))
    assert ta.stats["accepted_steps"] == tb.stats["accepted_steps"]
    np.testing.assert_array_equal(ta.u, tb.u)
