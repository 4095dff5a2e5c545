"""Beam physics: closed-form beams, convergence rates, geometric stiffness, minimum hook load.

Tolerances come from the method: Hermite elements with consistent mass have eigenvalue
errors O(h^4) (about 1e-5 relative for mode 5 on 20 elements), so 0.1 % is a loose but
meaningful bound; the buckling load is a Rayleigh-Ritz eigenvalue of the same order.
"""
import math

import numpy as np
import pytest
import scipy.linalg as sla

from drillwhirl import load_string
from drillwhirl.beam import (
    DrillString,
    Section,
    assemble,
    build_parts,
    frequency_sweep,
    lowest_eigenvalue,
    min_hook_load,
    natural_frequencies,
)

E, G = 210e9, 77e9
DO, DI, RHO, L = 0.2286, 0.0762, 8050.0, 300.0
EI = E * math.pi / 64 * (DO**4 - DI**4)
RA = RHO * math.pi / 4 * (DO**2 - DI**2)
P_EULER = math.pi**2 * EI / L**2


def uniform(elements=20, top="pinned", bottom="pinned", g=0.0) -> DrillString:
    """One uniform section; with g = 0 the axial force equals the hook load everywhere."""
    sec = Section("pipe", L, DO, DI, RHO, E, G)
    return DrillString((sec,), elements=elements, gravity_m_s2=g, top=top, bottom=bottom)


def analytic_pinned_hz(n, tension=0.0):
    k = n * math.pi / L
    return math.sqrt(k**4 * EI / RA + k**2 * tension / RA) / (2 * math.pi)


@pytest.fixture(scope="module")
def paper():
    return load_string("paper-drillstring")


# ----------------------------------------------------------------- closed-form beams
def test_pinned_pinned_frequencies():
    f = natural_frequencies(uniform(), 0.0, 5).frequency_hz
    exact = [analytic_pinned_hz(n) for n in range(1, 6)]
    np.testing.assert_allclose(f, exact, rtol=1e-3)


@pytest.mark.parametrize("tension_over_euler", [0.5, 3.0, 20.0])
def test_pinned_pinned_under_uniform_tension(tension_over_euler):
    t = tension_over_euler * P_EULER
    f = natural_frequencies(uniform(), t, 5).frequency_hz
    exact = [analytic_pinned_hz(n, t) for n in range(1, 6)]
    np.testing.assert_allclose(f, exact, rtol=1e-3)


@pytest.mark.parametrize("geometric", ["exact", "averaged"])
def test_euler_load_pinned_pinned(geometric):
    # uniform compression: hook load H = -P (pushing down at the top), g = 0
    h = min_hook_load(uniform(), geometric=geometric)
    assert -h == pytest.approx(P_EULER, rel=1e-3)
    # and the frequency formula holds in compression too, below the Euler load
    f = natural_frequencies(uniform(), -0.5 * P_EULER, 2).frequency_hz
    np.testing.assert_allclose(f, [analytic_pinned_hz(n, -0.5 * P_EULER) for n in (1, 2)],
                               rtol=1e-3)


@pytest.mark.parametrize(
    "top,bottom,factor",
    [("clamped", "clamped", 4.0), ("clamped", "pinned", 2.0457946),  # (4.4934/pi)^2
     ("clamped", "free", 0.25), ("free", "clamped", 0.25)],
)
def test_euler_load_other_boundary_conditions(top, bottom, factor):
    h = min_hook_load(uniform(top=top, bottom=bottom))
    assert -h == pytest.approx(factor * P_EULER, rel=1e-3)


def test_free_free_rigid_translation_is_deflated():
    s = uniform(top="free", bottom="free")
    r = natural_frequencies(s, 0.0, 3)
    f = r.frequency_hz
    # rigid translation and (at H = 0) rigid rotation: omega^2 = 0 up to round-off
    assert np.all(np.abs(r.omega2[:2]) < 1e-9 * r.omega2[2])
    # elastic first mode of a free-free beam: (4.730/L)^2 sqrt(EI/rhoA)
    fe = (4.730040745 / L) ** 2 * math.sqrt(EI / RA) / (2 * math.pi)
    assert f[2] == pytest.approx(fe, rel=1e-3)
    # buckling of a free-free column under end compression is the pinned-pinned load
    # (the rigid rotation becomes unstable at once) -> H_min = 0 for the rotation mode
    assert min_hook_load(s) == pytest.approx(0.0, abs=1e-9 * P_EULER)


