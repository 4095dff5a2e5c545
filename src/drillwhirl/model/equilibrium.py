r"""The static equilibrium of the chain under its constant lateral forces, and its modes.

In an inclined hole each disc carries a constant lateral force :math:`F_c` (its weight
component toward the low side).  Without rotation the chain then rests where

.. math::

    K x + f_w(x) = F_{c,x},\qquad K y + f_w(y) = F_{c,y},\qquad
    f_{w,i} = k_s\,(\rho_i - \delta_i)^+\,\hat n_i

(the penalty wall pushes back along the outward normal :math:`\hat n_i` where a disc
reaches it; no friction: the drive turns the discs only after the start).
:func:`static_equilibrium` solves this by Newton's method on the piecewise-smooth
residual with a backtracking line search; its Jacobian is :math:`K` plus, at every disc
in contact, the wall's stiffness about the contact point

.. math::

    K_{w,i} = k_s\,\hat n\hat n^\mathsf{T} + \frac{F_{n,i}}{\rho_i}\,\hat t\hat t^\mathsf{T},
    \qquad F_{n,i} = k_s(\rho_i - \delta_i),

the second term being the stiffening of a force whose direction follows the disc around
the wall.  :func:`resting_modes` are the lateral modes about that state (2N of them: the
wall makes x and y differ).  Without lateral forces the equilibrium is the centre, exactly.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import InputError
from .chain import DiscChain

__all__ = ["Equilibrium", "resting_modes", "static_equilibrium"]


@dataclass(frozen=True)
class Equilibrium:
    """The chain at rest under its lateral forces (SI).

    Attributes
    ----------
    x, y : ndarray (N,)
        Disc centres [m].
    normal_force : ndarray (N,)
        Wall force on each disc [N] (0 where it does not touch).
    stiffness : ndarray (2N, 2N)
        Tangent stiffness about the state, rows/columns x_1..x_N, y_1..y_N [N/m].
    iterations : int
        Newton iterations taken.
    """

    x: np.ndarray
    y: np.ndarray
    normal_force: np.ndarray
    stiffness: np.ndarray
    iterations: int

    @property
    def in_contact(self) -> np.ndarray:
        return self.normal_force > 0.0


def _residual(chain: DiscChain, r: np.ndarray, K2: np.ndarray, F: np.ndarray):
    n = chain.n
    res = K2 @ r - F
    J = K2.copy()
    fn = np.zeros(n)
    if chain.contact.enabled:
        ks = chain.contact.stiffness
        for i in range(n):
            x, y = r[i], r[n + i]
            rho = math.hypot(x, y)
            gap = rho - chain.clearance[i]
            if gap > 0.0:
                nx, ny = x / rho, y / rho
                fn[i] = ks * gap
                res[i] += fn[i] * nx
                res[n + i] += fn[i] * ny
                kt = fn[i] / rho
                J[i, i] += ks * nx * nx + kt * ny * ny
                J[i, n + i] += (ks - kt) * nx * ny
                J[n + i, i] += (ks - kt) * nx * ny
                J[n + i, n + i] += ks * ny * ny + kt * nx * nx
    return res, J, fn


def static_equilibrium(chain: DiscChain, rtol: float = 1e-12, max_iter: int = 200) -> Equilibrium:
    """The rest state of ``chain`` under its constant lateral forces (see the module
    docstring).  Raises :class:`InputError` when there is none (no lateral support and
    no wall)."""
    n = chain.n
    K = np.asarray(chain.lateral_stiffness, float)
    K2 = scipy.linalg.block_diag(K, K)
    F = np.concatenate([chain.force_x, chain.force_y]).astype(float)
    if not chain.has_lateral_force:
        return Equilibrium(np.zeros(n), np.zeros(n), np.zeros(n), K2, 0)
    scale = max(float(np.abs(F).max()), 1e-300)
    r, *_ = np.linalg.lstsq(K2, F, rcond=None)
    if not np.all(np.isfinite(r)) or np.abs(K2 @ r - F).max() > 1e-9 * scale:
        r = np.concatenate([np.sign(chain.force_x), np.sign(chain.force_y)]) * np.tile(chain.clearance, 2)
    res, J, fn = _residual(chain, r, K2, F)
    for it in range(1, max_iter + 1):
        norm = float(np.abs(res).max())
        if norm <= rtol * scale:
            return Equilibrium(r[:n].copy(), r[n:].copy(), fn, J, it - 1)
        try:
            dr = np.linalg.solve(J, -res)
        except np.linalg.LinAlgError:
            dr, *_ = np.linalg.lstsq(J, -res, rcond=None)
        step = 1.0
        for _ in range(60):                     # backtracking on the largest residual
            trial = r + step * dr
            res_t, J_t, fn_t = _residual(chain, trial, K2, F)
            if float(np.abs(res_t).max()) < norm or step < 1e-12:
                break
            step *= 0.5
        r, res, J, fn = trial, res_t, J_t, fn_t
    raise InputError("chain.force_x", chain.force_x.tolist(),
                     "lateral forces the chain can carry: no static equilibrium found (a disc without lateral "
                     "support and without a wall?)")


def resting_modes(chain: DiscChain, equilibrium: Equilibrium | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Lateral natural frequencies [Hz] (ascending, 2N) and mass-normalised shapes
    (columns over x_1..x_N, y_1..y_N) of the chain linearised about its rest state."""
    eq = static_equilibrium(chain) if equilibrium is None else equilibrium
    m = np.tile(chain.lateral_mass, 2)
    w2, v = scipy.linalg.eigh(eq.stiffness, np.diag(m))
    w2 = np.where(np.abs(w2) < 1e-12 * max(1.0, float(np.abs(w2).max())), 0.0, w2)
    return np.sign(w2) * np.sqrt(np.abs(w2)) / (2 * math.pi), v
