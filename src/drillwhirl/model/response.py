r"""The linear unbalance response of the chain without contact, and where it reaches the wall.

With :math:`z_i = x_i + i y_i` and the torsion at rest, the lateral equations at a constant
drive speed :math:`\Omega` are

.. math::

    \tilde M \ddot z + C \dot z + K z = m e\,\Omega^2 e^{i(\Omega t + \varphi)}
    \quad\Rightarrow\quad z = X e^{i\Omega t},\qquad
    (K - \Omega^2 \tilde M + i\Omega C)\,X = m e\,\Omega^2 e^{i\varphi}

(a forward synchronous orbit of radius :math:`|X_i|`; ``tests/test_core_linear.py``
checks it against the integrated equations).  Forward synchronous whirl without contact is
this response, so the first contact of a slow run-up is where :math:`\max_i |X_i|/\delta_i`
reaches 1 (:func:`contact_band`).  Started from rest the free vibration that the start
leaves behind adds at most the same amplitude again (:math:`|z_i| \le 2|X_i|` for an
undamped chain started at rest), so from rest contact is possible from where
:math:`2\max_i|X_i|/\delta_i` reaches 1 (``factor = 2``).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from .chain import DiscChain
from .modes import lateral_modes

__all__ = ["contact_band", "unbalance_response", "wall_ratio"]

#: Points of the logarithmic scan between the brackets of :func:`contact_band` (the natural
#: frequencies are always scanned too, so a narrow resonance above the wall is never missed).
SCAN_POINTS = 2000


def unbalance_response(chain: DiscChain, speed_hz) -> np.ndarray:
    """Complex amplitudes :math:`X_i` [m] of the steady forward orbit at ``speed_hz`` [Hz]
    (shape (n,) for a scalar speed, (k, n) for k speeds)."""
    om = 2.0 * math.pi * np.asarray(speed_hz, dtype=float)
    w = np.atleast_1d(om)[:, None, None]
    K = np.asarray(chain.lateral_stiffness, dtype=float)
    M = np.diag(chain.lateral_mass)
    C = np.diag(np.asarray(chain.lateral_damping, dtype=float))
    f = chain.unbalance * np.exp(1j * np.asarray(chain.phase, dtype=float))
    X = np.linalg.solve(K - w**2 * M + 1j * w * C, (w[:, :, 0] ** 2 * f)[..., None])[..., 0]
    return X[0] if om.ndim == 0 else X


def wall_ratio(chain: DiscChain, speed_hz, factor: float = 1.0):
    r"""``factor`` × :math:`\max_i |X_i| / \delta_i` at ``speed_hz`` (≥ 1: the orbit reaches the wall);
    a float for a scalar speed, an array for an array of speeds."""
    r = factor * np.max(np.abs(unbalance_response(chain, speed_hz)) / np.asarray(chain.clearance), axis=-1)
    return float(r) if np.ndim(speed_hz) == 0 else r


def contact_band(chain: DiscChain, factor: float = 1.0, f_max: float | None = None) -> tuple[float, float]:
    r"""The first speed band [Hz] where ``factor`` × the linear orbit reaches the clearance.

    Returns ``(lo, hi)``: the lowest speed at which :math:`\text{factor}\,\max_i|X_i|/\delta_i`
    rises to 1 and the speed at which it falls below 1 again (``inf`` if it does not up to
    ``f_max``); ``(nan, nan)`` if it never reaches 1.  ``f_max`` defaults to 3 × the highest
    natural frequency.
    """
    fn = np.abs(lateral_modes(chain).frequency_hz)
    fn = fn[fn > 0]
    top = float(f_max) if f_max is not None else 3.0 * float(fn.max() if fn.size else 1.0)
    low = top * 1e-4
    grid = np.unique(np.concatenate([np.geomspace(low, top, SCAN_POINTS), fn[(fn > low) & (fn < top)]]))
    g = wall_ratio(chain, grid, factor) - 1.0
    up = np.flatnonzero((g[:-1] < 0) & (g[1:] >= 0))
    if g[0] >= 0 or up.size == 0:
        return (float(low), _fall(chain, factor, grid, g, 0)) if g[0] >= 0 else (math.nan, math.nan)
    k = int(up[0])
    lo = brentq(lambda f: wall_ratio(chain, f, factor) - 1.0, grid[k], grid[k + 1], xtol=1e-12, rtol=1e-12)
    return float(lo), _fall(chain, factor, grid, g, k + 1)


def _fall(chain: DiscChain, factor: float, grid: np.ndarray, g: np.ndarray, start: int) -> float:
    down = np.flatnonzero((g[start:-1] >= 0) & (g[start + 1:] < 0))
    if down.size == 0:
        return math.inf
    k = start + int(down[0])
    return float(brentq(lambda f: wall_ratio(chain, f, factor) - 1.0, grid[k], grid[k + 1], xtol=1e-12,
                        rtol=1e-12))
