r"""Natural frequencies, mode shapes and the minimum hook load.

Free vibration of the string about its static (straight) state:

.. math::

    \bigl(K_e + K_{g0} + H K_{g1}\bigr)\,q = \omega^2 M q

on the free DOFs (see :mod:`drillwhirl.beam.assembly`).  Frequencies are reported in
Hz as the *signed* value :math:`f = \operatorname{sign}(\omega^2)\sqrt{|\omega^2|}/2\pi`:
a negative frequency marks an unstable (buckled) mode, :math:`\omega^2 < 0`.

**Many hook loads at once.**  With the Cholesky factor :math:`M = LL^\mathsf{T}` the
problem becomes the standard one :math:`(\tilde A + H \tilde B)\,u = \omega^2 u`,
:math:`\tilde A = L^{-1}(K_e + K_{g0})L^{-\mathsf{T}}`,
:math:`\tilde B = L^{-1}K_{g1}L^{-\mathsf{T}}`, :math:`q = L^{-\mathsf{T}} u`; the
transformed matrices are built once; then each hook load costs one matrix addition and
one partial symmetric eigen-solve (LAPACK ``syevr``, first ``n`` pairs only), or --
when many modes are wanted -- the stack over hook loads is diagonalised in one batched
``numpy.linalg.eigh`` call.

**Minimum hook load.**  :math:`K_{g1}` (unit uniform tension) is symmetric positive
semi-definite, :math:`q^\mathsf{T}K_{g1}q = \int w'^2\,\mathrm{d}z`, and its null space
is the rigid translation :math:`w \equiv \text{const}` (only present when neither end fixes
:math:`w`), which is also a null vector of :math:`K_e + K_{g0}`.  After deflating it
(restricting to the :math:`M`-orthogonal complement) :math:`K_{g1}` is positive definite
and the symmetric-definite generalised eigenproblem

.. math::

    (K_e + K_{g0})\,v = \mu\,K_{g1} v

has real eigenvalues :math:`\mu_i`.  In :math:`K_{g1}`-orthonormal coordinates
:math:`K(H)` has the eigenvalues :math:`\mu_i + H`, so :math:`K(H)` is positive definite
iff :math:`H > -\mu_{\min}`; hence

.. math::

    H_{\min} = -\mu_{\min},

the largest hook load at which :math:`K(H)` is singular, where the first frequency
reaches zero.  An independent route, used as a cross-check, is the bracketed root
(``brentq``) of :math:`\lambda_1(H) = \omega_1^2(H)`, which is nondecreasing in
:math:`H` because :math:`K_{g1} \succeq 0`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np
import scipy.linalg as sla
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from ..errors import InputError
from .assembly import Parts, assemble_parts
from .band_eigen import banded_lowest
from .banded import dense_to_band
from .meshing import Mesh, mesh as make_mesh
from .string import DrillString
from .axial import string_weight

__all__ = [
    "StringModes",
    "signed_frequency_hz",
    "build_parts",
    "frequency_sweep",
    "natural_frequencies",
    "min_hook_load",
    "lowest_eigenvalue",
]

_MIN_HOOK_METHODS = ("eigh", "brentq")


def signed_frequency_hz(omega2: ArrayLike) -> NDArray[np.float64]:
    r""":math:`\operatorname{sign}(\omega^2)\sqrt{|\omega^2|}/(2\pi)` (Hz) from :math:`\omega^2` (rad²/s²)."""
    w2 = np.asarray(omega2, dtype=float)
    return np.sign(w2) * np.sqrt(np.abs(w2)) / (2.0 * np.pi)


@dataclass(frozen=True, eq=False)
class StringModes:
    """Eigen-solution over one or several hook loads.

    Attributes
    ----------
    hook_load_n : ndarray (n_h,) or float
        Hook loads (N).
    omega2 : ndarray (n_h, n_modes) or (n_modes,)
        :math:`\\omega^2` (rad²/s²), ascending per hook load.
    frequency_hz : ndarray, same shape
        Signed frequency (Hz), negative where :math:`\\omega^2 < 0`.
    vectors : ndarray (n_h, n_dofs, n_modes) or (n_dofs, n_modes), or None
        Mode vectors on *all* global DOFs (zeros where constrained), mass-normalised
        (:math:`q^\\mathsf{T} M q = 1`).
    parts : Parts
        The matrices (and mesh) used.
    """

    hook_load_n: NDArray[np.float64] | float
    omega2: NDArray[np.float64]
    frequency_hz: NDArray[np.float64]
    vectors: NDArray[np.float64] | None
    parts: Parts

    @property
    def mesh(self) -> Mesh:
        return self.parts.mesh


def build_parts(
    string: DrillString,
    *,
    geometric: str = "exact",
    elements: int | None = None,
    extra_nodes_m: Iterable[float] | None = None,
) -> Parts:
    """Mesh ``string`` and assemble its hook-load independent matrices."""
    if elements is not None:
        elements = _check_count(elements, "elements", minimum=len(string.sections))
    return assemble_parts(make_mesh(string, extra_nodes_m=extra_nodes_m, elements=elements),
                          geometric)


def _check_count(n, field: str, minimum: int = 1, maximum: int | None = None) -> int:
    bad = isinstance(n, bool) or not isinstance(n, (int, np.integer))
    if bad or n < minimum or (maximum is not None and n > maximum):
        rng = f">= {minimum}" if maximum is None else f"{minimum} <= n <= {maximum}"
        raise InputError(field, n, f"an integer {rng}")
    return int(n)


def _free(parts: Parts):
    r = parts.restrict
    return r(parts.Ke + parts.Kg0), r(parts.Kg1), r(parts.M)


def _sym(a):
    return 0.5 * (a + a.T)


def frequency_sweep(
    string: DrillString | None,
    hook_loads: ArrayLike,
    n_modes: int = 5,
    *,
    geometric: str = "exact",
    elements: int | None = None,
    extra_nodes_m: Iterable[float] | None = None,
    parts: Parts | None = None,
    vectors: bool = True,
    solver: str = "auto",
    chunk: int = 256,
) -> StringModes:
    """First ``n_modes`` frequencies (and mode vectors) at every hook load.

    Parameters
    ----------
    string : DrillString or None
        The string (ignored when ``parts`` is given).
    hook_loads : array_like (n_h,)
        Hook loads :math:`H` (N).
    n_modes : int
        Number of modes, 1 <= n_modes <= number of free DOFs.
    geometric : {"exact", "averaged"}
    elements, extra_nodes_m : optional
        Mesh options, see :func:`~drillwhirl.beam.meshing.mesh`.
    parts : Parts, optional
        Pre-assembled matrices (reused across calls).
    vectors : bool
        Also return mode vectors.
    solver : {"auto", "subset", "batched", "banded"}
        ``"subset"``: per hook load, LAPACK ``syevr`` for the first ``n_modes``
        eigenpairs only of the transformed matrix; ``"batched"``: one stacked
        ``numpy.linalg.eigh`` over all hook loads (all eigenpairs).  ``"auto"``:
        subset when ``4 n_modes < n_free`` (measured faster there), else batched.
        ``"banded"``: the banded solver of long assemblies
        (:func:`~drillwhirl.beam.band_eigen.banded_lowest`) on the banded pencil
        :math:`(K(H), M)` -- the same solver the BHA analyses use, for cross-checks.
    chunk : int
        Hook loads per batched ``eigh`` call (bounds memory).

    Returns
    -------
    StringModes
        Arrays with a leading hook-load axis.
    """
    if parts is None:
        parts = build_parts(string, geometric=geometric, elements=elements,
                            extra_nodes_m=extra_nodes_m)
    h = np.atleast_1d(np.asarray(hook_loads, dtype=float))
    if h.ndim != 1 or not np.all(np.isfinite(h)):
        raise InputError("hook_loads", hook_loads, "a finite 1-D sequence of forces in N")
    a, b, m = _free(parts)
    nf = a.shape[0]
    n_modes = _check_count(n_modes, "n_modes", 1, nf)
    lo = sla.cholesky(m, lower=True)
    linv = sla.solve_triangular(lo, np.eye(nf), lower=True)
    at = _sym(linv @ a @ linv.T)
    bt = _sym(linv @ b @ linv.T)
    w2 = np.empty((h.size, n_modes))
    vec = np.zeros((h.size, parts.mesh.n_dofs, n_modes)) if vectors else None
    if solver == "auto":
        solver = "subset" if 4 * n_modes < nf else "batched"
    if solver == "subset":
        # LAPACK syevr computes only the wanted eigenpairs of each (tiny) dense matrix
        for i, hh in enumerate(h):
            if vectors:
                ev, u = sla.eigh(at + hh * bt, subset_by_index=[0, n_modes - 1], driver="evr",
                                 check_finite=False)
                vec[i][parts.free_dofs] = linv.T @ u
            else:
                ev = sla.eigh(at + hh * bt, eigvals_only=True, driver="evr",
                              subset_by_index=[0, n_modes - 1], check_finite=False)
            w2[i] = ev
    elif solver == "batched":
        for s in range(0, h.size, chunk):
            hs = h[s:s + chunk]
            c = at[None, :, :] + hs[:, None, None] * bt[None, :, :]
            if vectors:
                ev, u = np.linalg.eigh(c)
                q = np.einsum("ji,hjk->hik", linv, u[:, :, :n_modes])  # L^-T u
                vec[s:s + chunk][:, parts.free_dofs, :] = q
            else:
                ev = np.linalg.eigvalsh(c)
            w2[s:s + chunk] = ev[:, :n_modes]
    elif solver == "banded":
        mb = dense_to_band(m, 3)
        for i, hh in enumerate(h):
            ev, q = banded_lowest(dense_to_band(a + hh * b, 3), mb, n_modes, vectors=vectors)
            w2[i] = ev
            if vectors:
                vec[i][parts.free_dofs] = q
    else:
        raise InputError("solver", solver, "one of auto, subset, batched, banded")
    return StringModes(hook_load_n=h, omega2=w2, frequency_hz=signed_frequency_hz(w2),
                 vectors=vec, parts=parts)


def natural_frequencies(
    string: DrillString | None,
    hook_load: float,
    n_modes: int = 5,
    *,
    geometric: str = "exact",
    elements: int | None = None,
    extra_nodes_m: Iterable[float] | None = None,
    parts: Parts | None = None,
) -> StringModes:
    """First ``n_modes`` bending frequencies (Hz) and mode vectors at one hook load (N).

    Same as :func:`frequency_sweep` with a single hook load, with the hook-load axis
    dropped (``frequency_hz`` has shape ``(n_modes,)``).
    """
    r = frequency_sweep(string, [hook_load], n_modes, geometric=geometric, elements=elements,
                        extra_nodes_m=extra_nodes_m, parts=parts)
    return StringModes(hook_load_n=float(r.hook_load_n[0]), omega2=r.omega2[0],
                 frequency_hz=r.frequency_hz[0], vectors=r.vectors[0], parts=r.parts)


def _deflated(parts: Parts):
    """(A, B, M) on the M-orthogonal complement of the null space of Kg1 (free DOFs)."""
    a, b, m = _free(parts)
    ev, evec = np.linalg.eigh(_sym(b))
    tol = 1e-10 * max(np.max(np.abs(ev)), np.finfo(float).tiny)
    null = evec[:, ev <= tol]
    if null.shape[1] == 0:
        return a, b, m
    # basis of {v : null^T M v = 0}
    c = null.T @ m  # (k, n)
    q = sla.null_space(c)
    return _sym(q.T @ a @ q), _sym(q.T @ b @ q), _sym(q.T @ m @ q)


def lowest_eigenvalue(parts: Parts, hook_load: float, deflate: bool = True) -> float:
    r"""Smallest :math:`\omega^2` (rad²/s²) of :math:`(K(H), M)` on the free DOFs.

    With ``deflate`` (default) a rigid translation (free--free string) is left out.
    """
    a, b, m = _deflated(parts) if deflate else _free(parts)
    return float(sla.eigh(a + float(hook_load) * b, m, eigvals_only=True,
                          subset_by_index=[0, 0])[0])


def min_hook_load(
    string: DrillString | None = None,
    *,
    geometric: str = "exact",
    elements: int | None = None,
    extra_nodes_m: Iterable[float] | None = None,
    parts: Parts | None = None,
    method: str = "eigh",
) -> float:
    r"""Minimum hook load :math:`H_{\min}` (N): the first frequency is zero there.

    Parameters
    ----------
    string : DrillString
    geometric : {"exact", "averaged"}
    elements, extra_nodes_m, parts : optional
        Mesh / matrices, as in :func:`frequency_sweep`.
    method : {"eigh", "brentq"}
        ``"eigh"`` (default): :math:`H_{\min} = -\mu_{\min}` of the symmetric-definite
        pencil :math:`(K_e + K_{g0}, K_{g1})` (see module docstring) -- direct, no
        search.  ``"brentq"``: bracketed root of :math:`\omega_1^2(H)`, for cross-checks.

    Returns
    -------
    float
        :math:`H_{\min}` in N (negative if even a string in compression at the top is
        stable, e.g. the Euler load :math:`-\pi^2 EI/L^2` for ``g = 0``).
    """
    if method not in _MIN_HOOK_METHODS:
        raise InputError("method", method, f"one of {', '.join(_MIN_HOOK_METHODS)}")
    if parts is None:
        parts = build_parts(string, geometric=geometric, elements=elements,
                            extra_nodes_m=extra_nodes_m)
    a, b, m = _deflated(parts)
    if method == "eigh":
        mu = sla.eigh(a, b, eigvals_only=True)
        return float(-np.min(mu))

    def f(hh: float) -> float:
        return float(sla.eigh(a + hh * b, m, eigvals_only=True, subset_by_index=[0, 0])[0])

    ms = parts.mesh
    ei = float(np.max(ms.ei))
    scale = max(string_weight(ms.string), ei / ms.string.length_m**2, 1.0)
    hi = string_weight(ms.string)
    step = scale
    for _ in range(200):
        if f(hi) > 0.0:
            break
        hi += step
        step *= 2.0
    else:  # pragma: no cover - K_g1 > 0 after deflation, so a tension always stabilises
        return float("nan")
    lo, step = hi - scale, scale
    for _ in range(200):
        if f(lo) < 0.0:
            break
        lo -= step
        step *= 2.0
    else:  # pragma: no cover
        return float("nan")
    return float(brentq(f, lo, hi, xtol=1e-13 * scale, rtol=4 * np.finfo(float).eps,
                        maxiter=500))
