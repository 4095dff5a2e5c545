r"""Element matrices of the planar Euler--Bernoulli Hermite beam element.

Every function here is a pure function of section properties and element length; it
knows nothing about meshes, boundary conditions or hook loads.  All arguments broadcast
(scalars or arrays of shape ``(n_elements,)``) and the result has shape ``(..., 4, 4)``.

Degrees of freedom of an element of length :math:`l`, ordered
:math:`q = (w_1, \theta_1, w_2, \theta_2)` with :math:`w` the lateral deflection (m) and
:math:`\theta = \mathrm{d}w/\mathrm{d}z` the rotation (rad).  With
:math:`\xi = (z - z_1)/l \in [0, 1]` the cubic Hermite shape functions are

.. math::

    N_1 = 1 - 3\xi^2 + 2\xi^3,\quad N_2 = l(\xi - 2\xi^2 + \xi^3),\quad
    N_3 = 3\xi^2 - 2\xi^3,\quad N_4 = l(-\xi^2 + \xi^3),

and :math:`w(z) = N(\xi)^\mathsf{T} q`.  The three energies that define the matrices are

.. math::

    U_b = \tfrac12 \int EI\, w''^2 \,\mathrm{d}z,\qquad
    T = \tfrac12 \int \rho A\, \dot w^2 \,\mathrm{d}z,\qquad
    U_g = \tfrac12 \int N(z)\, w'^2 \,\mathrm{d}z,

with :math:`N(z)` the axial force, **tension positive**, so that tension stiffens:
:math:`K = K_e + K_g(N)`.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "hermite_shape",
    "stiffness_matrix",
    "mass_matrix",
    "geometric_matrix_uniform",
    "geometric_matrix_averaged",
    "geometric_matrix_exact",
    "geometric_matrix",
    "GEOMETRIC_CHOICES",
    "uniform_load_vector",
    "bar_stiffness_matrix",
    "bar_mass_matrix",
]

#: Accepted names of the geometric-stiffness formulation (``exact`` is the default).
GEOMETRIC_CHOICES = ("exact", "averaged")


def _l(length: ArrayLike) -> NDArray[np.float64]:
    return np.asarray(length, dtype=float)[..., None, None]


def hermite_shape(xi: ArrayLike, length: float) -> NDArray[np.float64]:
    r"""Cubic Hermite shape functions :math:`N(\xi)` at local coordinates ``xi``.

    Parameters
    ----------
    xi : array_like
        Local coordinates in [0, 1] (dimensionless).
    length : float
        Element length :math:`l` (m).

    Returns
    -------
    ndarray, shape ``(len(xi), 4)``
        :math:`[N_1, N_2, N_3, N_4]`; :math:`N_2, N_4` carry a factor :math:`l` (m) so that
        :math:`w = N q` is in metres when :math:`q = (w_1, \theta_1, w_2, \theta_2)`.
    """
    x = np.atleast_1d(np.asarray(xi, dtype=float))
    return np.stack(
        [
            1.0 - 3.0 * x**2 + 2.0 * x**3,
            length * (x - 2.0 * x**2 + x**3),
            3.0 * x**2 - 2.0 * x**3,
            length * (-(x**2) + x**3),
        ],
        axis=-1,
    )


def stiffness_matrix(ei: ArrayLike, length: ArrayLike) -> NDArray[np.float64]:
    r"""Bending stiffness matrix :math:`K_e` (N/m, N, N m in the w/θ blocks).

    .. math::

        K_e = \frac{EI}{l^3}\begin{bmatrix}
            12 & 6l & -12 & 6l\\ 6l & 4l^2 & -6l & 2l^2\\
            -12 & -6l & 12 & -6l\\ 6l & 2l^2 & -6l & 4l^2 \end{bmatrix}

    Parameters
    ----------
    ei : array_like
        Bending stiffness :math:`EI` (N m²).
    length : array_like
        Element length :math:`l` (m).
    """
    l = _l(length)
    c = np.asarray(ei, dtype=float)[..., None, None] / l**3
    one = np.ones_like(l)
    m = np.block(
        [
            [12 * one, 6 * l, -12 * one, 6 * l],
            [6 * l, 4 * l**2, -6 * l, 2 * l**2],
            [-12 * one, -6 * l, 12 * one, -6 * l],
            [6 * l, 2 * l**2, -6 * l, 4 * l**2],
        ]
    )
    return c * m


def mass_matrix(rho_a: ArrayLike, length: ArrayLike) -> NDArray[np.float64]:
    r"""Consistent mass matrix :math:`M_e` (kg, kg m, kg m²).

    .. math::

        M_e = \frac{\rho A\, l}{420}\begin{bmatrix}
            156 & 22l & 54 & -13l\\ 22l & 4l^2 & 13l & -3l^2\\
            54 & 13l & 156 & -22l\\ -13l & -3l^2 & -22l & 4l^2 \end{bmatrix}

    Parameters
    ----------
    rho_a : array_like
        Mass per unit length :math:`\rho A` (kg/m).
    length : array_like
        Element length :math:`l` (m).
    """
    l = _l(length)
    c = np.asarray(rho_a, dtype=float)[..., None, None] * l / 420.0
    one = np.ones_like(l)
    m = np.block(
        [
            [156 * one, 22 * l, 54 * one, -13 * l],
            [22 * l, 4 * l**2, 13 * l, -3 * l**2],
            [54 * one, 13 * l, 156 * one, -22 * l],
            [-13 * l, -3 * l**2, -22 * l, 4 * l**2],
        ]
    )
    return c * m


def geometric_matrix_uniform(force: ArrayLike, length: ArrayLike) -> NDArray[np.float64]:
    r"""Geometric stiffness for a uniform axial force :math:`f` (paper Eq. 18).

    .. math::

        K_g = \frac{f}{30 l}\begin{bmatrix}
            36 & 3l & -36 & 3l\\ 3l & 4l^2 & -3l & -l^2\\
            -36 & -3l & 36 & -3l\\ 3l & -l^2 & -3l & 4l^2 \end{bmatrix}

    Parameters
    ----------
    force : array_like
        Axial force :math:`f` (N), tension positive.
    length : array_like
        Element length :math:`l` (m).
    """
    l = _l(length)
    c = np.asarray(force, dtype=float)[..., None, None] / (30.0 * l)
    one = np.ones_like(l)
    m = np.block(
        [
            [36 * one, 3 * l, -36 * one, 3 * l],
            [3 * l, 4 * l**2, -3 * l, -(l**2)],
            [-36 * one, -3 * l, 36 * one, -3 * l],
            [3 * l, -(l**2), -3 * l, 4 * l**2],
        ]
    )
    return c * m


def geometric_matrix_averaged(
    force_1: ArrayLike, force_2: ArrayLike, length: ArrayLike
) -> NDArray[np.float64]:
    r"""Paper's choice: Eq. 18 with the element force :math:`f_e = (f_1 + f_2)/2`.

    Parameters
    ----------
    force_1, force_2 : array_like
        Axial force at the upper and lower node (N), tension positive.
    length : array_like
        Element length (m).
    """
    f = 0.5 * (np.asarray(force_1, dtype=float) + np.asarray(force_2, dtype=float))
    return geometric_matrix_uniform(f, length)


def geometric_matrix_exact(
    force_1: ArrayLike, force_2: ArrayLike, length: ArrayLike
) -> NDArray[np.float64]:
    r"""Consistent geometric stiffness for an axial force linear inside the element.

    With :math:`f(\xi) = f_1 (1-\xi) + f_2 \xi`, integrating
    :math:`K_g = \int_0^l f\, N'\,N'^\mathsf{T}\,\mathrm{d}z` exactly gives

    .. math::

        K_g = \frac{f_1}{60 l}\begin{bmatrix}
            36 & 0 & -36 & 6l\\ 0 & 6l^2 & 0 & -l^2\\
            -36 & 0 & 36 & -6l\\ 6l & -l^2 & -6l & 2l^2 \end{bmatrix}
        + \frac{f_2}{60 l}\begin{bmatrix}
            36 & 6l & -36 & 0\\ 6l & 2l^2 & -6l & -l^2\\
            -36 & -6l & 36 & 0\\ 0 & -l^2 & 0 & 6l^2 \end{bmatrix}.

    For :math:`f_1 = f_2` it reduces to Eq. 18 (the two halves add up to it).  As the
    axial force of a string under self-weight is linear inside each section, this matrix
    is exact for the Hermite interpolation.

    Parameters
    ----------
    force_1, force_2 : array_like
        Axial force at the upper and lower node (N), tension positive.
    length : array_like
        Element length (m).
    """
    l = _l(length)
    f1 = np.asarray(force_1, dtype=float)[..., None, None]
    f2 = np.asarray(force_2, dtype=float)[..., None, None]
    zero = np.zeros_like(l)
    one = np.ones_like(l)
    a = np.block(
        [
            [36 * one, zero, -36 * one, 6 * l],
            [zero, 6 * l**2, zero, -(l**2)],
            [-36 * one, zero, 36 * one, -6 * l],
            [6 * l, -(l**2), -6 * l, 2 * l**2],
        ]
    )
    b = np.block(
        [
            [36 * one, 6 * l, -36 * one, zero],
            [6 * l, 2 * l**2, -6 * l, -(l**2)],
            [-36 * one, -6 * l, 36 * one, zero],
            [zero, -(l**2), zero, 6 * l**2],
        ]
    )
    return (f1 * a + f2 * b) / (60.0 * l)


def geometric_matrix(
    force_1: ArrayLike, force_2: ArrayLike, length: ArrayLike, kind: str = "exact"
) -> NDArray[np.float64]:
    """Dispatch to :func:`geometric_matrix_exact` or :func:`geometric_matrix_averaged`.

    ``kind`` must be one of :data:`GEOMETRIC_CHOICES`; it is validated by the caller
    (:func:`drillwhirl.beam.assembly.check_geometric`).
    """
    if kind == "exact":
        return geometric_matrix_exact(force_1, force_2, length)
    if kind == "averaged":
        return geometric_matrix_averaged(force_1, force_2, length)
    raise ValueError(f"unknown geometric stiffness kind {kind!r}")


def uniform_load_vector(q: ArrayLike, length: ArrayLike) -> NDArray[np.float64]:
    r"""Consistent nodal load of a uniform lateral load :math:`q` (N/m) on a Hermite element.

    .. math::

        f_e = \int_0^l q\,N\,\mathrm{d}z = q\,l\,\Bigl[\tfrac12,\ \tfrac{l}{12},\ \tfrac12,\
        -\tfrac{l}{12}\Bigr]^\mathsf{T}

    (forces in N on :math:`w`, moments in N m on :math:`\theta`).  With it, nodal deflections
    of a uniform beam are exact (e.g. the mid-span sag :math:`5qL^4/384EI`).

    Returns
    -------
    ndarray, shape ``(..., 4)``
    """
    q = np.asarray(q, dtype=float)[..., None]
    l = np.asarray(length, dtype=float)[..., None]
    one = np.ones_like(l)
    return q * l * np.concatenate([0.5 * one, l / 12.0, 0.5 * one, -l / 12.0], axis=-1)


def bar_stiffness_matrix(stiffness: ArrayLike, length: ArrayLike) -> NDArray[np.float64]:
    r"""Two-node bar element (axial or torsional), linear shape functions.

    .. math::

        K_e = \frac{EA}{l}\begin{bmatrix} 1 & -1 \\ -1 & 1 \end{bmatrix}

    Parameters
    ----------
    stiffness : array_like
        :math:`EA` (N) for axial motion, :math:`GJ` (N m²) for torsion.
    length : array_like
        Element length :math:`l` (m).
    """
    l = _l(length)
    c = np.asarray(stiffness, dtype=float)[..., None, None] / l
    return c * np.array([[1.0, -1.0], [-1.0, 1.0]])


def bar_mass_matrix(inertia: ArrayLike, length: ArrayLike) -> NDArray[np.float64]:
    r"""Consistent mass of the two-node bar element.

    .. math::

        M_e = \frac{\mu\,l}{6}\begin{bmatrix} 2 & 1 \\ 1 & 2 \end{bmatrix}

    Parameters
    ----------
    inertia : array_like
        :math:`\mu`: mass per length (kg/m) for axial motion, polar mass moment of inertia
        per length :math:`\rho J` (kg m) for torsion.
    length : array_like
        Element length :math:`l` (m).

    Notes
    -----
    The frequencies of a uniform bar converge from above as :math:`O(h^2)`: for the
    fixed--free bar, :math:`f_k^h/f_k - 1 \approx (k_w h)^2/24`,
    :math:`k_w = (2k-1)\pi/2L`.
    """
    l = _l(length)
    c = np.asarray(inertia, dtype=float)[..., None, None] * l / 6.0
    return c * np.array([[2.0, 1.0], [1.0, 2.0]])
