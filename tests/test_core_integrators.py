"""Each integrator shows its declared order (``tableaus.METHOD_ORDER``).

Problem: the paper chain in *smooth* sustained contact — both discs rolling backward on
the wall from the equilibrium penetration (F_n between 0.6 and 1.3 N throughout, so no
switching function changes sign and no event is located), wall dashpot off, friction
tanh(V_rel/V_0) on, unbalance on, and a drive ramp Ψ̈ ≠ 0 for 2 s.  It is nonlinear
(wall spring in ρ, friction, unbalance in Ψ + θ) and non-autonomous, so it exercises the
exact Jacobian and ∂f/∂t that Rodas5P needs for order 5 (with an inexact Jacobian a
Rosenbrock method falls to order ~2; the W-method ROS34PW2 keeps 3 with any W).

Fixed steps for the adaptive methods: rtol = 0.9, atol = 1e9 (state-scale units) makes
every error estimate ≪ 1, so every step is accepted and grows to h_max = h; the steps
divide the output interval (0.1 s), so no landing shortens a step.  Checked by the
statistics: accepted = T/h, rejected = 0.

Reference: DOPRI5 at rtol = atol = 1e-13 (its difference to Rodas5P at 1e-12 is 2e-13,
below the smallest error fitted, ~1e-11).  Error: max over the output samples of the
positions, angles and velocities.  The slope of log(error) against log(h) over a factor
8 in h is asserted in [p − 0.3, p + 0.8]: the lower bound is the order statement; the
upper one allows the pre-asymptotic excess of the 5th-order methods (Rodas5P's stability
function matches e^z to O(z⁷), so its error on the nearly linear wall oscillation falls
faster than h⁵ at the larger steps).
"""
import math

import numpy as np
import pytest

from drillwhirl.integrate.solver import SolverOptions, solve
from drillwhirl.integrate.tableaus import GRID_METHODS, METHOD_ORDER
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.layout import split_state
from drillwhirl.model.observe import observe

T = 2.0
F_HZ = 0.25
ALPHA = 2 * math.pi * 0.05
STEPS = {
    "rk4": (2e-3, 1e-3, 5e-4, 2.5e-4),
    "dopri5": (2e-3, 1e-3, 5e-4, 2.5e-4),
    "rosw3": (1e-3, 5e-4, 2.5e-4, 1.25e-4),
    "rodas5": (2e-3, 1e-3, 5e-4, 2.5e-4),
    "rk4r": (2e-3, 1e-3, 5e-4, 2.5e-4),      # within its event memory: rk4's steps (tests/test_rk4r.py: long ones)
    "rk4w": (4e-5, 2e-5, 1e-5, 5e-6),        # W steps of 16 h = 0.64-0.08 ms: asymptotic for the wall mode (311 rad/s)
}


def disc_error(U, V):
    """Largest difference of the per-disc states (x, y, θ, ẋ, ẏ, θ̇: all but the work accumulators)."""
    d = split_state(np.abs(U - V))
    return max(part.max() for part in (d.x, d.y, d.theta, d.vx, d.vy, d.theta_rate))


def fixed(method, h):
    if method in GRID_METHODS:
        return SolverOptions(method, dt=h)
    return SolverOptions(method, rtol=0.9, atol=1e9, dt=h, h_max=h)


def rolling_start(chain) -> np.ndarray:
    """Both discs on the rolling orbit at F_HZ: whirl −(R/δ)Ω at the radius where the
    centripetal force is the wall force plus the ground spring k_1 δ."""
    omega = 2 * math.pi * F_HZ
    R, d, mt = chain.radius[0], chain.clearance[0], chain.lateral_mass[0]
    whirl = R / d * omega
    fn = mt * d * whirl**2 - chain.lateral_stiffness.sum(axis=1)[0] * d
    rho0 = d + fn / chain.contact.stiffness
    u0 = np.zeros(dyn.state_size(2))
    p = split_state(u0)
    p.x[:] = rho0
    p.vy[:] = -whirl * rho0             # ẏ: backward along the tangent at angle 0
    return u0


@pytest.fixture(scope="module")
def rolling(paper_chain):
    chain = paper_chain.with_contact(damping=0.0)
    omega = 2 * math.pi * F_HZ
    u0 = rolling_start(chain)
    prob = dyn.make_problem(chain, 1.0)
    dyn.set_drive(prob.args, 0.0, 0.0, omega, ALPHA)
    ref = solve(prob, 0.0, u0, T, 10.0, SolverOptions("dopri5", rtol=1e-13, atol=1e-13))
    assert ref.status == 0 and ref.stats["located_events"] == 0
    psi = omega * ref.t + 0.5 * ALPHA * ref.t**2
    obs = observe(ref.u, psi, omega + ALPHA * ref.t, prob.args)
    assert obs["fn"].min() > 0.3          # in contact all the time, far from release
    return prob, u0, ref


