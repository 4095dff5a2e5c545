"""Natural frequencies, mode shapes and mode tuning of the two-disc chain (paper §2, Table 1/2).

Reference values are closed forms written here from Table 1, not numbers read off the
code: the lateral chain K = [[k1+kc, -kc], [-kc, k2+kc]] with the lateral mass M+m on
each disc, and the torsional chain K_t = [[kt1+ktc, -ktc], [-ktc, kt2+ktc]] with the
spinning inertia J+m e².  A symmetric 2x2 eigenproblem is solved exactly by the
quadratic below, so the code (scipy's generalised eigh) must agree to round-off
(1e-12 relative); the paper's printed 0.155 / 0.712 Hz carry three digits, hence 0.5 %.
"""
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from drillwhirl.errors import InputError
from drillwhirl.model.chain import DiscChain, chain_stiffness
from drillwhirl.model.modes import lateral_modes, modal_participation, torsional_modes, tune_to_mode

# Table 1
M, m, e, J = 1.0, 0.05, 0.05, 0.0025
K1, K2, KC = 1.0, 1.0, 10.0
KT1, KT2, KTC = 0.5, 0.0, 0.5


def eig2(k11, k12, k22, m1, m2):
    """Eigenvalues ω² (ascending) of det([[k11, k12], [k12, k22]] - ω² diag(m1, m2)) = 0:
    m1 m2 λ² - (m1 k22 + m2 k11) λ + (k11 k22 - k12²) = 0."""
    a = m1 * m2
    b = -(m1 * k22 + m2 * k11)
    c = k11 * k22 - k12**2
    disc = math.sqrt(b * b - 4 * a * c)
    return np.array([(-b - disc) / (2 * a), (-b + disc) / (2 * a)])


