"""Theory, rolling backward whirl: closed forms, the simulator holding a predicted steady
state (and leaving an unstable one), and the drop speed against simulation at two V_0.

Tolerances: the Newton solution's residual (< 1e-9 of M̃ω²δ) for the closed forms; RK4's
error over the run for a held state; for the drop the issue's criterion (10 %), with the
simulated cells placed at drop × (1 ± 0.1) so that a failure in either direction shows.
"""
import math

import numpy as np
import pytest

from drillwhirl.integrate.solver import SolverOptions
from drillwhirl.model.chain import chain_stiffness
from drillwhirl.model.modes import tune_to_mode
from drillwhirl.model.stability import auto_time_step
from drillwhirl.regime.classify import BACKWARD, regimes
from drillwhirl.sweep.programme import hold
from drillwhirl import RunOptions, run_programme
from drillwhirl.theory import predict
from drillwhirl.theory._access import lateral_frequencies_hz
from drillwhirl.theory.frame import jacobian
from drillwhirl.theory.params import stack
from drillwhirl.theory.rolling import families, rolling_branch, whirl_grid
from drillwhirl.theory.rolling_solve import _residual, residual_and_jacobian

TWO_PI = 2 * math.pi


def _branch(chain, fam, top_hz=0.4, K=120):
    p = stack(chain)
    rates = whirl_grid(p, fam, np.array([TWO_PI * top_hz]), lateral_frequencies_hz(chain)[None], K=K)
    return rolling_branch(p, fam, rates)


def test_exact_jacobian_matches_the_equations(paper_chain):
    """The rolling residual equals the general equations of motion (M̃ẅ at rest in the
    whirl frame) and its analytic Jacobian their central differences, for unequal discs."""
    ch = paper_chain.with_(lateral_stiffness=chain_stiffness([1.0, 2.0], [7.0]), radius=np.array([0.05, 0.06]),
                           clearance=np.array([0.01, 0.012]))
    p = stack(ch).take([0, 0, 0]).without_unbalance()
    rng = np.random.default_rng(1)
    U = np.concatenate([rng.normal(0.0101, 1e-4, (3, 2)), rng.normal(0, 1e-3, (3, 1)), rng.uniform(0.2, 0.5, (3, 1))],
                       axis=1)
    w = -np.array([2.0, 3.0, 1.5])
    on = np.ones((3, 2), bool)
    for ref in (0, 1):
        R, J = residual_and_jacobian(p, U, w, on, ref)
        R2 = _residual(p, U, w, on, ref)
        assert np.abs(R - R2).max() <= 1e-12 * np.abs(R2).max()
        sc = np.concatenate([np.full((3, 3), 0.01), np.full((3, 1), 0.3)], axis=1)
        J2 = jacobian(lambda u: _residual(p, u, w, on, ref), U, sc, 1e-7)
        assert np.abs(J - J2).max() <= 1e-7 * np.abs(J2).max()       # central differences: O(h²)


@pytest.mark.parametrize("v0", [1e-3, 1e-2])
def test_rolling_branch_closed_forms(paper_chain, v0):
    """Ideal rolling of the symmetric chain (no unbalance): the wall supplies the centripetal
    force the shaft does not, F_n = (M̃ω² − k)ρ; friction balances the lateral damping,
    |F_t| = |ω| c ρ; the slip is what the tanh law needs for it, V = V_0 artanh(|F_t|/(μ_d F_n));
    the whirl is the rolling relation ω = −(ΩR − V)/ρ, i.e. −(R/ρ)·spin up to the slip;
    the penetration is ρ − δ = F_n/k_s."""
    ch = paper_chain.with_(eccentricity=np.zeros(2)).with_contact(slip_velocity=v0)
    br = _branch(ch, families(ch)[0])
    ok = br.solved[0]
    assert ok.sum() > 100
    w, Om = br.whirl[0, ok], br.speed[0, ok]
    rho, fn, ft, V = br.radius[0, ok], br.normal_force[0, ok], br.friction_force[0, ok], br.slip[0, ok]
    Mt, c, R, d = ch.lateral_mass[0], ch.lateral_damping[0], ch.radius[0], ch.clearance[0]
    k = ch.lateral_stiffness[0].sum()                   # ground spring (the coupling cancels in phase)
    np.testing.assert_allclose(fn, (Mt * w[:, None] ** 2 - k) * rho, rtol=1e-8)
    np.testing.assert_allclose(np.abs(ft), np.abs(w)[:, None] * c * rho, rtol=1e-8)
    np.testing.assert_allclose(V, v0 * np.arctanh(np.abs(ft) / (ch.contact.friction * fn)), rtol=1e-6, atol=1e-15)
    np.testing.assert_allclose(np.broadcast_to(w[:, None], rho.shape), -(Om[:, None] * R - V) / rho, rtol=1e-10)
    np.testing.assert_allclose(rho - d, fn / ch.contact.stiffness, rtol=1e-8)
    fast = w < -TWO_PI * 0.5                           # fast whirl: the slip is a small part of ΩR
    assert np.all(np.abs(w[fast, None] * rho[fast] / (R * Om[fast, None]) + 1) < 10 * v0)


