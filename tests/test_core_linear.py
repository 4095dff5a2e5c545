"""Linear limit: without the wall and with a small unbalance, the steady response at a
constant speed Ω is the linear frequency response of the two-disc chain.

With z_i = x_i + i y_i the lateral equations reduce (θ ≡ 0) to

    M̃ z̈ + C ż + K z = m e Ω² e^{i(Ωt + φ)}    →   z = X e^{iΩt},
    (K − Ω² M̃ + iΩ C) X = m e Ω² e^{iφ},

so x_i = Re(X_i e^{iΩt}) and y_i = Im(X_i e^{iΩt}) (a forward circular orbit).

Why the torsion may be ignored: the unbalance couples back through the torque
m e (ẍ sin a − ÿ cos a) = −m e Ω² Im(X̄ e^{iφ}), which is constant in the steady state,
so it only twists each disc by a static θ ~ m e Ω² |X| / k_t.  θ shifts the phase of the
forcing by θ and Ω by θ̇ = 0; since |X| ∝ m e, the relative error is O((m e)²): with
e = 1e-4 m it is ~1e-9 rad.  The inertial terms m e sin a θ̈ vanish with θ̈.

Tolerances.  The paper's damping c = 0.02 N s/m is kept: both lateral modes then decay at
c/(2 M̃) = 0.0095 1/s (time constant 105 s, the damping matrix is proportional to the
mass matrix).  Started from rest, the transient is at most ~(Ω/ω₁)² |X| and is down by
e^{-1300/105} ≈ 4e-6 at the start of the fitting window (last 200 s of 1500 s).  RK4 at
dt = 0.01 s has a phase error (ωh)⁴/120 per radian ≈ 3e-9.  Least squares over 200 s
(>= 20 periods) separates the cos/sin components exactly for a pure harmonic.  So the
observed error should be ~1e-5; the assertion uses 1e-3 (amplitude, relative) and 1e-3 rad
(phase), ten times tighter than the 1 % the issue asks for and still 100x above the
expected error.
"""
import math

import numpy as np
import pytest

from drillwhirl.integrate.solver import SolverOptions, solve
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.chain import ContactLaw
from drillwhirl.model.layout import split_state

T_RUN = 1500.0
T_FIT = 200.0
E_SMALL = 1e-4
PHASES = np.array([0.0, 0.7])   # generic, so that both modes are forced
TOL_AMP = 1e-3
TOL_PHASE = 1e-3


def linear_chain(paper_chain):
    return paper_chain.with_(eccentricity=np.array([E_SMALL, E_SMALL]), phase=PHASES,
                             contact=ContactLaw(enabled=False))


def analytic_response(chain, omega):
    K = np.asarray(chain.lateral_stiffness)
    Mt = np.diag(chain.lateral_mass)
    C = np.diag(chain.lateral_damping)
    f = chain.unbalance * omega**2 * np.exp(1j * np.asarray(chain.phase))
    return np.linalg.solve(K - omega**2 * Mt + 1j * omega * C, f)


def fitted_response(t, x, y, omega):
    """Complex amplitudes of x = Re(X e^{iΩt}), y = Im(X e^{iΩt}) by least squares."""
    A = np.column_stack([np.cos(omega * t), np.sin(omega * t)])
    cx, *_ = np.linalg.lstsq(A, x, rcond=None)
    cy, *_ = np.linalg.lstsq(A, y, rcond=None)
    Xx = cx[0] - 1j * cx[1]        # Re X cos − Im X sin
    Xy = cy[1] + 1j * cy[0]        # Im X cos + Re X sin
    return Xx, Xy


@pytest.mark.parametrize("speed_hz", [0.1, 0.155, 0.3, 0.5, 0.712, 0.9])
def test_unbalance_response_equals_linear_frequency_response(paper_chain, speed_hz):
    ch = linear_chain(paper_chain)
    omega = 2 * math.pi * speed_hz
    prob = dyn.make_problem(ch, speed_hz)
    dyn.set_drive(prob.args, 0.0, 0.0, omega, 0.0)
    u0 = np.zeros(dyn.state_size(2))
    tr = solve(prob, 0.0, u0, T_RUN, 10.0, SolverOptions("rk4", dt=0.01))
    assert tr.status == 0
    sel = tr.t >= T_RUN - T_FIT
    X = analytic_response(ch, omega)
    p = split_state(tr.u[sel])
    Xx, Xy = fitted_response(tr.t[sel], p.x, p.y, omega)
    for Xfit in (Xx, Xy):
        ratio = Xfit / X
        np.testing.assert_allclose(np.abs(ratio), 1.0, atol=TOL_AMP)
        np.testing.assert_allclose(np.angle(ratio), 0.0, atol=TOL_PHASE)
    # the torsion stays negligible (see module docstring): |θ| ≪ 1e-3 rad
    assert np.abs(p.theta).max() < 1e-6


@pytest.mark.parametrize("speed_hz", [0.1, 0.155, 0.3, 0.712])
def test_static_twist_from_unbalance_torque(paper_chain, speed_hz):
    """The lateral-torsional coupling the linear test neglects, measured: with the paper's
    e = 0.05 m the steady forward whirl exerts the constant torque
    τ_i = −m_i e_i Ω² Im(X̄_i e^{iφ_i}) on each disc, so θ = K_t⁻¹ τ (static twist).

    The prediction uses the θ-free X; the twist shifts the forcing phase by θ, so the
    relative error is O(|θ|) (plus the 4e-6 transient).  Tolerance 5|θ|_max + 1e-4."""
    ch = paper_chain.with_(phase=PHASES, contact=ContactLaw(enabled=False))
    omega = 2 * math.pi * speed_hz
    prob = dyn.make_problem(ch, speed_hz)
    dyn.set_drive(prob.args, 0.0, 0.0, omega, 0.0)
    tr = solve(prob, 0.0, np.zeros(dyn.state_size(2)), T_RUN, 10.0, SolverOptions("rk4", dt=0.01))
    sel = tr.t >= T_RUN - T_FIT
    X = analytic_response(ch, omega)
    tau = -ch.unbalance * omega**2 * np.imag(np.conj(X) * np.exp(1j * ch.phase))
    theta = np.linalg.solve(np.asarray(ch.torsional_stiffness), tau)
    twist = split_state(tr.u[sel]).theta
    measured = twist.mean(axis=0)
    tol = 5 * np.abs(theta).max() + 1e-4
    np.testing.assert_allclose(measured, theta, rtol=tol)
    # and it is static: the fluctuation about the mean is far below the twist itself
    assert np.all(twist.std(axis=0) < 1e-3 * np.abs(theta))