def test_table1_lateral_modes(paper_chain):
    mt = M + m
    w2 = eig2(K1 + KC, -KC, K2 + KC, mt, mt)
    f_exact = np.sqrt(w2) / (2 * math.pi)
    modes = lateral_modes(paper_chain)
    np.testing.assert_allclose(modes.frequency_hz, f_exact, rtol=1e-12)
    # paper: 0.155 Hz and 0.712 Hz (PHYSICS.md; Table 2 prints 0.72), three digits -> 0.5 %
    np.testing.assert_allclose(modes.frequency_hz, [0.155, 0.712], rtol=5e-3)
    # shapes: in phase and out of phase, normalised to max |φ| = 1
    np.testing.assert_allclose(modes.shapes[:, 0], [1.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(modes.shapes[:, 1], [1.0, -1.0], atol=1e-12)
    # mass normalisation: Φᵀ M Φ = I
    v = modes.mass_normalised
    np.testing.assert_allclose(v.T @ np.diag(paper_chain.lateral_mass) @ v, np.eye(2), atol=1e-12)


def test_table1_torsional_modes(paper_chain):
    jt = J + m * e**2
    w2 = eig2(KT1 + KTC, -KTC, KT2 + KTC, jt, jt)
    f_exact = np.sqrt(w2) / (2 * math.pi)
    tor = torsional_modes(paper_chain)
    np.testing.assert_allclose(tor.frequency_hz, f_exact, rtol=1e-12)
    # the shapes solve (K_t - ω² J̃) φ = 0 of the chain written from Table 1
    Kt = np.array([[KT1 + KTC, -KTC], [-KTC, KT2 + KTC]])
    for j in range(2):
        r = (Kt - w2[j] * jt * np.eye(2)) @ tor.shapes[:, j]
        assert np.abs(r).max() < 1e-12 * np.abs(Kt).max()


def test_torsional_closed_form_unequal_discs():
    """The same closed form for a chain with unequal inertias and both ground springs
    (guards against an eigen-solver that assumes equal masses)."""
    ch = DiscChain(mass=np.array([1.0, 3.0]), eccentric_mass=np.array([0.1, 0.2]), eccentricity=np.array([0.05, 0.02]),
                   phase=np.zeros(2), polar_inertia=np.array([0.002, 0.007]), lateral_damping=np.zeros(2),
                   torsional_damping=np.zeros(2), radius=np.array([0.05, 0.05]), clearance=np.array([0.01, 0.01]),
                   lateral_stiffness=chain_stiffness([2.0, 0.5], [7.0]),
                   torsional_stiffness=chain_stiffness([0.3, 0.2], [0.9]))
    jt = ch.polar_inertia + ch.eccentric_mass * ch.eccentricity**2
    w2 = eig2(0.3 + 0.9, -0.9, 0.2 + 0.9, jt[0], jt[1])
    np.testing.assert_allclose(torsional_modes(ch).frequency_hz, np.sqrt(w2) / (2 * math.pi), rtol=1e-12)
    mt = ch.mass + ch.eccentric_mass
    w2l = eig2(2.0 + 7.0, -7.0, 0.5 + 7.0, mt[0], mt[1])
    np.testing.assert_allclose(lateral_modes(ch).frequency_hz, np.sqrt(w2l) / (2 * math.pi), rtol=1e-12)


def test_modes_cli_json_matches_closed_form():
    from drillwhirl.cli.main import main

    res = CliRunner().invoke(main, ["modes", "paper-two-disc", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    mt, jt = M + m, J + m * e**2
    np.testing.assert_allclose(out["lateral_hz"], np.sqrt(eig2(K1 + KC, -KC, K2 + KC, mt, mt)) / (2 * math.pi), rtol=1e-12)
    np.testing.assert_allclose(out["torsional_hz"], np.sqrt(eig2(KT1 + KTC, -KTC, KT2 + KTC, jt, jt)) / (2 * math.pi),
                               rtol=1e-12)
    np.testing.assert_allclose(out["lateral_shapes"], [[1.0, 1.0], [1.0, -1.0]], atol=1e-12)


# ----------------------------------------------------------------------------- tuning
def _modal_forces(chain):
    """Modal unbalance forces f_r = Σ_i φ_{r,i} m_i e_i e^{iφ_i} on the M-normalised
    lateral modes, computed here from an independent eigen-solve."""
    import scipy.linalg

    _, v = scipy.linalg.eigh(chain.lateral_stiffness, np.diag(chain.lateral_mass))
    return v.T @ (chain.unbalance * np.exp(1j * np.asarray(chain.phase, float)))


@pytest.mark.parametrize("mode, phases", [(1, [0.0, 0.0]), (2, [0.0, math.pi])])
def test_mode_tuning_paper_case(paper_chain, mode, phases):
    tuned = tune_to_mode(paper_chain, mode)
    np.testing.assert_allclose(np.mod(tuned.phase, 2 * math.pi), phases, atol=1e-12)
    # eccentric masses (hence M + m and the modes) unchanged, total unbalance Σ m e kept
    np.testing.assert_array_equal(tuned.eccentric_mass, paper_chain.eccentric_mass)
    assert math.isclose(tuned.unbalance.sum(), 2 * m * e, rel_tol=1e-12)
    f = np.abs(_modal_forces(tuned))
    other = 1 - (mode - 1)
    assert f[other] < 1e-12 * f[mode - 1]
    part = modal_participation(tuned)
    assert part[other] < 1e-12
    assert abs(part[mode - 1] - 1.0) < 1e-12


def test_mode_tuning_unequal_masses():
    """Force pattern ∝ M φ_n: with unequal masses the eccentricities differ, and the
    off-target modal force still vanishes (M-orthogonality)."""
    ch = DiscChain(mass=np.array([1.0, 2.5]), eccentric_mass=np.array([0.05, 0.05]), eccentricity=np.array([0.05, 0.05]),
                   phase=np.zeros(2), polar_inertia=np.array([0.0025, 0.0025]), lateral_damping=np.zeros(2),
                   torsional_damping=np.zeros(2), radius=np.array([0.05, 0.05]), clearance=np.array([0.01, 0.01]),
                   lateral_stiffness=chain_stiffness([1.0, 3.0], [10.0]), torsional_stiffness=chain_stiffness([0.5, 0], [0.5]))
    for mode in (1, 2):
        f = np.abs(_modal_forces(tune_to_mode(ch, mode)))
        assert f[2 - mode] < 1e-12 * f[mode - 1]


@pytest.mark.parametrize("bad", [0, 3, 1.5])
def test_mode_tuning_rejects_missing_mode(paper_chain, bad):
    with pytest.raises(InputError, match="excitation.excite_mode"):
        tune_to_mode(paper_chain, bad)