def test_static_point_load_is_nodally_exact():
    # Hermite elements reproduce the cubic static solution: w(L/2) = P L^3 / (48 EI)
    a = assemble(uniform(), 0.0)
    node = a.mesh.node_at(L / 2)
    f = np.zeros(a.K.shape[0])
    f[a.translation_rows([node])[0]] = 1.0e4
    w = np.linalg.solve(a.K, f)[a.translation_rows([node])[0]]
    assert w == pytest.approx(1.0e4 * L**3 / (48 * EI), rel=1e-10)


# ----------------------------------------------------------------- convergence rates
def _slope(hs, errs):
    return np.polyfit(np.log(hs), np.log(errs), 1)[0]


def test_first_frequency_converges_at_fourth_order():
    exact = analytic_pinned_hz(1)
    ns = np.array([4, 6, 8, 12, 16])
    errs = [natural_frequencies(uniform(n), 0.0, 1).frequency_hz[0] / exact - 1 for n in ns]
    assert all(e > 0 for e in errs)  # Rayleigh-Ritz with consistent mass: upper bounds
    assert _slope(L / ns, errs) == pytest.approx(4.0, abs=0.3)


def test_euler_load_converges_at_fourth_order():
    ns = np.array([2, 3, 4, 6, 8])
    errs = [-min_hook_load(uniform(n)) / P_EULER - 1 for n in ns]
    assert all(e > 0 for e in errs)
    assert _slope(L / ns, errs) == pytest.approx(4.0, abs=0.3)


# ----------------------------------------------------------------- averaged vs exact
def test_averaged_equals_exact_for_uniform_force():
    s = uniform()
    pa = build_parts(s, geometric="averaged")
    pe = build_parts(s, geometric="exact")
    scale = np.abs(pe.Kg1).max()
    np.testing.assert_allclose(pa.Kg1, pe.Kg1, rtol=0, atol=4 * np.finfo(float).eps * scale)
    np.testing.assert_array_equal(pa.Kg0, 0.0)  # g = 0: no self-weight part
    fa = frequency_sweep(None, [-0.5 * P_EULER, 0.0, 2 * P_EULER], parts=pa).frequency_hz
    fe = frequency_sweep(None, [-0.5 * P_EULER, 0.0, 2 * P_EULER], parts=pe).frequency_hz
    np.testing.assert_allclose(fa, fe, rtol=1e-12)


def test_averaged_and_exact_differ_for_self_weight_and_converge_together(paper):
    ns = [20, 40, 80, 160]
    he = np.array([min_hook_load(paper, elements=n) for n in ns])
    ha = np.array([min_hook_load(paper, elements=n, geometric="averaged") for n in ns])
    d = he - ha
    assert abs(d[0]) > 1e-3 * he[0]  # clearly different on the paper's 20 elements
    # the averaged force is the midpoint rule in int N w'^2 dz: O(h^2) per string
    order = np.log2(d[:-1] / d[1:])
    np.testing.assert_allclose(order, 2.0, atol=0.2)
    # the exact matrix converges faster (O(h^4)) to the same limit
    de = np.abs(np.diff(he))
    assert np.all(np.log2(de[:-1] / de[1:]) > 3.5)
    assert abs(d[-1]) < abs(d[0]) / 40
    # frequencies at a hook load in the stable range behave the same way
    fe = [natural_frequencies(paper, 3.0e6, elements=n).frequency_hz for n in ns]
    fa = [natural_frequencies(paper, 3.0e6, elements=n, geometric="averaged").frequency_hz
          for n in ns]
    df = [np.abs(e - a).max() for e, a in zip(fe, fa)]
    assert df[0] > 0 and all(x > y for x, y in zip(df, df[1:]))