def test_simulator_holds_a_stable_state_and_leaves_an_unstable_one(paper_chain):
    """Started exactly on a predicted branch point (no unbalance), the simulation stays
    there when the point is stable (in-phase family; radius to 1e-7 and whirl to 1e-6 at a
    quarter of the automatic step, after the integrator's start-up step) and leaves it when it is unstable (discs on opposite sides, mode-2 family:
    the relative phase leaves π, as its eigenvalue growth rate says)."""
    ch = paper_chain.with_(eccentricity=np.zeros(2))
    n = ch.n
    f0 = 0.3
    for fam in families(ch):
        br = _branch(ch, fam)
        k = int(np.nanargmin(np.abs(br.speed[0] / TWO_PI - f0)))
        r = br.radius[0, k] * np.exp(1j * br.phase[0, k])
        u0 = np.zeros(6 * n + 2)
        u0[:n], u0[n:2 * n], u0[2 * n:3 * n] = r.real, r.imag, br.twist[0, k]
        v = 1j * br.whirl[0, k] * r
        u0[3 * n:4 * n], u0[4 * n:5 * n] = v.real, v.imag
        f = float(br.speed[0, k] / TWO_PI)
        # a quarter of the automatic step: at the default step (6 steps per period of the
        # 49 Hz wall mode) RK4 biases the steady penetration by ~1e-5 δ (1 % of F_n)
        opts = RunOptions(solver=SolverOptions("rk4", dt=auto_time_step(ch, f) / 4), save_samples_per_s=2.0)
        ds = run_programme(ch, hold(f, 100.0), opts, u0=u0)
        late = ds.time.values >= 10.0                 # after the integrator's start-up step
        z = (ds.x.values + 1j * ds.y.values)[late]
        rel = np.angle(z[:, 1] / z[:, 0])
        if fam.mode == 1:
            assert br.max_real_eig[0, k] < 0
            np.testing.assert_allclose(np.abs(z), np.broadcast_to(br.radius[0, k], z.shape), rtol=1e-7)
            np.testing.assert_allclose(ds.whirl_hz.values[0], br.whirl[0, k] / TWO_PI, rtol=1e-6)
        else:
            assert br.max_real_eig[0, k] > 0.1          # e-folding in < 10 s
            assert np.abs(np.angle(np.exp(1j * (rel[-1] - np.pi)))) > 1.0


@pytest.fixture(scope="module")
def drops(paper_chain):
    return {v0: predict(paper_chain.with_contact(slip_velocity=v0), speeds_hz=(0.01, 0.4))["drop_hz"]
            for v0 in (1e-3, 1e-2)}


def test_drop_moves_with_the_slip_velocity(drops):
    """The tanh law makes a rolling disc slip by V ~ V_0; the slip adds to the speed a
    rolling whirl needs, so the drop rises with V_0 — by more than the 2 × 10 % the
    comparison with simulation allows, i.e. measurably — and both lie above the
    kinematic floor f_1 δ/R and the Coulomb limit (V_0 → 0)."""
    assert drops[1e-2] > 1.2 * drops[1e-3]
    assert drops[1e-3] > 0.155 * 0.2


