r"""Symmetric banded storage of finite-element matrices.

A beam's matrices couple only the DOFs of neighbouring nodes: with the DOFs numbered node
by node, :math:`A_{ij} = 0` for :math:`|i - j| > k_d` (half-bandwidth :math:`k_d = 3` for
Hermite beam elements, :math:`1` for bar elements).  Storing the upper band only,

.. math::

    \mathtt{ab}[k_d + i - j,\ j] = A_{ij}, \qquad \max(0, j - k_d) \le i \le j,

(LAPACK's and :func:`scipy.linalg.cholesky_banded`'s "upper" form), an ``n``-DOF matrix
takes :math:`(k_d + 1)\,n` numbers, a Cholesky factorisation costs :math:`O(n k_d^2)` and
the generalised eigenvalues in an interval :math:`O(n k_d^2)` plus :math:`O(n)` per
eigenvalue (:mod:`drillwhirl.beam.band_eigen`).  This is what lets a 1000-node assembly be
solved at many weights on bit in well under a second, where dense matrices cost
:math:`O(n^3)` per solve.

:func:`assemble_banded` adds element matrices into this storage directly, keeping only the
DOFs marked free (removing DOFs -- supports, boundary conditions -- renumbers the rest in
order, so the band never widens).  The dense assembly of the paper string
(:func:`drillwhirl.beam.assembly.assemble_global`) and this one add the same element
matrices; :func:`band_to_dense` converts for cross-checks.
"""
from __future__ import annotations

import numpy as np
from .._jit import njit
from numpy.typing import ArrayLike, NDArray

__all__ = ["free_numbering", "assemble_banded", "band_to_dense", "dense_to_band", "band_matvec", "band_scale",
           "band_fix", "band_general"]


def free_numbering(keep: ArrayLike) -> NDArray[np.int64]:
    """New index of every DOF after removing those with ``keep == False`` (-1 there)."""
    k = np.asarray(keep, dtype=bool)
    out = np.full(k.size, -1, dtype=np.int64)
    out[k] = np.arange(int(k.sum()))
    return out


def assemble_banded(element_matrices: NDArray[np.float64], element_dofs: NDArray[np.int64],
                    numbering: NDArray[np.int64], kd: int | None = None) -> NDArray[np.float64]:
    """Add element matrices into upper banded storage on the kept DOFs.

    Parameters
    ----------
    element_matrices : ndarray (n_elements, d, d)
        Symmetric element matrices.
    element_dofs : ndarray of int (n_elements, d)
        Global DOF of each element row/column.
    numbering : ndarray of int (n_dofs,)
        New index of each global DOF, -1 for a removed DOF (:func:`free_numbering`).
    kd : int, optional
        Half-bandwidth; default ``d - 1`` (consecutive DOFs per element).

    Returns
    -------
    ndarray (kd + 1, n_kept)
        ``ab[kd + i - j, j] = A[i, j]`` for ``i <= j``.
    """
    e = np.asarray(element_matrices, dtype=float)
    d = e.shape[-1]
    kd = d - 1 if kd is None else int(kd)
    n = int(numbering.max()) + 1 if numbering.size else 0
    rows = numbering[element_dofs][:, :, None].repeat(d, axis=2)      # new i of entry (a, b)
    cols = numbering[element_dofs][:, None, :].repeat(d, axis=1)      # new j
    ok = (rows >= 0) & (cols >= 0) & (rows <= cols)
    if np.any(cols[ok] - rows[ok] > kd):
        raise ValueError("element couples DOFs further apart than the half-bandwidth")
    ab = np.zeros((kd + 1, max(n, 0)))
    np.add.at(ab, (kd + rows[ok] - cols[ok], cols[ok]), e[ok])
    return ab


def band_to_dense(ab: NDArray[np.float64]) -> NDArray[np.float64]:
    """The full symmetric matrix of upper banded storage ``ab``."""
    kd, n = ab.shape[0] - 1, ab.shape[1]
    a = np.zeros((n, n))
    for r in range(kd + 1):
        off = kd - r
        j = np.arange(off, n)
        a[j - off, j] = ab[r, off:]
        a[j, j - off] = ab[r, off:]
    return a


def dense_to_band(a: NDArray[np.float64], kd: int) -> NDArray[np.float64]:
    """Upper banded storage of the symmetric matrix ``a`` with half-bandwidth ``kd``
    (entries outside the band are dropped: the caller knows they are zero)."""
    n = a.shape[0]
    ab = np.zeros((kd + 1, n))
    for r in range(kd + 1):
        off = kd - r
        j = np.arange(off, n)
        ab[r, off:] = a[j - off, j]
    return ab


@njit(cache=True)
def _matvec(ab, x, y):
    kd = ab.shape[0] - 1
    n = ab.shape[1]
    for j in range(n):
        y[j] += ab[kd, j] * x[j]
        for off in range(1, min(kd, j) + 1):
            a = ab[kd - off, j]                 # A[j - off, j]
            y[j - off] += a * x[j]
            y[j] += a * x[j - off]


def band_matvec(ab: NDArray[np.float64], x: NDArray[np.float64]) -> NDArray[np.float64]:
    """:math:`y = A x` for symmetric ``A`` in upper banded storage (compiled loop)."""
    y = np.zeros(ab.shape[1])
    _matvec(np.ascontiguousarray(ab, dtype=float), np.ascontiguousarray(x, dtype=float), y)
    return y


def band_scale(ab: NDArray[np.float64], s: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""Banded storage of :math:`S A S` with :math:`S = \operatorname{diag}(s)` (a congruence:
    eigenvalues of pencils and definiteness are unchanged)."""
    kd = ab.shape[0] - 1
    out = ab * s[None, :]
    for off in range(1, kd + 1):
        out[kd - off, off:] *= s[:-off]
    out[kd] *= s
    return out


def band_fix(ab: NDArray[np.float64], fixed: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Copy of ``ab`` with the rows and columns of the ``fixed`` DOFs zeroed and their
    diagonal kept: the matrix of the system in which those DOFs are prescribed (their
    equations decouple, the band is unchanged, and it is positive definite iff the block
    of the other DOFs is)."""
    kd = ab.shape[0] - 1
    out = ab.copy()
    for off in range(1, kd + 1):
        hit = fixed[:-off] | fixed[off:]            # entry (j - off, j)
        out[kd - off, off:][hit] = 0.0
    return out


def band_general(ab: NDArray[np.float64]) -> NDArray[np.float64]:
    """General band storage ``(2 kd + 1, n)`` of the symmetric matrix in upper storage ``ab``
    (the layout of :func:`scipy.linalg.solve_banded` with ``(l, u) = (kd, kd)``), for
    indefinite systems (LU with partial pivoting)."""
    kd, n = ab.shape[0] - 1, ab.shape[1]
    out = np.zeros((2 * kd + 1, n))
    out[:kd + 1] = ab
    for o in range(1, kd + 1):
        out[kd + o, :n - o] = ab[kd - o, o:]
    return out