# ----------------------------------------------------------------- minimum hook load
@pytest.fixture(scope="module")
def hmins(paper):
    return {n: min_hook_load(paper, elements=n) for n in (20, 40, 80, 160)}


def test_min_hook_load_converges(hmins):
    h = np.array(list(hmins.values()))
    d = np.abs(np.diff(h))
    assert np.all(d[1:] < d[:-1] / 8)  # O(h^4): a factor 16 per halving
    assert d[-1] < 1e-5 * h[-1]


def test_min_hook_load_lies_between_zero_and_the_string_weight(paper, hmins):
    from drillwhirl.beam import string_weight

    # the string must be in compression somewhere to buckle, and the collar alone
    # (all of it compressed only below H = pipe weight) is far from buckling
    w = string_weight(paper)
    for h in hmins.values():
        assert 0.0 < h < w


@pytest.mark.parametrize("n", [20, 160])
def test_min_hook_load_cross_check(paper, hmins, n):
    parts = build_parts(paper, elements=n)
    h = hmins[n]
    lam_a = lowest_eigenvalue(parts, h * (1 + 1e-3))
    lam_b = lowest_eigenvalue(parts, h * (1 + 1e-2))
    assert lam_a > 0
    # omega_1^2 is smooth in H and zero at H_min: linear near the root
    assert lam_a / lam_b == pytest.approx(0.1, rel=0.1)
    f1 = natural_frequencies(None, h * (1 + 1e-3), 1, parts=parts).frequency_hz[0]
    f1_far = natural_frequencies(None, 2 * h, 1, parts=parts).frequency_hz[0]
    assert 0 < f1 < 0.1 * f1_far
    # below H_min the stiffness is indefinite
    k = assemble(paper, h * (1 - 1e-3), parts=parts).K
    ev = sla.eigvalsh(k)
    assert ev[0] < 0 < ev[-1]
    k_above = assemble(paper, h * (1 + 1e-3), parts=parts).K
    assert sla.eigvalsh(k_above)[0] > 0
    # the bracketed root of omega_1^2(H) gives the same load
    assert min_hook_load(parts=parts, method="brentq") == pytest.approx(h, rel=1e-9)


@pytest.mark.parametrize("solver", ["subset", "batched"])
def test_frequency_sweep_matches_per_hook_load_eigh(paper, solver):
    h = np.linspace(1.0e6, 4.0e6, 7)
    parts = build_parts(paper)
    f = frequency_sweep(None, h, 5, parts=parts, solver=solver)
    for i, hh in enumerate(h):
        a = assemble(paper, hh, parts=parts)
        w2 = sla.eigh(a.K, a.M, eigvals_only=True)[:5]
        np.testing.assert_allclose(f.omega2[i], w2, rtol=1e-9, atol=1e-12 * abs(w2).max())
        # mode vectors solve the eigenproblem and are mass-normalised
        q = f.vectors[i][a.free_dofs]
        np.testing.assert_allclose(a.K @ q, a.M @ q * f.omega2[i], atol=1e-7 * abs(a.K).max())
        np.testing.assert_allclose(q.T @ a.M @ q, np.eye(5), atol=1e-9)


def test_frequencies_increase_with_hook_load(paper):
    f = frequency_sweep(paper, np.linspace(1.0e6, 5.0e6, 41), 5).frequency_hz
    assert np.all(np.diff(f, axis=0) > 0)


def test_extra_nodes_are_exact_and_harmless():
    s = uniform()
    z = [37.5, 151.2, 222.0]
    p = build_parts(s, extra_nodes_m=z)
    assert p.mesh.n_elements == 23
    for zz in z:
        assert p.mesh.z_nodes[p.mesh.node_at(zz)] == pytest.approx(zz, abs=1e-12)
    f = natural_frequencies(None, 0.0, 5, parts=p).frequency_hz
    np.testing.assert_allclose(f, [analytic_pinned_hz(n) for n in range(1, 6)], rtol=1e-3)