@pytest.mark.parametrize("v0", [1e-3, 1e-2])
def test_drop_against_backward_whirl_start(paper_chain, drops, v0):
    """Started rolling (the map's backward-whirl start), the simulated chain keeps
    whirling backward 10 % above the predicted drop and has left backward whirl 10 % below
    it: the simulated lowest backward-whirl speed is within 10 % of the prediction."""
    ch = paper_chain.with_contact(slip_velocity=v0)
    got = {}
    for factor in (0.9, 1.1):
        f = factor * drops[v0]
        opts = RunOptions(solver=SolverOptions("rk4", dt=auto_time_step(ch, f)), initial="backward-whirl")
        ds = run_programme(ch, hold(f, 1000.0), opts)
        got[factor] = bool(np.isin(regimes(ds).values[0], BACKWARD).any())
    assert got == {0.9: False, 1.1: True}, (v0, drops[v0], got)


def test_mode2_excitation_ends_in_in_phase_rolling(paper_chain):
    """Exciting mode 2 (discs out of phase) still jumps into the *in-phase* rolling whirl:
    the opposite-side rolling family is unstable at every speed, so the predicted
    backward-whirl range and drop are those of the in-phase family."""
    r = predict(tune_to_mode(paper_chain, 2), speeds_hz=(0.01, 1.0))
    fam2 = [f for f in r["families"] if f["mode"] == 2][0]
    assert fam2["backward_whirl_hz"] == []
    assert r["jump_hz"] == pytest.approx(r["forward_contact_onset_hz"][0])
    assert r["drop_hz"] == pytest.approx(r["families"][0]["lowest_hz"])


def test_coulomb_limit_of_the_drop(paper_chain):
    """As V_0 → 0 the tanh law becomes Coulomb's and the drop tends to the closed form of
    the symmetric chain, μ_d (M̃ω² − k) = |ω| c at |ω| = (R/δ)Ω:
    |ω| = [c + √(c² + 4μ_d²M̃k)]/(2μ_d M̃).  At V_0 = 1e-5 m/s the rolling slip
    V ~ V_0 artanh(·) shifts it by O(V_0/(δ|ω|)) ≈ 1 %."""
    Mt, c, mu = paper_chain.lateral_mass[0], paper_chain.lateral_damping[0], paper_chain.contact.friction
    k = paper_chain.lateral_stiffness[0].sum()
    w = (c + math.sqrt(c * c + 4 * mu * mu * Mt * k)) / (2 * mu * Mt)
    coulomb = w * paper_chain.clearance[0] / paper_chain.radius[0] / TWO_PI
    drop = predict(paper_chain.with_contact(slip_velocity=1e-5), speeds_hz=(0.01, 0.2))["drop_hz"]
    assert coulomb < drop < 1.02 * coulomb


def test_lateral_force_lifts_the_rolling_disc_before_the_static_bound(paper_chain):
    """A constant lateral force W (a weight component) turns once per whirl in the whirl
    frame.  A small one leaves the rolling state admissible; the first-order response to
    it lifts the disc off the wall at a W below the static bound W = F_n (the mean wall
    force), as PHYSICS.md warns — 'the whirling orbit, pushed once per whirl by the weight,
    can lose the wall well before the mean normal force reaches zero'."""
    from drillwhirl.theory.screen import in_phase_family

    fam = in_phase_family(2)
    rate = np.array([[TWO_PI * 0.3 * 5]])
    fn0 = rolling_branch(stack(paper_chain), fam, rate).normal_force[0, 0].min()
    ok = {}
    for frac in (0.02, 1.0):
        W = frac * fn0
        br = rolling_branch(stack(paper_chain, np.array([[W, 0.0], [W, 0.0]])), fam, rate)
        np.testing.assert_allclose(br.normal_force[0, 0], fn0, rtol=1e-9)     # the mean state is unchanged
        ok[frac] = bool(br.checks()["no_lift_off"][0, 0])
    assert ok == {0.02: True, 1.0: False}
