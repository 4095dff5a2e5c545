"""``rk4w``: ``rk4r`` plus Rosenbrock-W steps (ROS34PW2) in the contact frame.

Its own tests, with the W steps really taken (checked on the step counts: far fewer
steps than rk4's, and than rk4r's where the wall mode limits those):

* (declared order 3 on the smooth rolling problem, W steps taken: in
  ``test_core_integrators``, with every method; the event handling on a known crossing:
  ``test_integrate_internals``);
* energy conserved to order 3 with every damper, friction and drive off, through the
  impacts that start the contact;
* friction power ≤ 0 at every sample and the rolling relation whirl = −(R/ρ)·spin;
* frame invariance (the chart is polar: a rotated start gives the rotated run);
* no W step while the wall rings (a release is near): there it is ``rk4r``;
* without W steps allowed (a long event memory) it is ``rk4`` step for step.
"""
from __future__ import annotations

import math

import numpy as np

from test_rk4r import _problem, _slope, assert_dissipative_rolling, assert_frame_invariant

from drillwhirl.integrate.solver import SolverOptions, solve
from drillwhirl.model.initial import initial_state
from drillwhirl.model.layout import split_state
from drillwhirl.model.observe import energy
from drillwhirl.model.stability import auto_time_step


def _energy_error(prob, u0, tr, f, psi0):
    t = np.concatenate([[0.0], tr.t])
    U = np.vstack([u0, tr.u])
    E = energy(U, psi0 + 2 * math.pi * f * t, np.full(t.size, 2 * math.pi * f), prob.args)
    return np.abs(E - E[0]).max() / E[0]


def test_energy_conserved_through_impacts(conservative_chain):
    """Bouncing (every contact ends in a release: no W step is allowed while the wall
    rings), so the impacts are RK4's and E holds to order 4."""
    from test_core_integrators import thrown_state

    dts = (4e-4, 2.8e-4, 2e-4, 1.4e-4)
    errs = []
    for dt in dts:
        prob = _problem(conservative_chain, 0.2, psi0=0.3)
        u0 = thrown_state()
        tr = solve(prob, 0.0, u0, 20.0, 100.0, SolverOptions("rk4w", dt=dt))
        assert tr.status == 0 and tr.stats["located_events"] >= 50
        errs.append(_energy_error(prob, u0, tr, 0.2, 0.3))
    p = _slope(dts, errs)
    assert 3.5 <= p <= 5.5, (p, errs)


def _pressed(chain, f_hz: float, ringing: float) -> np.ndarray:
    """Both discs on the backward orbit of ``f_hz`` at the radius where the wall gives
    the centripetal force, moving outward so that the wall rings with ``ringing`` × the
    penetration (below rk4w's W_RINGING: the W steps are taken)."""
    u0 = initial_state(chain, f_hz, "backward-whirl")
    p = split_state(u0)
    d, mt = chain.clearance[0], chain.lateral_mass[0]
    vt = p.vy[0]
    fn = mt * vt**2 / d - chain.lateral_stiffness.sum(axis=1)[0] * d
    gap = fn / chain.contact.stiffness
    p.x[:] = d + gap
    p.vx[:] = ringing * gap * math.sqrt(chain.contact.stiffness / mt)
    return u0


def test_energy_conserved_in_sustained_contact_to_order_3(conservative_chain):
    """Conservative sustained contact (no friction: the disc slides round the wall,
    ringing on the undamped wall spring): W steps throughout after the event memory, and
    E holds to their order 3 as the step goes to 0."""
    from drillwhirl.model.chart import W_RINGING

    f = 0.3
    dts = (4e-5, 2e-5, 1e-5, 5e-6)
    errs = []
    for dt in dts:
        prob = _problem(conservative_chain, f, memory=0.0)
        u0 = _pressed(conservative_chain, f, 0.5 * W_RINGING)
        tr = solve(prob, 0.0, u0, 2.0, 10.0, SolverOptions("rk4w", dt=dt))
        assert tr.status == 0 and tr.stats["located_events"] == 0
        assert tr.stats["accepted_steps"] <= 1.2 * 2.0 / (16 * dt)       # W steps of 16 dt, not dt
        errs.append(_energy_error(prob, u0, tr, f, 0.0))
    p = _slope(dts, errs)
    assert 2.5 <= p <= 4.5, (p, errs)


def test_friction_power_never_positive_and_rolling_relation(paper_chain):
    f = 0.3
    prob = _problem(paper_chain, f)
    u0 = initial_state(paper_chain, f, "backward-whirl")
    dt = auto_time_step(paper_chain, f)
    tr = solve(prob, 0.0, u0, 100.0, 20.0, SolverOptions("rk4w", dt=dt))
    assert tr.status == 0
    assert tr.stats["accepted_steps"] < 0.1 * 100.0 / dt          # sustained contact: W steps
    assert_dissipative_rolling(paper_chain, prob, tr, f)


def test_frame_invariance(paper_chain):
    chain = paper_chain.with_(phase=np.array([0.0, 1.1]))
    f = 0.3
    u0 = initial_state(chain, f, "backward-whirl")

    def run(ch, u, dt):
        prob = _problem(ch, f)
        tr = solve(prob, 0.0, u, 20.0, 20.0, SolverOptions("rk4w", dt=dt))
        assert tr.status == 0 and tr.stats["accepted_steps"] < 0.2 * 20.0 / dt
        return tr

    assert_frame_invariant(run, chain, u0, auto_time_step(chain, f))


def test_no_w_step_while_the_wall_rings(paper_chain):
    """Pressed on the wall and moving inward fast (ringing far above the penetration: it
    leaves the wall within milliseconds): even with no event memory rk4w takes no W step
    there, so it is rk4r step for step (the release and the bouncing located by RK4)."""
    f = 0.3
    u0 = initial_state(paper_chain, f, "backward-whirl")
    p = split_state(u0)
    p.x[:] = paper_chain.clearance[0] + 1e-6
    p.vx[:] = -0.05
    dt = auto_time_step(paper_chain, f)
    tw = solve(_problem(paper_chain, f, memory=0.0), 0.0, u0, 1.0, 20.0, SolverOptions("rk4w", dt=dt))
    tr = solve(_problem(paper_chain, f, memory=0.0), 0.0, u0, 1.0, 20.0, SolverOptions("rk4r", dt=dt))
    assert tw.status == 0 and tw.stats["located_events"] >= 2
    assert tw.stats == tr.stats and np.array_equal(tw.u, tr.u)


def test_no_w_steps_within_the_event_memory_is_rk4(paper_chain):
    from test_core_integrators import thrown_state

    f = 0.3
    u0 = initial_state(paper_chain, f, "backward-whirl")
    a = _problem(paper_chain, f, memory=1e9)
    b = _problem(paper_chain, f)
    ta = solve(a, 0.0, u0, 5.0, 20.0, SolverOptions("rk4w", dt=1e-3))
    tb = solve(b, 0.0, u0, 5.0, 20.0, SolverOptions("rk4", dt=1e-3))
    assert ta.stats["accepted_steps"] == tb.stats["accepted_steps"]
    assert np.array_equal(ta.u, tb.u)
    c = _problem(paper_chain, f, memory=1e9)
    tc = solve(c, 0.0, thrown_state(), 5.0, 20.0, SolverOptions("rk4w", dt=1e-3))
    td = solve(_problem(paper_chain, f), 0.0, thrown_state(), 5.0, 20.0, SolverOptions("rk4", dt=1e-3))
    assert np.array_equal(tc.u, td.u)
