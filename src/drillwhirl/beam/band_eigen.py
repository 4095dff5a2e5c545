r"""Lowest eigenpairs of banded symmetric pencils: :math:`K v = \lambda M v`.

:math:`K` symmetric (it may be indefinite: a buckled state has :math:`\lambda = \omega^2 < 0`),
:math:`M` symmetric positive definite, both in upper banded storage
(:mod:`drillwhirl.beam.banded`).

Method
------
1. **Congruence to unit mass diagonal**, :math:`S = \operatorname{diag}(M)^{-1/2}`:
   :math:`(SKS, SMS)` has the same eigenvalues and better-scaled entries (rotations and
   deflections mixed in one vector).
2. **Shift below the spectrum.** :math:`\sigma = 0` if :math:`K` is positive definite
   (its banded Cholesky factorisation succeeds), else :math:`\sigma = -\tau` with
   :math:`\tau` doubled from a small fraction of the stiffness scale until
   :math:`K - \sigma M` is positive definite (so :math:`\sigma < \lambda_1`).
3. **Shift-invert Lanczos** (ARPACK through :func:`scipy.sparse.linalg.eigsh`) on
   :math:`(K - \sigma M)^{-1} M`, whose largest eigenvalues :math:`1/(\lambda - \sigma)`
   are the lowest :math:`\lambda`; every application is one banded Cholesky solve,
   :math:`O(n k_d)` (the factor is computed once, :math:`O(n k_d^2)`).  The start vector is
   fixed, so equal inputs give equal outputs bit for bit.

Tiny problems (fewer than :data:`DENSE_BELOW` DOFs, or all modes wanted) go to the dense
LAPACK solver (:func:`scipy.linalg.eigh` with ``subset_by_index``), the reference the tests
compare with (measured: the Lanczos route is faster from about 100 DOFs, even for a third of
the modes).

Accuracy: the lowest eigenvalues come out to about :math:`\varepsilon\,\lambda_{\max}`
absolutely, with :math:`\lambda_{\max}` the stiffest element's eigenvalue -- the
conditioning of the assembled matrices themselves (:math:`\varepsilon (L/l)^4` relative
for a span of :math:`L/l` elements), shared by every solver.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.linalg.lapack as lapack
from numpy.typing import NDArray
from scipy.sparse.linalg import LinearOperator, eigsh

from .banded import band_matvec, band_scale, band_to_dense

__all__ = ["DENSE_BELOW", "banded_lowest", "positive_definite"]

#: Below this many DOFs the dense solver is used.
DENSE_BELOW = 60


def positive_definite(ab: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """The upper banded Cholesky factor of ``ab`` if it is positive definite, else None."""
    try:
        return sla.cholesky_banded(ab, lower=False, check_finite=False)
    except np.linalg.LinAlgError:
        return None


def _shifted(a: NDArray, b: NDArray, sigma: float) -> NDArray:
    out = a.copy()
    kb = b.shape[0] - 1
    out[-(kb + 1):] -= sigma * b
    return out


def _shift_below(a: NDArray, b: NDArray) -> tuple[float, NDArray]:
    """(σ, Cholesky factor of A − σB) with σ below the lowest eigenvalue."""
    c = positive_definite(a)
    if c is not None:
        return 0.0, c
    tau = 1e-8 * float(np.max(np.abs(a[-1])))
    for _ in range(200):
        c = positive_definite(_shifted(a, b, -tau))
        if c is not None:
            return -tau, c
        tau *= 2.0
    raise np.linalg.LinAlgError("no shift makes K - sigma M positive definite")  # pragma: no cover


def banded_lowest(a_band: NDArray[np.float64], b_band: NDArray[np.float64], k: int, *,
                  vectors: bool = False) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    r"""The ``k`` lowest eigenpairs of :math:`A v = \lambda B v` (banded storage).

    Parameters
    ----------
    a_band : ndarray (ka + 1, n)
        Symmetric :math:`A`: ``a_band[ka + i - j, j] = A[i, j]`` (e.g. stiffness, N/m ...).
    b_band : ndarray (kb + 1, n), kb <= ka
        Symmetric positive definite :math:`B` (e.g. consistent mass).
    k : int
        Number of eigenpairs, ``1 <= k <= n`` (fewer are returned if ``n < k``).
    vectors : bool
        Also return the eigenvectors, :math:`B`-orthonormal.

    Returns
    -------
    w : ndarray (k,)
        Eigenvalues (units of :math:`A/B`, rad²/s² for stiffness over mass), ascending.
    v : ndarray (n, k) or None
    """
    n = a_band.shape[1]
    k = int(min(k, n))
    if k < 1:
        return np.empty(0), (np.empty((n, 0)) if vectors else None)
    bd = b_band[-1]
    if np.any(~(bd > 0)):
        raise np.linalg.LinAlgError("B is not positive definite (non-positive diagonal)")
    s = 1.0 / np.sqrt(bd)
    a, b = band_scale(a_band, s), band_scale(b_band, s)
    if n < DENSE_BELOW or k >= n - 1:
        res = sla.eigh(band_to_dense(a), band_to_dense(b), subset_by_index=[0, k - 1], eigvals_only=not vectors,
                       check_finite=False)
        w, y = (res, None) if not vectors else res
    else:
        sigma, c = _shift_below(a, b)
        op = LinearOperator((n, n), matvec=lambda x: lapack.dpbtrs(c, x)[0], dtype=float)
        mop = LinearOperator((n, n), matvec=lambda x: band_matvec(b, np.ravel(x)), dtype=float)
        kop = LinearOperator((n, n), matvec=lambda x: band_matvec(a, np.ravel(x)), dtype=float)
        v0 = np.cos(np.linspace(0.0, 3.0, n)) + 1.0          # fixed start: reproducible
        ncv = min(n, max(2 * k + 1, 20) if k < 30 else k + k // 2 + 4)   # measured: fewer restarts than 2k+1
        out = eigsh(kop, k=k, M=mop, sigma=sigma, OPinv=op, which="LM", v0=v0, tol=0.0, ncv=ncv,
                    return_eigenvectors=vectors)
        w, y = (out, None) if not vectors else out
        order = np.argsort(w)
        w = w[order]
        y = None if y is None else y[:, order]
    w = np.asarray(w, dtype=float)
    return w, (None if y is None else s[:, None] * y)
