"""The steady rolling backward-whirl equations of a disc chain and their Newton solution.

Unknowns (external form, used everywhere else): U = [x (N), y without the reference disc
(N − 1), Ω] — the disc positions in the whirl frame (the reference disc on the +x axis
fixes the rotational gauge) and the drive speed; the whirl rate ω is the parameter.

Newton works internally in *polar* unknowns: (F_n, β) for every disc on the wall, with
ρ = δ + F_n/k_s, and (x, y) for a free disc.  In Cartesian unknowns the wall stiffness
k_s (1e5-1e8 N/m against shaft stiffnesses of 1-1e5 N/m) makes the radial equations
dominate and Newton wanders between solutions; with F_n as the unknown every column is
of the size of the centripetal force M̃ω²δ.  Steps are capped (0.3 of each scale) and
backtracked until the residual norm decreases.
"""
from __future__ import annotations

import numpy as np

from .frame import rotating_rhs
from .params import ChainArrays


def state_of(p: ChainArrays, U: np.ndarray, ref: int) -> np.ndarray:
    """Rotating-frame state q (B, 6N) of the unknowns U = [Re r, Im r without ref, Ω]."""
    n = p.n
    re = U[:, :n]
    im = np.insert(U[:, n:2 * n - 1], ref, 0.0, axis=1)
    z = np.zeros((p.B, 4 * n))
    return np.concatenate([re, im, z], axis=1)


def _residual(p0: ChainArrays, U, omega_w, contact, ref):
    """M̃ ẅ of the state at rest in the ω-frame, from the general equations (a check)."""
    q = state_of(p0, U, ref)
    dq = rotating_rhs(p0, q, omega_w, U[:, -1], 0.0, contact)
    n = p0.n
    return np.concatenate([dq[:, 3 * n:4 * n], dq[:, 4 * n:5 * n]], axis=1) * np.concatenate([p0.Mt, p0.Mt], axis=1)


def residual_and_jacobian(p0: ChainArrays, U: np.ndarray, omega_w: np.ndarray, contact: np.ndarray, ref: int,
                          full: bool = False, jac: bool = True):
    """Residual R (B, 2N) [N] of the rolling equilibrium and its exact Jacobian (B, 2N, 2N).

    With w = x + i y the disc positions in the ω-frame (ẇ = 0, so ρ̇ = 0 and
    V = ΩR + ωρ), R = (M̃ω² − K − iωC) w − F_n n̂ + F_t t̂ per disc (real and imaginary
    parts stacked), F_n = k_s(ρ − δ), F_t = −μ_d tanh(V/V_0) F_n.  The unknowns are
    U = [x (N), y without the reference disc (N − 1), Ω]; derivatives:
    ∂F_n/∂w = k_s n̂, ∂V/∂w = ω n̂, ∂n̂/∂w = (I − n̂n̂ᵀ)/ρ, ∂t̂/∂w = J(I − n̂n̂ᵀ)/ρ,
    ∂F_t/∂w = −μ_d (T' ω F_n + T k_s) n̂, ∂F_t/∂Ω = −μ_d T' R F_n (T = tanh, T' its
    derivative in V).  Checked against the general equations in the tests.  With
    ``full`` the Jacobian has the 2N+1 columns (x, y of every disc, Ω); with ``jac=False``
    only the residual is computed (None for the Jacobian)."""
    B, n = p0.B, p0.n
    x = U[:, :n]
    y = np.insert(U[:, n:2 * n - 1], ref, 0.0, axis=1)
    om_d = U[:, -1:]
    om = omega_w[:, None]
    Kx = np.einsum("bij,bj->bi", p0.K, x)
    Ky = np.einsum("bij,bj->bi", p0.K, y)
    m2 = p0.Mt * om ** 2
    # (M̃ω² − K − iωC) w  → real: m2 x − K x + ω c y ; imag: m2 y − K y − ω c x
    rx = m2 * x - Kx + om * p0.c * y
    ry = m2 * y - Ky - om * p0.c * x
    rho = np.hypot(x, y)
    safe = np.where(rho > 0, rho, 1.0)
    nx, ny = x / safe, y / safe
    on = np.asarray(contact, dtype=bool) & p0.wall[:, None]
    ks = p0.ks[:, None]
    mud, V0 = p0.mud[:, None], p0.V0[:, None]
    fn = np.where(on, ks * (rho - p0.delta), 0.0)
    V = om_d * p0.R + om * rho
    T = np.tanh(V / V0)
    Tp = (1.0 - T ** 2) / V0
    ft = -mud * T * fn
    rx = rx - fn * nx - ft * ny
    ry = ry - fn * ny + ft * nx
    R = np.concatenate([rx, ry], axis=1)
    if not jac:
        return R, None
    # Jacobian with respect to (x, y) of all discs, then columns reduced to the unknowns
    J = np.zeros((B, 2 * n, 2 * n + 1))
    eye = np.arange(n)
    Mlin = m2[:, :, None] * np.eye(n)[None] - p0.K
    J[:, :n, :n] = Mlin
    J[:, n:, n:2 * n] = Mlin
    J[:, eye, n + eye] += om * p0.c
    J[:, n + eye, eye] -= om * p0.c
    # local wall terms (2×2 per contact disc)
    P11, P12, P22 = (1 - nx * nx) / safe, -nx * ny / safe, (1 - ny * ny) / safe
    dfn_x, dfn_y = ks * nx, ks * ny
    dft_x = -mud * (Tp * om * fn + T * ks) * nx
    dft_y = -mud * (Tp * om * fn + T * ks) * ny
    # g = -fn n + ft t, t = (-ny, nx); dn/dw = P, dt/dw = [[-P21, -P22], [P11, P12]]
    gxx = -dfn_x * nx - fn * P11 - dft_x * ny - ft * P12
    gxy = -dfn_y * nx - fn * P12 - dft_y * ny - ft * P22
    gyx = -dfn_x * ny - fn * P12 + dft_x * nx + ft * P11
    gyy = -dfn_y * ny - fn * P22 + dft_y * nx + ft * P12
    z = lambda a: np.where(on, a, 0.0)
    J[:, eye, eye] += z(gxx)
    J[:, eye, n + eye] += z(gxy)
    J[:, n + eye, eye] += z(gyx)
    J[:, n + eye, n + eye] += z(gyy)
    dft_om = -mud * Tp * p0.R * fn
    J[:, :n, 2 * n] = z(-dft_om * ny)
    J[:, n:, 2 * n] = z(dft_om * nx)
    if full:                     # columns (x_1..x_N, y_1..y_N, Ω)
        return R, J
    cols = [j for j in range(2 * n + 1) if j != n + ref]
    return R, J[:, :, cols]


