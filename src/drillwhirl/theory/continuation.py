"""Pseudo-arclength continuation of a one-parameter family of equilibria.

For a residual G: ℝ^{m+1} → ℝ^m (unknowns X, the last one the parameter, e.g. the drive
speed) the solution set near a regular point is a curve.  Keller's method steps along it
by the arclength s in scaled variables y = X / scale:

* tangent t: the unit null vector of the m×(m+1) Jacobian G_y (last right singular
  vector), oriented so that tᵀt_prev > 0 (the curve is followed through folds, where
  the parameter turns back and a natural-parameter method would fail);
* predictor y_p = y + Δs t; corrector: Newton on [G(y); tᵀ(y − y_p)] = 0;
* step control: Δs halves when the corrector fails (down to ``ds_min``) and grows by
  1.5 after an easy step (≤ 3 iterations), up to ``ds_max``.

The Jacobian is by central differences with steps 1e-7 of the scale (error ~1e-12 of the
entries relative to their curvature).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass
class ContinuationResult:
    """Points ``X`` (P, m+1), the tangent at each point (P, m+1) and why it stopped
    (``reason``: 'stop', 'max_points', 'step_too_small')."""

    X: np.ndarray
    tangent: np.ndarray
    reason: str


def _jac(G, y, scale, h=1e-7):
    cols = []
    for j in range(y.size):
        d = np.zeros_like(y)
        d[j] = h
        cols.append((G((y + d) * scale) - G((y - d) * scale)) / (2 * h))
    return np.stack(cols, axis=1)


def _tangent(J, prev=None):
    _, _, vt = np.linalg.svd(J)
    t = vt[-1]
    if prev is not None and t @ prev < 0:
        t = -t
    return t


def newton(G: Callable[[np.ndarray], np.ndarray], X0: np.ndarray, scale: np.ndarray, fix: int | None = None,
           tol: float = 1e-10, max_iter: int = 30) -> tuple[np.ndarray, bool]:
    """Newton's method for G(X) = 0 with the unknown ``fix`` held (square system), in
    scaled variables; converged when the scaled step is below ``tol``."""
    y = X0 / scale
    free = np.array([j for j in range(y.size) if j != fix])
    for _ in range(max_iter):
        r = G(y * scale)
        J = _jac(G, y, scale)[:, free]
        try:
            step = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return y * scale, False
        y[free] += step
        if not np.all(np.isfinite(y)):
            return y * scale, False
        if np.abs(step).max() < tol:
            return y * scale, True
    return y * scale, False


def arclength(G: Callable[[np.ndarray], np.ndarray], X0: np.ndarray, scale: np.ndarray, direction: float,
              stop: Callable[[np.ndarray], bool], ds: float = 0.02, ds_min: float = 1e-6, ds_max: float = 0.2,
              max_points: int = 2000, tol: float = 1e-10) -> ContinuationResult:
    """Follow the curve G(X) = 0 from the solution ``X0``.

    Parameters
    ----------
    G : callable
        Residual, (m+1,) → (m,).
    X0 : ndarray (m+1,)
        A solution (converged to ``tol``).
    scale : ndarray (m+1,)
        Typical size of every unknown (the arclength is measured in X/scale).
    direction : float
        +1 or −1: initial direction of the parameter (the last unknown).
    stop : callable
        ``stop(X) -> bool``: end the branch at the first point where it is True (that point
        is kept).
    """
    y = X0 / scale
    J = _jac(G, y, scale)
    t = _tangent(J)
    if np.sign(t[-1]) != np.sign(direction) and t[-1] != 0:
        t = -t
    pts, tans = [y * scale], [t * scale]
    h = ds
    reason = "max_points"
    while len(pts) < max_points:
        yp = y + h * t
        yc = yp.copy()
        ok = False
        it = 0
        for it in range(1, 16):
            r = np.concatenate([G(yc * scale), [t @ (yc - yp)]])
            Jc = np.vstack([_jac(G, yc, scale), t])
            try:
                step = np.linalg.solve(Jc, -r)
            except np.linalg.LinAlgError:
                break
            yc = yc + step
            if not np.all(np.isfinite(yc)):
                break
            if np.abs(step).max() < tol:
                ok = True
                break
        if not ok:
            h *= 0.5
            if h < ds_min:
                reason = "step_too_small"
                break
            continue
        tn = _tangent(_jac(G, yc, scale), t)
        y, t = yc, tn
        pts.append(y * scale)
        tans.append(t * scale)
        if stop(y * scale):
            reason = "stop"
            break
        if it <= 3:
            h = min(ds_max, 1.5 * h)
    return ContinuationResult(np.array(pts), np.array(tans), reason)
