r"""Wall contact as a complementarity problem: the bound-constrained quadratic program.

With :math:`K` the stiffness of the beam-column (bending plus the geometric stiffness of
the axial force) on the free DOFs, :math:`f` the load and gaps on the translations, a static
state :math:`u` with wall forces :math:`r = K u - f` satisfies, at every bounded DOF,

.. math::

    \ell_i \le u_i \le h_i,\qquad
    r_i \le 0 \text{ if } u_i = h_i,\qquad r_i \ge 0 \text{ if } u_i = \ell_i,\qquad
    r_i = 0 \text{ otherwise}

(a box-constrained linear complementarity problem; the wall only pushes, toward the hole's
centre), and :math:`r = 0` at the unbounded DOFs.  These are the KKT conditions of

.. math::

    \min_u\ E(u) = \tfrac12 u^\mathsf{T} K u - f^\mathsf{T} u \quad\text{s.t.}\quad
    \ell \le u \le h .

A *stable* state is a local minimum: :math:`K` restricted to the DOFs off the wall is
positive definite.  Above a buckling load :math:`K` is indefinite and the straight state,
though it satisfies the KKT conditions, is unstable; the string buckles until the wall
holds it.  The solver therefore looks for a stable KKT point:

1. **Primal-dual active set** (semismooth Newton; Hintermüller, Ito & Kunisch 2002): with
   :math:`c_i = K_{ii}`, the next active set is
   :math:`\{i: -r_i + c_i(u_i - h_i) > 0\}` (upper) and :math:`\{i: r_i + c_i(\ell_i - u_i) > 0\}`
   (lower); each iteration is one banded Cholesky solve with the active DOFs prescribed.
   It stops when the set repeats itself -- then the KKT conditions hold exactly -- and the
   factorisation proved the free block positive definite (at most
   :data:`PDAS_ITERATIONS`; where the free block is indefinite the solve uses LU).  Warm-started from a neighbouring
   state (a sweep over weight on bit) it usually needs one or two iterations.
2. If a free block is indefinite, or the iteration cycles, a **primal active-set method with
   negative curvature** takes over from the feasible point: Newton steps in the free
   subspace with a ratio test (adding the blocking bound), releasing the bound with the most
   negative multiplier at a subspace minimum, and -- where the free block is indefinite --
   a step along a direction of negative curvature (from the failed Cholesky factorisation:
   :math:`d = [-A_{11}^{-1} a;\ 1]` with :math:`d^\mathsf{T} A d` the non-positive Schur
   complement) until the first bound blocks it.  The energy never increases, so the method
   ends at a stable KKT point.

No penalty stiffness is involved: contact is exact at the nodes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.linalg.lapack as lapack
from numpy.typing import NDArray

from ..beam.banded import band_fix, band_general, band_matvec
from ..errors import DrillwhirlError

__all__ = ["BoxSolution", "PDAS_ITERATIONS", "StaticsError", "solve_box_qp"]

#: Iterations of the primal-dual active-set phase before the primal method takes over
#: (it converges in a few where it converges at all; on indefinite problems it may wander).
PDAS_ITERATIONS = 30


class StaticsError(DrillwhirlError, RuntimeError):
    """The static problem has no stable state the solver can reach (e.g. a mechanism)."""


@dataclass(frozen=True, eq=False)
class BoxSolution:
    """A stable KKT point of the bound-constrained QP.

    Attributes
    ----------
    u : ndarray (n,)
        Displacements.
    reaction : ndarray (n,)
        :math:`r = K u - f`: the force of the bounds on the structure (0 off the bounds).
    side : ndarray of int8 (n,)
        +1 at the upper bound, -1 at the lower bound, 0 off the bounds; DOFs with equal
        bounds (zero gap) take the sign of ``-reaction`` (0 if none).
    iterations : int
        Linear solves.
    method : str
        ``"active-set"`` or ``"active-set + negative curvature"``.
    """

    u: NDArray[np.float64]
    reaction: NDArray[np.float64]
    side: NDArray[np.int8]
    iterations: int
    method: str


def _prescribed(ab, f, fixed, values):
    """Solve K u = f with u[fixed] = values[fixed].

    Returns (u or None if singular, positive definite?) -- banded Cholesky, or LU with
    partial pivoting where the free block is indefinite."""
    kf = band_fix(ab, fixed)
    uf = np.where(fixed, values, 0.0)
    rhs = f - band_matvec(ab, uf)
    rhs[fixed] = kf[-1][fixed] * uf[fixed]
    c, info = lapack.dpbtrf(kf, lower=0)
    if info == 0:
        u = sla.cho_solve_banded((c, False), rhs, check_finite=False)
        pd = True
    else:
        kd = kf.shape[0] - 1
        try:
            u = sla.solve_banded((kd, kd), band_general(kf), rhs, check_finite=False)
        except (np.linalg.LinAlgError, ValueError):
            return None, False
        if not np.all(np.isfinite(u)):
            return None, False
        pd = False
    u[fixed] = uf[fixed]
    return u, pd


def _negative_curvature(kf, c, info) -> NDArray[np.float64]:
    """Direction d with dᵀ K d <= 0 from a Cholesky factorisation that failed at pivot ``info``."""
    k = info - 1                                 # 0-based index of the failing pivot
    kd = kf.shape[0] - 1
    n = kf.shape[1]
    d = np.zeros(n)
    d[k] = 1.0
    if k == 0:
        return d
    a = np.zeros(k)
    lo = max(0, k - kd)
    a[lo:k] = kf[kd + np.arange(lo, k) - k, k]    # column k above the diagonal
    d[:k] = -sla.cho_solve_banded((c[:, :k], False), a, check_finite=False)
    return d


def _ratio(u, p, lower, upper, free_bounded):
    """Largest step t <= inf keeping lower <= u + t p <= upper, and the blocking DOF/side."""
    t, j, s = np.inf, -1, 0
    up = free_bounded & (p > 0) & np.isfinite(upper)
    dn = free_bounded & (p < 0) & np.isfinite(lower)
    if up.any():
        tu = np.full(u.size, np.inf)
        tu[up] = (upper[up] - u[up]) / p[up]
        i = int(np.argmin(tu))
        if tu[i] < t:
            t, j, s = max(tu[i], 0.0), i, 1
    if dn.any():
        tl = np.full(u.size, np.inf)
        tl[dn] = (lower[dn] - u[dn]) / p[dn]
        i = int(np.argmin(tl))
        if tl[i] < t:
            t, j, s = max(tl[i], 0.0), i, -1
    return t, j, s


def solve_box_qp(ab: NDArray[np.float64], f: NDArray[np.float64], lower: NDArray[np.float64],
                 upper: NDArray[np.float64], side0: NDArray[np.int8] | None = None, *,
                 u0: NDArray[np.float64] | None = None, pull: NDArray[np.float64] | None = None,
                 max_iter: int | None = None) -> BoxSolution:
    r"""A stable solution of :math:`K u = f + r` with wall bounds (see the module docstring).

    Parameters
    ----------
    ab : ndarray (kd + 1, n)
        :math:`K`, upper banded storage (units: N/m ...).
    f : ndarray (n,)
        Load (N, N m).
    lower, upper : ndarray (n,)
        Bounds (m); ``-inf``/``inf`` where unbounded, ``lower == upper`` for a zero gap.
    side0 : ndarray of int8 (n,), optional
        Initial active set (+1 upper, -1 lower), e.g. the previous state of a sweep.
    u0 : ndarray (n,), optional
        A displacement to start the primal phase from (e.g. that previous state); the
        primal phase starts from the feasible point of lowest energy among it, the origin
        and the last active-set iterate (each projected on the bounds).
    pull : ndarray (n,), optional
        Where the load does not choose a side (a vertical hole), a negative-curvature step
        goes in the direction with ``pull · d > 0`` (default: toward ``upper``).
    max_iter : int, optional
        Iteration cap (default ``4 n_bounded + 100``).

    Raises
    ------
    StaticsError
        If a negative-curvature direction meets no bound (a mechanism) or the cap is hit.
    """
    n = f.size
    bounded = np.isfinite(lower) | np.isfinite(upper)
    pinned = bounded & (lower == upper)
    box = bounded & ~pinned
    cdiag = np.abs(ab[-1]).copy()
    cap = max_iter or (4 * int(bounded.sum()) + 100)
    side = np.zeros(n, dtype=np.int8) if side0 is None else np.where(box, np.sign(side0), 0).astype(np.int8)
    values = np.where(pinned, lower, 0.0)
    seen: set[bytes] = set()
    u = np.zeros(n)
    its = 0
    # ---- 1. primal-dual active set (LU where the free block is indefinite)
    while its < min(cap, PDAS_ITERATIONS):
        fixed = pinned | (side != 0)
        vals = np.where(side > 0, upper, np.where(side < 0, lower, values))
        sol, pd = _prescribed(ab, f, fixed, vals)
        its += 1
        if sol is None:
            break
        u = sol
        r = band_matvec(ab, u) - f
        new = np.zeros(n, dtype=np.int8)
        with np.errstate(invalid="ignore"):
            new[box & (-r + cdiag * (u - upper) > 0)] = 1
            new[box & (r + cdiag * (lower - u) > 0)] = -1
        if np.array_equal(new, side):
            if pd:
                return _result(ab, f, u, side, pinned, its, "active-set")
            break                                   # a KKT point, but unstable: go on below
        key = new.tobytes()
        if key in seen:
            break
        seen.add(key)
        side = new
    # ---- 2. primal active set with negative curvature, from a feasible point
    starts = [np.clip(x, lower, upper) for x in (u, u0, np.zeros(n)) if x is not None and np.all(np.isfinite(x))]
    u = min(starts, key=lambda x: 0.5 * float(x @ band_matvec(ab, x)) - float(f @ x))
    side = np.zeros(n, dtype=np.int8)
    side[box & (u >= upper)] = 1
    side[box & (u <= lower)] = -1
    pull = np.where(np.isfinite(upper), 1.0, 0.0) if pull is None else pull
    curved = False
    scale = float(np.max(np.abs(f))) + 1e-300
    while its < cap:
        fixed = pinned | (side != 0)
        g = band_matvec(ab, u) - f
        kf = band_fix(ab, fixed)
        c, info = lapack.dpbtrf(kf, lower=0)
        its += 1
        if info == 0:
            rhs = np.where(fixed, 0.0, -g)
            p = sla.cho_solve_banded((c, False), rhs, check_finite=False)
            p[fixed] = 0.0
            t, j, s = _ratio(u, p, lower, upper, box & ~fixed)
            if t < 1.0:
                u = u + t * p
                u[j] = upper[j] if s > 0 else lower[j]
                side[j] = s
                continue
            u = u + p
            r = band_matvec(ab, u) - f
            mult = np.where(side > 0, -r, np.where(side < 0, r, np.inf)) / np.where(cdiag > 0, cdiag, 1.0)
            i = int(np.argmin(mult))
            if not mult[i] < -1e-13 * scale / max(float(cdiag[i]), 1e-300):
                return _result(ab, f, u, side, pinned, its,
                               "active-set + negative curvature" if curved else "active-set")
            side[i] = 0
            continue
        curved = True
        d = _negative_curvature(kf, c, int(info))
        d[fixed] = 0.0
        gd = float(g @ d)
        if gd > 1e-12 * (np.linalg.norm(g) * np.linalg.norm(d) + 1e-300) or (
                abs(gd) <= 1e-12 * (np.linalg.norm(g) * np.linalg.norm(d) + 1e-300) and float(pull @ d) < 0):
            d = -d
        t, j, s = _ratio(u, d, lower, upper, box & ~fixed)
        if not np.isfinite(t):
            raise StaticsError("statics: the assembly can buckle without touching the wall (a mechanism); "
                               "check the boundary conditions ([model] bit and top)")
        u = u + t * d
        u[j] = upper[j] if s > 0 else lower[j]
        side[j] = s
    raise StaticsError(f"statics: no stable contact state within {cap} iterations")


def _result(ab, f, u, side, pinned, its, method) -> BoxSolution:
    r = band_matvec(ab, u) - f
    s = side.copy()
    s[pinned] = np.sign(-r[pinned]).astype(np.int8)
    r = np.where((s != 0) | pinned, r, 0.0)
    return BoxSolution(u=u, reaction=r, side=s, iterations=its, method=method)
