"""Element matrices: symmetry, rigid-body null spaces, exact integrals."""
import numpy as np
import pytest

from drillwhirl.beam.elements import (
    geometric_matrix_averaged,
    geometric_matrix_exact,
    geometric_matrix_uniform,
    hermite_shape,
    mass_matrix,
    stiffness_matrix,
)

L_E = 2.7  # element length (m), deliberately not 1 so that powers of l are checked


def _quadrature(fun, n=8):
    """Gauss-Legendre on [0, 1]: exact for the polynomial integrands used below."""
    x, w = np.polynomial.legendre.leggauss(n)
    return sum(wi / 2 * fun((xi + 1) / 2) for xi, wi in zip(x, w))


def _dshape(xi, l, order):
    """Derivatives of the Hermite shape functions w.r.t. z, by the analytic polynomials."""
    c = np.array([[1, 0, -3, 2], [0, l, -2 * l, l], [0, 0, 3, -2], [0, 0, -l, l]], float)
    p = [np.polynomial.Polynomial(ci).deriv(order) for ci in c]
    return np.array([pi(xi) for pi in p]) / l**order


def test_shape_functions_interpolate_nodal_values():
    n = hermite_shape([0.0, 1.0], L_E)
    np.testing.assert_allclose(n, [[1, 0, 0, 0], [0, 0, 1, 0]], atol=1e-15)
    # rotation DOFs: slope of N at the ends
    np.testing.assert_allclose(_dshape(0.0, L_E, 1), [0, 1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(_dshape(1.0, L_E, 1), [0, 0, 0, 1], atol=1e-15)


def test_matrices_are_the_energy_integrals():
    ei, ra, f1, f2 = 3.1e7, 42.0, 2.5e5, -7.5e5
    k = _quadrature(lambda x: ei * np.outer(_dshape(x, L_E, 2), _dshape(x, L_E, 2)) * L_E)
    m = _quadrature(lambda x: ra * np.outer(hermite_shape(x, L_E)[0], hermite_shape(x, L_E)[0]) * L_E)
    g = _quadrature(lambda x: (f1 * (1 - x) + f2 * x)
                    * np.outer(_dshape(x, L_E, 1), _dshape(x, L_E, 1)) * L_E)
    np.testing.assert_allclose(stiffness_matrix(ei, L_E), k, rtol=1e-12, atol=1e-12 * abs(k).max())
    np.testing.assert_allclose(mass_matrix(ra, L_E), m, rtol=1e-12, atol=1e-12 * abs(m).max())
    np.testing.assert_allclose(geometric_matrix_exact(f1, f2, L_E), g, rtol=1e-12,
                               atol=1e-12 * abs(g).max())


def test_rigid_body_modes():
    trans = np.array([1.0, 0.0, 1.0, 0.0])
    rot = np.array([0.0, 1.0, L_E, 1.0])  # w = z
    k = stiffness_matrix(5e6, L_E)
    scale = np.abs(k).max() * L_E  # size of the terms that cancel (round-off bound)
    np.testing.assert_allclose(k @ trans, 0, atol=1e-14 * scale)
    np.testing.assert_allclose(k @ rot, 0, atol=1e-14 * scale)
    # total mass seen by a rigid translation
    assert trans @ mass_matrix(10.0, L_E) @ trans == pytest.approx(10.0 * L_E, rel=1e-14)
    # a unit rotation w' = 1 stores f * l in the geometric energy, a translation none
    g = geometric_matrix_exact(3.0, 5.0, L_E)
    assert rot @ g @ rot == pytest.approx(0.5 * (3.0 + 5.0) * L_E, rel=1e-13)
    np.testing.assert_allclose(g @ trans, 0, atol=1e-13)


def test_uniform_force_exact_equals_eq18_and_averaged():
    f = 1.234e6
    u = geometric_matrix_uniform(f, L_E)
    np.testing.assert_array_equal(geometric_matrix_averaged(f, f, L_E), u)
    np.testing.assert_allclose(geometric_matrix_exact(f, f, L_E), u, rtol=1e-15, atol=1e-16 * f)
    # Eq. 18 printed entries
    np.testing.assert_allclose(u * 30 * L_E / f, [[36, 3 * L_E, -36, 3 * L_E],
                                                  [3 * L_E, 4 * L_E**2, -3 * L_E, -L_E**2],
                                                  [-36, -3 * L_E, 36, -3 * L_E],
                                                  [3 * L_E, -L_E**2, -3 * L_E, 4 * L_E**2]],
                               rtol=1e-14)


def test_linear_force_exact_differs_from_averaged():
    a = geometric_matrix_averaged(1.0, 3.0, L_E)
    e = geometric_matrix_exact(1.0, 3.0, L_E)
    assert np.abs(e - a).max() > 1e-3 * np.abs(e).max()
    np.testing.assert_allclose(e, e.T, rtol=0, atol=1e-15)


def test_vectorised_over_elements():
    l = np.array([1.0, 2.0, 3.0])
    k = stiffness_matrix(np.array([1.0, 2.0, 3.0]), l)
    assert k.shape == (3, 4, 4)
    np.testing.assert_allclose(k[1], stiffness_matrix(2.0, 2.0))
    g = geometric_matrix_exact(np.array([1.0, 2.0, 3.0]), np.array([0.0, 1.0, 2.0]), l)
    np.testing.assert_allclose(g[2], geometric_matrix_exact(3.0, 2.0, 3.0))
