"""Forward synchronous whirl: without contact (closed form) and in full annular rub.

Seen from the frame of the drive (rotating at Ω) the unbalance is a steady force, so
forward synchronous whirl — z = r e^{iΩt}, constant twist θ — is an *equilibrium* of
that frame (:mod:`drillwhirl.theory.frame`), with or without wall contact:

* **no contact**: r = Z of :mod:`drillwhirl.theory.linear` (closed form; exact);
* **full annular rub** on the discs of a contact set S (the wall pushes, the contact
  point slides forward at V = ΩR + ρΩ > 0, friction F_t = −μ_d tanh(V/V_0) F_n):

      (K − Ω² M̃ + iΩ C) r = μ Ω² e^{i(φ+θ)} + n̂ ⊙ (−F_n + i F_t),
      F_n,i = k_s (ρ_i − δ_i) ≥ 0 (i ∈ S),      K_t θ = R F_t + μΩ² Im(r e^{−i(φ+θ)}).

  For one disc (Black 1968) |(k − Ω²M̃ + iΩc) δ + F_n (1 + iμ_d)| = μΩ²: below the
  resonance the rub starts where |Z| reaches δ; above it the branch folds back
  (two F_n for one Ω), so it is followed by pseudo-arclength continuation in Ω
  (:mod:`drillwhirl.theory.continuation`) from the contact onset.

Stability of either: the eigenvalues of the 6N×6N Jacobian of the drive frame at the
equilibrium (lateral and torsion, frozen contact mode).  A constant lateral force is not
steady in this frame (it turns at −Ω); it enters the no-contact branch exactly through
the static offset z_s, and the rub branch is computed without it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.chain import DiscChain
from .continuation import arclength, newton
from .frame import jacobian, rotating_rhs, state_scale
from .linear import steady_response
from .params import ChainArrays, stack, static_offset

TWO_PI = 2.0 * np.pi


def _q(n: int, X: np.ndarray) -> np.ndarray:
    """Drive-frame state (B, 6N) of the unknowns X = [w_x, w_y, θ, (Ω)] (B, ≥3N)."""
    B = X.shape[0]
    return np.concatenate([X[:, :3 * n], np.zeros((B, 3 * n))], axis=1)


def equilibrium_residual(p: ChainArrays, X: np.ndarray, contact: np.ndarray) -> np.ndarray:
    """Residual (B, 3N) [N, N, N m] of the drive-frame equilibrium at X = [w_x, w_y, θ, Ω]
    (B, 3N+1): M̃ ẅ and J̃ θ̈ of the state at rest in the frame."""
    n = p.n
    om = X[:, -1]
    dq = rotating_rhs(p, _q(n, X), om, om, 0.0, contact)
    return np.concatenate([p.Mt * dq[:, 3 * n:4 * n], p.Mt * dq[:, 4 * n:5 * n], p.Jt * dq[:, 5 * n:]], axis=1)


def equilibrium_stability(p: ChainArrays, X: np.ndarray, contact: np.ndarray) -> np.ndarray:
    """Largest real part [1/s] (B,) of the drive-frame Jacobian's eigenvalues at X."""
    n = p.n
    om = X[:, -1]
    q = _q(n, X)
    A = jacobian(lambda qq: rotating_rhs(p, qq, om, om, 0.0, contact), q, state_scale(p, om))
    return np.linalg.eigvals(A).real.max(axis=1)


def free_branch(chain: DiscChain, speeds_hz: np.ndarray, lateral_force_n=None) -> dict[str, np.ndarray]:
    """Forward synchronous whirl without contact at ``speeds_hz`` (S,).

    Returns arrays ``amplitude_m`` |Z| (S, N), ``max_radius_m`` |z_s| + |Z| (S, N),
    ``phase_rad`` arg Z (S, N), ``twist_rad`` θ₀ (S, N), ``max_real_eig`` (S,) [1/s]
    and ``touches`` (S, N) bool: the orbit reaches the clearance (the branch is then no
    longer a solution with the wall)."""
    sp = np.asarray(speeds_hz, dtype=float).reshape(-1)
    p = stack(chain, lateral_force_n).take(np.zeros(sp.size, dtype=np.int64))
    om = TWO_PI * sp
    Z, th = steady_response(p, om)
    zs = np.abs(static_offset(p))
    X = np.concatenate([Z.real, Z.imag, th, om[:, None]], axis=1)
    free = np.zeros((sp.size, chain.n), dtype=bool)
    maxre = equilibrium_stability(p.without_lateral_force(), X, free)
    return {"amplitude_m": np.abs(Z), "max_radius_m": zs + np.abs(Z), "phase_rad": np.angle(Z), "twist_rad": th,
            "max_real_eig": maxre, "touches": zs + np.abs(Z) >= p.delta}


