"""Gravity in an inclined hole: a constant lateral force per disc (its weight component
toward the low side, +x) in the equations of motion, the energy, the rest state and the
step estimate.

Table 1 chain: K = [[11, −10], [−10, 11]] N/m, M̃ = 1.05 kg, δ = 10 mm, k_s = 1e5 N/m.
Its in-phase stiffness is 1 N/m, so a weight component F on each disc moves the chain by
K⁻¹F = F/1 m: the wall is reached from F = 10 mN on (inclination 0.06° for 1.05 kg).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillwhirl import RunOptions, SolverOptions, hold, run_programme
from drillwhirl.integrate.solver import solve
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.chain import chain_stiffness
from drillwhirl.model.equilibrium import resting_modes, static_equilibrium
from drillwhirl.model.initial import initial_state
from drillwhirl.model.layout import split_state
from drillwhirl.model.modes import lateral_modes
from drillwhirl.model.observe import energy, observe
from drillwhirl.model.stability import auto_time_step

G = 9.81


def weight_component(chain, inclination_deg):
    return chain.lateral_mass * G * math.sin(math.radians(inclination_deg))


def test_free_rest_state_is_the_static_offset(paper_chain):
    """Below the wall the chain rests at K⁻¹F exactly (linear statics)."""
    F = np.array([3e-3, 5e-3])
    ch = paper_chain.with_(force_x=F, force_y=np.array([1e-3, 0.0]))
    eq = static_equilibrium(ch)
    K = paper_chain.lateral_stiffness
    np.testing.assert_allclose(eq.x, np.linalg.solve(K, F), rtol=1e-12)
    np.testing.assert_allclose(eq.y, np.linalg.solve(K, [1e-3, 0.0]), rtol=1e-12)
    assert not eq.in_contact.any()


@pytest.mark.parametrize("inclination", [1.0, 10.0, 60.0])
def test_resting_on_the_low_side_the_wall_carries_the_weight_component(paper_chain, inclination):
    """On the wall, the contact force is the weight component less what the shaft springs
    carry at ρ = δ + F_n/k_s: force balance per disc, to round-off."""
    F = weight_component(paper_chain, inclination)
    ch = paper_chain.with_(force_x=F)
    eq = static_equilibrium(ch)
    assert eq.in_contact.all()
    np.testing.assert_allclose(eq.y, 0.0, atol=1e-15)
    K = paper_chain.lateral_stiffness
    np.testing.assert_allclose(eq.normal_force, F - K @ eq.x, rtol=1e-10)
    np.testing.assert_allclose(eq.x, paper_chain.clearance + eq.normal_force / ch.contact.stiffness, rtol=1e-10)


def test_a_simulated_disc_at_rest_on_the_low_side_carries_its_weight(paper_chain):
    """Slow drive, no unbalance, started at the rest state.  Without friction the discs
    stay on the low side and the wall force is the weight component minus the spring
    force (the static equilibrium, to the penalty's accuracy).  With friction the spinning
    discs are dragged round the wall to the angle β where the weight's tangential part
    balances the friction, F sin β = μ_d tanh(ΩR/V_0) F_n (the springs act radially on
    this in-phase rest), and F cos β = F_n + (K x)_radial."""
    F = weight_component(paper_chain, 5.0)
    base = paper_chain.with_(force_x=F, eccentric_mass=np.zeros(2), eccentricity=np.zeros(2))
    f = 0.02
    eq = static_equilibrium(base)
    for mu in (0.0, 0.3):
        ch = base.with_contact(friction=mu)
        opts = RunOptions(solver=SolverOptions("rk4", dt=auto_time_step(ch, f)))
        ds = run_programme(ch, hold(f, 200.0), opts)
        fn = ds["mean_normal_force_n"].values[0]
        assert ds["contact_fraction"].values[0].min() == 1.0
        x, y = ds["x"].values[-1], ds["y"].values[-1]
        beta = np.arctan2(y, x)
        if mu == 0.0:
            np.testing.assert_allclose(fn, eq.normal_force, rtol=1e-3)
            np.testing.assert_allclose(beta, 0.0, atol=1e-6)
        else:
            R, V0 = ch.radius, ch.contact.slip_velocity
            mu_eff = mu * np.tanh(2 * math.pi * f * R / V0)
            np.testing.assert_allclose(F * np.sin(np.abs(beta)), mu_eff * fn, rtol=5e-3)
            rho = np.hypot(x, y)
            radial = (paper_chain.lateral_stiffness @ x) * np.cos(beta) + (paper_chain.lateral_stiffness @ y) * \
                np.sin(beta)
            np.testing.assert_allclose(F * np.cos(beta), fn + radial, rtol=5e-3)
            assert np.all(rho > paper_chain.clearance)


def test_forward_whirl_orbit_is_centred_on_the_static_offset(paper_chain):
    """Without contact the response is linear: the static offset K⁻¹F plus the unbalance
    orbit, whose mean over whole periods is the offset."""
    F = np.array([2e-3, 2e-3])
    ch = paper_chain.with_(force_x=F).with_contact(enabled=False)
    f = 0.1
    T = 40.0 / f
    prob = dyn.make_problem(ch, f)
    dyn.set_drive(prob.args, 0.0, 0.0, 2 * math.pi * f, 0.0)
    u0 = initial_state(ch, f)
    np.testing.assert_allclose(split_state(u0).x, np.linalg.solve(paper_chain.lateral_stiffness, F), rtol=1e-12)
    tr = solve(prob, 0.0, u0, T, 20.0, SolverOptions("rk4", dt=0.01))
    p = split_state(tr.u)
    k = tr.t > T / 2            # after the free transient (damping time 2M̃/c = 105 s)
    whole = int(np.floor((T / 2) * f)) / f
    sel = k & (tr.t <= T / 2 + whole + 1e-9)
    centre = np.linalg.solve(paper_chain.lateral_stiffness, F)
    amp = np.hypot(p.x[sel] - centre, p.y[sel]).max()
    np.testing.assert_allclose(p.x[sel].mean(axis=0), centre, atol=0.02 * amp)
    np.testing.assert_allclose(p.y[sel].mean(axis=0), 0.0, atol=0.02 * amp)


def test_energy_balance_holds_with_the_gravity_potential(paper_chain):
    """Dampers and friction off, wall on: E (with −F·r) is conserved through impacts at
    the RK4 rate, and the work accumulators stay at round-off."""
    ch = paper_chain.with_(lateral_damping=np.zeros(2), torsional_damping=np.zeros(2),
                           torsional_stiffness=chain_stiffness([0.0, 0.0], [0.5]),
                           force_x=weight_component(paper_chain, 0.05)).with_contact(damping=0.0, friction=0.0)
    errs = []
    dts = (4e-4, 2e-4, 1e-4)
    for dt in dts:
        prob = dyn.make_problem(ch, 1.0)
        dyn.set_drive(prob.args, 0.0, 0.3, 2 * math.pi * 0.2, 0.0)
        u0 = np.zeros(dyn.state_size(2))
        split_state(u0).vy[:] = 0.05, -0.03
        tr = solve(prob, 0.0, u0, 10.0, 100.0, SolverOptions("rk4", dt=dt))
        t = np.concatenate([[0.0], tr.t])
        U = np.vstack([u0, tr.u])
        psi, psid = 0.3 + 2 * math.pi * 0.2 * t, np.full(t.size, 2 * math.pi * 0.2)
        E = energy(U, psi, psid, prob.args)
        assert tr.stats["located_events"] >= 10
        assert (observe(U, psi, psid, prob.args)["fn"] > 0).any()
        W = split_state(U)
        assert max(np.abs(W.friction_work).max(), np.abs(W.other_work).max()) <= 1e-9 * np.abs(E).max()
        errs.append(np.abs(E - E[0]).max())
    rate = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert rate >= 3.5, (rate, errs)


def test_vertical_hole_is_unchanged(paper_chain):
    """Zero lateral force: the rest state is the centre and the kernel arguments carry
    exact zeros (the arithmetic of the rhs is then the vertical one, bit for bit)."""
    eq = static_equilibrium(paper_chain)
    assert np.all(eq.x == 0.0) and np.all(eq.y == 0.0)
    args = dyn.pack(paper_chain)
    assert np.all(args.table.force_x == 0.0) and np.all(args.table.force_y == 0.0)
    u = initial_state(paper_chain, 0.2, offset=1e-4)
    assert np.all(split_state(u).x == 1e-4)


def test_modes_about_the_rest_state(paper_chain):
    """Free: the 2N resting modes are the N lateral modes twice.  On the wall: the radial
    direction takes the wall spring k_s (the in-phase x-mode rises to ≈ √(k_s/M̃)/2π)
    and the tangential one the force-following stiffness F_n/ρ."""
    f_free, _ = resting_modes(paper_chain)
    np.testing.assert_allclose(np.sort(f_free), np.sort(np.tile(lateral_modes(paper_chain).frequency_hz, 2)),
                               rtol=1e-10)
    ch = paper_chain.with_(force_x=weight_component(paper_chain, 30.0))
    eq = static_equilibrium(ch)
    f, v = resting_modes(ch, eq)
    assert f.max() > 0.9 * math.sqrt(ch.contact.stiffness / ch.lateral_mass[0]) / (2 * math.pi)
    assert f.min() > lateral_modes(paper_chain).frequency_hz[0]   # the wall stiffens the chain