def ideal_guess(p0: ChainArrays, sign: np.ndarray, contact: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Unknowns U (B, 2N) of ideal rolling at the whirl rate |ω| = ``rate`` (B,): the
    centripetal balance F_n ≈ ((M̃ω² − K) s δ)_i s_i for the sign pattern s (a small
    positive floor where it is not pressed), ρ = δ + F_n/k_s, Ω = |ω| ρ/R (no slip).
    (ρ = δ exactly would make F_n = 0 and the Jacobian singular in Ω.)"""
    s = sign[None, :] * p0.delta
    w2 = (rate ** 2)[:, None]
    fn = (p0.Mt * w2 * s - np.einsum("bij,bj->bi", p0.K, s)) * sign[None, :]
    fn = np.maximum(fn, 1e-6 * (p0.Mt * w2 * p0.delta).max(axis=1, keepdims=True))
    rho = p0.delta + np.where(contact, fn, 0.0) / p0.ks[:, None]
    r = rho * sign[None, :]
    om = rate * np.mean(rho / p0.R, axis=1)
    return np.concatenate([r, np.zeros((p0.B, p0.n - 1)), om[:, None]], axis=1)


def _to_polar(p0: ChainArrays, U: np.ndarray, contact: np.ndarray, ref: int) -> np.ndarray:
    n = p0.n
    x = U[:, :n]
    y = np.insert(U[:, n:2 * n - 1], ref, 0.0, axis=1)
    rho = np.hypot(x, y)
    a = np.where(contact, p0.ks[:, None] * (rho - p0.delta), x)
    b = np.where(contact, np.arctan2(y, x), y)
    return np.concatenate([a, np.delete(b, ref, axis=1), U[:, -1:]], axis=1)


def _to_cart(p0: ChainArrays, V: np.ndarray, contact: np.ndarray, ref: int) -> tuple[np.ndarray, np.ndarray]:
    """U and the per-disc derivatives (dx/da, dy/da, dx/db, dy/db) (each (B, N))."""
    n = p0.n
    a = V[:, :n]
    b = np.insert(V[:, n:2 * n - 1], ref, 0.0, axis=1)
    rho = p0.delta + a / p0.ks[:, None]
    cb, sb = np.cos(b), np.sin(b)
    x = np.where(contact, rho * cb, a)
    y = np.where(contact, rho * sb, b)
    one, zero = np.ones_like(a), np.zeros_like(a)
    d = (np.where(contact, cb / p0.ks[:, None], one), np.where(contact, sb / p0.ks[:, None], zero),
         np.where(contact, -rho * sb, zero), np.where(contact, rho * cb, one))
    return np.concatenate([x, np.delete(y, ref, axis=1), V[:, -1:]], axis=1), d


def _polar_system(p0, V, omega_w, contact, ref):
    n = p0.n
    U, (xa, ya, xb, yb) = _to_cart(p0, V, contact, ref)
    R, J = residual_and_jacobian(p0, U, omega_w, contact, ref, full=True)
    Ja = J[:, :, :n] * xa[:, None, :] + J[:, :, n:2 * n] * ya[:, None, :]
    Jb = J[:, :, :n] * xb[:, None, :] + J[:, :, n:2 * n] * yb[:, None, :]
    return R, np.concatenate([Ja, np.delete(Jb, ref, axis=2), J[:, :, -1:]], axis=2), U


def solve_steady(p0: ChainArrays, omega_w: np.ndarray, U0: np.ndarray, contact: np.ndarray, ref: int,
                 max_iter: int = 30, tol: float = 1e-10) -> tuple[np.ndarray, np.ndarray]:
    """Damped Newton (exact Jacobian, polar unknowns) for the rolling equilibrium at the
    whirl rates ``omega_w`` (B,) [rad/s] from the guess ``U0`` (B, 2N), with the discs
    ``contact`` (B, N) on the wall.  ``p0`` must carry no unbalance and no lateral force.

    Returns the solution U (B, 2N) and a bool (B,) that is True where Newton converged:
    scaled step < ``tol`` and residual below 1e-9 of the centripetal force scale M̃ω²δ."""
    contact = np.asarray(contact, dtype=bool) & p0.wall[:, None]
    V = _to_polar(p0, U0, contact, ref)
    fsc = p0.Mt * (omega_w[:, None] ** 2) * p0.delta
    fscale = fsc.max(axis=1)
    sa = np.where(contact, fsc, p0.delta)
    sb = np.delete(np.where(contact, 1.0, p0.delta), ref, axis=1)
    sc = np.concatenate([sa, sb, (np.abs(omega_w) * p0.delta[:, 0] / p0.R[:, 0])[:, None]], axis=1)
    ok = np.zeros(p0.B, dtype=bool)
    active = np.ones(p0.B, dtype=bool)
    for _ in range(max_iter):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        pa = p0.take(idx) if idx.size < p0.B else p0
        ci, wi = contact[idx], omega_w[idx]
        r, J, _ = _polar_system(pa, V[idx], wi, ci, ref)
        try:
            step = np.linalg.solve(J, -r[..., None])[..., 0]
        except np.linalg.LinAlgError:
            step = np.stack([np.linalg.lstsq(J[k], -r[k], rcond=None)[0] for k in range(idx.size)])
        big = np.abs(step / sc[idx]).max(axis=1)
        lam = np.minimum(1.0, 0.3 / np.maximum(big, 1e-300))
        r0 = np.linalg.norm(r / fscale[idx, None], axis=1)
        trial = V[idx] + lam[:, None] * step
        for _ls in range(12):
            Ut, _ = _to_cart(pa, trial, ci, ref)
            rt = np.linalg.norm(residual_and_jacobian(pa, Ut, wi, ci, ref, jac=False)[0] / fscale[idx, None], axis=1)
            worse = ~(rt <= (1.0 - 1e-4 * lam) * r0) & (r0 > 1e-12)
            if not worse.any():
                break
            lam = np.where(worse, 0.5 * lam, lam)
            trial = V[idx] + lam[:, None] * step
        V[idx] = trial
        done = big * lam < tol
        bad = ~np.all(np.isfinite(V[idx]), axis=1)
        ok[idx[done & ~bad]] = True
        active[idx[done | bad]] = False
    U, _ = _to_cart(p0, V, contact, ref)
    res = np.abs(residual_and_jacobian(p0, U, omega_w, contact, ref, jac=False)[0]).max(axis=1)
    ok &= np.all(np.isfinite(U), axis=1) & (res < 1e-9 * fscale)
    return U, ok