@dataclass(frozen=True)
class RubBranch:
    """Full annular rub branch: points along the arclength (P), per disc (P, N).

    ``speed`` Ω [rad/s], ``radius`` ρ [m], ``phase`` [rad], ``normal_force`` F_n [N],
    ``friction_force`` F_t [N], ``slip`` V [m/s], ``twist`` θ [rad], ``max_real_eig``
    [1/s], ``contact`` (N,) the contact set, ``reason`` why the continuation stopped."""

    speed: np.ndarray
    radius: np.ndarray
    phase: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    slip: np.ndarray
    twist: np.ndarray
    max_real_eig: np.ndarray
    contact: np.ndarray
    reason: str

    @property
    def stable(self) -> np.ndarray:
        """Stable points (P,): every eigenvalue in the left half-plane and F_n ≥ 0."""
        fn = np.where(self.contact, self.normal_force, np.inf)
        return (self.max_real_eig < 0) & np.all(fn >= 0, axis=1)


def rub_branch(chain: DiscChain, onset_hz: list[float | None], f_hi: float, max_points: int = 600) -> RubBranch | None:
    """Continue the full annular rub of the discs that touch first, from their common
    contact onset (``onset_hz`` per disc, see :func:`~drillwhirl.theory.linear.forward_contact_onset_hz`)
    up in speed, through its fold, until the wall releases a disc (F_n < 0), a free disc
    reaches the wall, or the speed leaves (0, ``f_hi``].  None when no disc touches."""
    ons = [o for o in onset_hz if o is not None]
    if not ons or not chain.contact.enabled:
        return None
    f0 = min(ons)
    n = chain.n
    contact = np.array([o is not None and abs(o - f0) <= 1e-7 * f0 for o in onset_hz])
    p = stack(chain)
    om0 = TWO_PI * f0
    Z, th = steady_response(p, np.array([om0]))
    X0 = np.concatenate([Z.real[0], Z.imag[0], th[0], [om0]])
    cm = contact[None, :]
    G = lambda X: equilibrium_residual(p, X[None, :], cm)[0]
    scale = np.concatenate([p.delta[0], p.delta[0], np.full(n, 1e-3), [om0]])
    X0, ok = newton(G, X0, scale, fix=3 * n)
    if not ok:
        return None
    delta = p.delta[0]

    def stop(X):
        rho = np.hypot(X[:n], X[n:2 * n])
        return bool(np.any(contact & (rho < delta * (1 - 1e-12))) or np.any(~contact & (rho > delta))
                    or X[-1] <= 0 or X[-1] > TWO_PI * f_hi)

    res = arclength(G, X0, scale, +1.0, stop, ds=0.01, ds_max=0.05, max_points=max_points)
    X = res.X
    P = X.shape[0]
    pp = p.take(np.zeros(P, dtype=np.int64))
    cmP = np.broadcast_to(contact, (P, n))
    _, parts = rotating_rhs(pp, _q(n, X), X[:, -1], X[:, -1], 0.0, cmP, parts=True)
    maxre = equilibrium_stability(pp, X, cmP)
    return RubBranch(speed=X[:, -1], radius=parts["rho"], phase=np.arctan2(X[:, n:2 * n], X[:, :n]),
                     normal_force=parts["fn"], friction_force=parts["ft"], slip=parts["vrel"], twist=X[:, 2 * n:3 * n],
                     max_real_eig=maxre, contact=contact, reason=res.reason)


