"""Frame invariance: the borehole is axisymmetric and the lateral stiffness is the same in
x and y, so rotating the initial lateral state (positions and velocities of every disc)
and the unbalance phases by one angle β rotates the whole response; θ is unchanged.

Tolerance.  With the fixed-step RK4 (and its located events: the switching function
depends on ρ and ρ̇ only) every operation is rotation-equivariant in exact arithmetic, so
the rotated run differs from the rotated original by round-off, amplified by the chaotic
bouncing.  The test runs 30 s with ~2700 impacts and compares that difference with the
integrator's own error, estimated by the same run at dt/2: the rotation discrepancy must
be 1000x below it (observed ~1e-10 m against ~1e-3 m).  The adaptive Rodas5P chooses its
steps with a componentwise error norm, which is *not* rotation invariant, so there the
rotated run takes other steps; its discrepancy must stay below its own error estimate
(rtol 1e-8 against 1e-10).
"""
import math

import numpy as np
import pytest

from drillwhirl.integrate.solver import SolverOptions, solve
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.layout import split_state
from drillwhirl.model.observe import observe

N = 2
T = 30.0
OMEGA = 2 * math.pi * 0.25
DISC_PARTS = ("x", "y", "theta", "vx", "vy", "theta_rate")


def rotate(u, beta):
    """(x_i, y_i) and (ẋ_i, ẏ_i) of every disc rotated by β."""
    v = np.array(u, dtype=float, copy=True)
    c, s = math.cos(beta), math.sin(beta)
    p, q = split_state(u), split_state(v)
    for (a, b), (qa, qb) in (((p.x, p.y), (q.x, q.y)), ((p.vx, p.vy), (q.vx, q.vy))):
        qa[...] = c * a - s * b
        qb[...] = s * a + c * b
    return v


def parts(u, *names):
    """The named per-disc parts of ``u`` side by side (along the last axis)."""
    p = split_state(u)
    return np.concatenate([getattr(p, k) for k in names], axis=-1)


def start():
    u = np.zeros(dyn.state_size(N))
    p = split_state(u)
    p.x[0], p.y[1] = 0.004, -0.003      # x1, y2
    p.vx[:] = 0.05, -0.02
    p.vy[:] = 0.02, 0.03
    p.theta_rate[0] = 0.3               # θ̇1
    return u


@pytest.fixture(scope="module")
def chain(paper_chain):
    return paper_chain.with_(phase=np.array([0.0, 1.1]))     # generic phases


def run(chain, u0, opts):
    prob = dyn.make_problem(chain, 1.0)
    dyn.set_drive(prob.args, 0.0, 0.0, OMEGA, 0.0)
    tr = solve(prob, 0.0, u0, T, 20.0, opts)
    assert tr.status == 0
    return tr


@pytest.mark.parametrize("method", ["rk4", "rodas5"])
def test_rotated_start_rotates_the_response(chain, method):
    if method == "rk4":
        opts, finer = SolverOptions("rk4", dt=1e-3), SolverOptions("rk4", dt=5e-4)
        factor = 1e-3
    else:
        opts, finer = SolverOptions("rodas5", rtol=1e-8, atol=1e-8), SolverOptions("rodas5", rtol=1e-10, atol=1e-10)
        factor = 1.0
    u0 = start()
    ref = run(chain, u0, opts)
    assert ref.stats["located_events"] > 1000
    err_est = np.abs(run(chain, u0, finer).u - ref.u)
    for beta in (0.7, math.pi / 2, -2.3):
        rot = run(chain.with_(phase=chain.phase + beta), rotate(u0, beta), opts)
        d = np.abs(rotate(ref.u, beta) - rot.u)
        for names in (("x", "y"), ("theta",), ("vx", "vy", "theta_rate")):     # θ unrotated
            assert parts(d, *names).max() <= factor * parts(err_est, *names).max()
        if method == "rk4":
            assert parts(d, "x", "y").max() < 1e-6 * chain.clearance[0]


def test_contact_forces_depend_on_radius_not_angle(chain):
    """The same contact seen at 24 angles: F_n, F_t, V_rel and ρ are identical (round-off),
    and the right-hand side rotates with the state (θ̈ unchanged)."""
    prob = dyn.make_problem(chain, 1.0)
    dyn.set_drive(prob.args, 0.0, 0.4, OMEGA, 0.0)
    d = chain.clearance[0]
    u = np.zeros(dyn.state_size(N))
    p = split_state(u)
    p.x[:] = d + 2e-6, d + 5e-6                     # both discs pushing into the wall along x
    p.vx[:] = 0.01, -0.002                          # radial velocities
    p.vy[:] = -0.05, 0.03                           # tangential velocities (one slips, one rolls forward)
    p.theta_rate[:] = 0.2, -0.1
    betas = np.linspace(0, 2 * math.pi, 24, endpoint=False)
    f0 = np.empty_like(u)
    dyn.rhs(0.0, u, prob.args, f0)
    rows = []
    for b in betas:
        ch_b = chain.with_(phase=chain.phase + b)
        p_b = dyn.make_problem(ch_b, 1.0)
        dyn.set_drive(p_b.args, 0.0, 0.4, OMEGA, 0.0)
        ub = rotate(u, b)
        obs = observe(ub[None], np.array([0.4]), np.array([OMEGA]), p_b.args)
        rows.append([obs[k][0] for k in ("rho", "fn", "ft", "vrel")])
        fb = np.empty_like(u)
        dyn.rhs(0.0, ub, p_b.args, fb)
        np.testing.assert_allclose(parts(fb, *DISC_PARTS), parts(rotate(f0, b), *DISC_PARTS), rtol=1e-10,
                                   atol=1e-12 * np.abs(parts(f0, *DISC_PARTS)).max())
    rows = np.array(rows)                             # (angle, quantity, disc)
    assert np.all(rows[:, 1] > 0)                     # the wall pushes at every angle
    np.testing.assert_allclose(rows, np.broadcast_to(rows[0], rows.shape), rtol=1e-12, atol=1e-15)
    # and F_n is the penalty law of ρ and ρ̇ alone
    ks, cs = chain.contact.stiffness, chain.contact.damping
    np.testing.assert_allclose(rows[0, 1], ks * (p.x - d) + cs * p.vx, rtol=1e-12)