@pytest.mark.parametrize("method", sorted(METHOD_ORDER))
def test_declared_order_on_smooth_contact(rolling, method):
    prob, u0, ref = rolling
    p = METHOD_ORDER[method]
    errs = []
    memory = prob.args.steps.memory[0]
    if method == "rk4w":
        prob.args.steps.memory[0] = 0.0     # its W steps from the start (else rk4's steps within the memory)
    try:
        for h in STEPS[method]:
            tr = solve(prob, 0.0, u0, T, 10.0, fixed(method, h))
            assert tr.status == 0
            # rk4w: the 0.1 s output intervals cut into W steps of at most 16 h (its cap), not h
            steps = round(10 * T) * math.ceil(0.1 / (16 * h) - 1e-9) if method == "rk4w" else round(T / h)
            assert tr.stats["accepted_steps"] == steps and tr.stats["rejected_steps"] == 0
            assert tr.stats["located_events"] == 0
            errs.append(disc_error(tr.u, ref.u))
    finally:
        prob.args.steps.memory[0] = memory
    slope = np.polyfit(np.log(STEPS[method]), np.log(errs), 1)[0]
    assert p - 0.3 <= slope <= p + 0.8, (method, slope, errs)
    # and the last halving alone is not below the order either
    assert errs[-2] / errs[-1] >= 2 ** (p - 0.5), errs


def test_adaptive_fixed_step_recipe_gives_fixed_steps(rolling):
    """The recipe above really fixes the step: the last step equals h_max and the number
    of right-hand-side evaluations is (stages − 1) per step (FSAL) for DOPRI5."""
    prob, u0, _ = rolling
    tr = solve(prob, 0.0, u0, T, 10.0, fixed("dopri5", 1e-3))
    assert tr.stats["accepted_steps"] == 2000
    assert math.isclose(tr.stats["last_step_s"], 1e-3, rel_tol=1e-9)
    assert tr.stats["rhs_evaluations"] == 1 + 6 * 2000


# ----------------------------------------------------------------------------- events
def thrown_state():
    """Both discs thrown from the centre towards the wall, disc 1 spinning relative to
    the drive (as in test_core_energy)."""
    u = np.zeros(dyn.state_size(2))
    p = split_state(u)
    p.vx[:] = 0.05, -0.02
    p.vy[:] = 0.04, 0.03
    p.theta_rate[0] = 0.3
    return u


def _bouncing(paper_chain, wall_damping):
    chain = paper_chain.with_contact(damping=wall_damping)
    prob = dyn.make_problem(chain, 1.0)
    dyn.set_drive(prob.args, 0.0, 0.3, 2 * math.pi * 0.2, 2 * math.pi * 0.01)
    u0 = thrown_state()
    ref = solve(prob, 0.0, u0, 5.0, 100.0, SolverOptions("rk4", dt=1e-5))
    return prob, u0, ref


def _rk4_event_slope(prob, u0, ref, hs=(4e-4, 2e-4, 1e-4, 5e-5)):
    errs = []
    for h in hs:
        tr = solve(prob, 0.0, u0, 5.0, 100.0, SolverOptions("rk4", dt=h))
        errs.append(disc_error(tr.u, ref.u))
        assert tr.stats["located_events"] > 100
    return np.polyfit(np.log(hs), np.log(errs), 1)[0], errs


def test_rk4_keeps_order_through_contact_events(paper_chain):
    """Bouncing on the wall with damping, friction and a drive ramp, wall dashpot off: the
    wall force is continuous at onset (a kink), and with the located events RK4 keeps
    order 4 through ~180 impacts in 5 s (without location a kink costs O(h³) per crossing,
    i.e. a global slope ≤ 3).  Reference RK4 at 1e-5 s (error ~1e-11, below the smallest
    fitted error ~1e-6)."""
    slope, errs = _rk4_event_slope(*_bouncing(paper_chain, 0.0))
    assert 3.5 <= slope <= 4.5, (slope, errs)


def test_rk4_keeps_order_through_contact_events_with_wall_dashpot(paper_chain):
    """With c_s > 0 the wall force jumps at onset; the frozen contact mode (switched at
    the located crossing) keeps RK4 at order 4 through the impacts."""
    slope, errs = _rk4_event_slope(*_bouncing(paper_chain, 0.1))
    assert slope >= 3.5, (slope, errs)