def _newton_fixed_speed(p: ChainArrays, X: np.ndarray, contact: np.ndarray, max_iter: int = 30,
                        tol: float = 1e-11) -> tuple[np.ndarray, np.ndarray]:
    """Batched Newton on the drive-frame equilibrium with Ω = X[:, -1] held."""
    n = p.n
    X = X.copy()
    sc = np.concatenate([p.delta, p.delta, np.full((p.B, n), 1e-3)], axis=1)
    ok = np.zeros(p.B, dtype=bool)
    active = np.ones(p.B, dtype=bool)
    for _ in range(max_iter):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        pa = p.take(idx)
        om = X[idx, -1:]
        f = lambda u: equilibrium_residual(pa, np.concatenate([u, om], axis=1), contact[idx])
        u = X[idx, :3 * n]
        r = f(u)
        J = jacobian(f, u, sc[idx], rel_step=1e-7)
        try:
            step = np.linalg.solve(J, -r[..., None])[..., 0]
        except np.linalg.LinAlgError:
            active[idx] = False
            break
        big = np.abs(step / sc[idx]).max(axis=1)
        lam = np.minimum(1.0, 0.2 / np.maximum(big, 1e-300))
        X[idx, :3 * n] = u + lam[:, None] * step
        done = big * lam < tol
        bad = ~np.all(np.isfinite(X[idx]), axis=1)
        ok[idx[done & ~bad]] = True
        active[idx[done | bad]] = False
    return X, ok


def rub_stability_scan(p: ChainArrays, speeds: np.ndarray) -> np.ndarray:
    """Where a *stable* full annular rub continues from the contact onset, on a speed grid.

    For each chain b of the batch, the scan starts at the first speed of ``speeds``
    (rad/s, ascending, (S,)) whose wall-free orbit reaches the clearance on some disc
    (those discs form the contact set), solves the rub equilibrium there from the guess
    ρ = δ at the phase of the free response, and continues it up the grid (each solution
    the guess of the next) for as long as it exists, keeps F_n ≥ 0, leaves the other
    discs inside the clearance and is stable.  Returns (S, B) bool: True on that stable
    stretch.  (Rub states that are unstable where they start, or detached from the onset,
    are not followed: they cannot hold a start from rest on the wall.)
    """
    sp = np.asarray(speeds, dtype=float)
    S, B, n = sp.size, p.B, p.n
    out = np.zeros((S, B), dtype=bool)
    p0 = p.without_lateral_force()
    Z = np.empty((S, B, n), complex)
    th = np.empty((S, B, n))
    for s in range(S):
        Z[s], th[s] = steady_response(p0, np.full(B, sp[s]))
    touch = np.abs(Z) >= p0.delta[None]
    first = np.where(touch.any(axis=2).any(axis=0), touch.any(axis=2).argmax(axis=0), S)
    contact = np.zeros((B, n), dtype=bool)
    X = np.zeros((B, 3 * n + 1))
    alive = first < S
    for b in np.flatnonzero(alive):
        s = first[b]
        contact[b] = touch[s, b]
        w = np.where(contact[b], Z[s, b] / np.abs(Z[s, b]) * p0.delta[b] * (1 + 1e-9), Z[s, b])
        X[b] = np.concatenate([w.real, w.imag, th[s, b], [sp[s]]])
    for s in range(S):
        idx = np.flatnonzero(alive & (first <= s))
        if idx.size == 0:
            continue
        Xs = X[idx].copy()
        Xs[:, -1] = sp[s]
        pa = p0.take(idx)
        Xs, ok = _newton_fixed_speed(pa, Xs, contact[idx])
        rho = np.hypot(Xs[:, :n], Xs[:, n:2 * n])
        ok &= np.all(np.where(contact[idx], rho >= pa.delta, rho < pa.delta), axis=1)
        if ok.any():
            k = idx[ok]
            stable = equilibrium_stability(p0.take(k), Xs[ok], contact[k]) < 0
            out[s, k] = stable
            ok[np.flatnonzero(ok)[~stable]] = False
        X[idx[ok]] = Xs[ok]
        alive[idx[~ok]] = False
    return out
