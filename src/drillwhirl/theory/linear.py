"""The chain without wall: forced unbalance response, contact onset, transient from rest.

**Steady response.**  At the constant drive speed Ω [rad/s] the unbalance of disc i is a
force μ_i Ω² e^{i(Ωt + φ_i + θ_i)} (μ = m e [kg m]) on z = x + i y.  The wall-free chain
has the exact steady solution z = z_s + Z e^{iΩt}, θ = θ₀ (constant), with

    (K − Ω² M̃ + iΩ C) Z = μ Ω² e^{i(φ + θ₀)},          K z_s = F_x + i F_y,
    K_t θ₀ = μ Ω² Im(Z e^{−i(φ + θ₀)})                   [N m]

(M̃ = diag(M + m), C = diag(c)).  The twist θ₀ balances the torque the lateral damping
draws from the drive; it only rotates the unbalance phase (for Table 1 θ₀ ~ 1e-4 rad) and
is found by fixed-point iteration.  Torsion is otherwise decoupled: θ̇ = 0, so the spin
equals the drive speed.  The largest radius of disc i is |z_s,i| + |Z_i| [m].

**Forward contact onset** of disc i: the lowest Ω at which |z_s,i| + |Z_i(Ω)| = δ_i,
located on a grid that resolves every resonance (≥ 40 points per half-power bandwidth)
and refined with :func:`scipy.optimize.brentq` to 1e-12 Hz.

**Transient from rest** (the map's quiescent start: at rest at an offset z₀, spinning
with the drive): the linear solution is z(t) = z_s + Z e^{iΩt} + Σ_k a_k v_k e^{λ_k t}
with the 2N eigenpairs (λ_k, v_k) of the first-order form of M̃ z̈ + C ż + K z = 0 and the
a_k fitted to z(0) = z₀, ż(0) = 0.  Its largest radius over a dwell decides whether a
start from rest reaches the wall, which the steady amplitude alone does not (above the
resonance the beating of the free and forced parts reaches ≈ (1 + Ω/ω_n)|Z|).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ..model.chain import DiscChain
from ..model.modes import lateral_modes
from ._access import lateral_frequencies_hz
from .params import ChainArrays, stack, static_offset

TWO_PI = 2.0 * math.pi


def _solve_batched(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.linalg.solve(A, b[..., None])[..., 0]


def steady_response(p: ChainArrays, omega: np.ndarray, twist: bool = True, iterations: int = 4):
    """Steady unbalance response of the wall-free chains at drive speeds ``omega``.

    Parameters
    ----------
    p : ChainArrays
        Batch of B chains.
    omega : ndarray, shape (B,)
        Drive speed Ω [rad/s] for each chain of the batch.
    twist : bool
        Include the steady twist θ₀ in the unbalance phase (see the module docstring).

    Returns
    -------
    Z : complex ndarray (B, N)
        Synchronous amplitude [m] (z = z_s + Z e^{iΩt}).
    theta0 : ndarray (B, N)
        Steady twist [rad].
    """
    om = np.asarray(omega, dtype=float).reshape(-1)
    D = (p.K.astype(complex) - (om ** 2)[:, None, None] * _diag(p.Mt)
         + 1j * om[:, None, None] * _diag(p.c))
    th = np.zeros_like(p.mu)
    Ktp = np.linalg.pinv(p.Kt)
    Z = _solve_batched(D, p.mu * (om ** 2)[:, None] * np.exp(1j * (p.phi + th)))
    for _ in range(iterations if twist else 0):
        tq = p.mu * (om ** 2)[:, None] * np.imag(Z * np.exp(-1j * (p.phi + th)))
        th = np.einsum("bij,bj->bi", Ktp, tq)
        Z = _solve_batched(D, p.mu * (om ** 2)[:, None] * np.exp(1j * (p.phi + th)))
    return Z, th


def _diag(a: np.ndarray) -> np.ndarray:
    out = np.zeros(a.shape + (a.shape[-1],), dtype=a.dtype)
    idx = np.arange(a.shape[-1])
    out[..., idx, idx] = a
    return out


def max_radius(p: ChainArrays, omega: np.ndarray) -> np.ndarray:
    """Largest radius |z_s| + |Z| [m] of every disc (B, N) in steady wall-free whirl."""
    Z, _ = steady_response(p, omega)
    return np.abs(static_offset(p)) + np.abs(Z)


def resolving_grid_hz(chain: DiscChain, f_lo: float, f_hi: float, n_base: int = 2000) -> np.ndarray:
    """Speeds [Hz] in [f_lo, f_hi]: a geometric grid plus ±20 half-power bandwidths
    around every lateral natural frequency at ≥ 40 points per bandwidth.  The modal
    bandwidth uses the modal damping ζ_k = φ_kᵀCφ_k / (2 ω_k) of the mass-normalised
    shapes (a floor of 1e-6 keeps an undamped chain finite)."""
    grid = [np.geomspace(f_lo, f_hi, n_base)]
    modes = lateral_modes(chain)
    f = lateral_frequencies_hz(chain)
    v = np.asarray(modes.mass_normalised, dtype=float)
    C = np.diag(np.asarray(chain.lateral_damping, dtype=float))
    for k, fk in enumerate(f):
        if not fk > 0:
            continue
        zeta = max(float(v[:, k] @ C @ v[:, k]) / (2.0 * TWO_PI * fk), 1e-6)
        bw = zeta * fk
        lo, hi = max(f_lo, fk - 20 * bw), min(f_hi, fk + 20 * bw)
        if hi > lo:
            grid.append(np.linspace(lo, hi, 1601))
    g = np.unique(np.concatenate(grid))
    return g[(g >= f_lo) & (g <= f_hi)]


def contact_intervals_hz(chain: DiscChain, f_lo: float, f_hi: float, lateral_force_n=None) -> list[list[list[float]]]:
    """Per disc, the drive-speed intervals [lo, hi] [Hz] in [f_lo, f_hi] where the
    steady wall-free response reaches the clearance, |z_s,i| + |Z_i| ≥ δ_i.

    An interval that starts at ``f_lo`` (or ends at ``f_hi``) is clipped there: the
    response already (still) reaches the wall at the end of the examined range.
    """
    p = stack(chain, lateral_force_n)
    grid = resolving_grid_hz(chain, f_lo, f_hi)
    zs = np.abs(static_offset(p))[0]
    delta = p.delta[0]

    def g_all(f_hz: np.ndarray) -> np.ndarray:
        q = p.take(np.zeros(f_hz.size, dtype=np.int64))
        Z, _ = steady_response(q, TWO_PI * f_hz)
        return zs + np.abs(Z) - delta

    G = g_all(grid)
    out = []
    for i in range(chain.n):
        def gi(f, i=i):
            return float(g_all(np.array([f]))[0, i])

        above = G[:, i] >= 0
        ivals = []
        start = f_lo if above[0] else None
        for k in range(1, grid.size):
            if above[k] and not above[k - 1]:
                start = brentq(gi, grid[k - 1], grid[k], xtol=1e-12, rtol=1e-14)
            elif above[k - 1] and not above[k]:
                end = brentq(gi, grid[k - 1], grid[k], xtol=1e-12, rtol=1e-14)
                ivals.append([float(start), float(end)])
                start = None
        if start is not None:
            ivals.append([float(start), float(f_hi)])
        out.append(ivals)
    return out


def forward_contact_onset_hz(chain: DiscChain, f_lo: float, f_hi: float, lateral_force_n=None) -> list[float | None]:
    """Per disc, the lowest drive speed [Hz] in (f_lo, f_hi] at which the steady
    wall-free response reaches the clearance (None where it never does).  A disc that
    is already at the wall at ``f_lo`` reports ``f_lo``."""
    return [iv[0][0] if iv else None for iv in contact_intervals_hz(chain, f_lo, f_hi, lateral_force_n)]


# ----------------------------------------------------------------- transient from rest
def _free_parts(p: ChainArrays, om: np.ndarray, offset_m):
    """Steady parts and free-vibration phasors of the start from rest: Z, z_s, the
    eigenvalues λ (B, 2N) and the position phasors a_k v_k (B, N, 2N)."""
    B, n = p.B, p.n
    Z, _ = steady_response(p, om)
    zs = static_offset(p)
    z0 = np.zeros((B, n), complex) if offset_m is None else np.asarray(offset_m, dtype=float).astype(complex)
    Minv = 1.0 / p.Mt
    A = np.zeros((B, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n] = -Minv[:, :, None] * p.K
    A[:, n:, n:] = -_diag(Minv * p.c)
    lam, V = np.linalg.eig(A)                          # (B, 2N), (B, 2N, 2N)
    # initial condition of the free part: z_h(0) = z0 − z_s − Z, ż_h(0) = −iΩZ
    rhs = np.concatenate([z0 - zs - Z, -1j * om[:, None] * Z], axis=1)
    coef = _solve_batched(V, rhs)
    return Z, zs, z0, lam, V[:, :n, :] * coef[:, None, :]


def transient_reaches(p: ChainArrays, omega: np.ndarray, level: np.ndarray | None, duration_s: float,
                      offset_m: np.ndarray | None = None, samples_per_period: int = 12,
                      chunk: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """Whether the wall-free start from rest reaches the radius ``level`` (B, N) [m]
    within ``duration_s``, decided exactly (up to the sampling) and cheaply.

    In the frame of the drive the radius is |Z + z_s e^{−iΩt} + Σ_k a_k v_k e^{(λ_k − iΩ)t}|.
    It is sampled in chunks at ``samples_per_period`` points per period of the fastest
    relative rotation max_k |Im λ_k − Ω| (between samples the phasors turn by ≤ 2π/12,
    so a sampled maximum is within 1 − cos(π/12) = 3.4 % of the true one in the worst
    case); a cell is decided *yes* as soon as a sample reaches ``level`` and *no* as soon
    as the bound |z_s| + |Z| + Σ_k |a_k v_k| e^{Re λ_k t} on everything later falls below
    it.  ``level=None`` runs until the bound falls below the running maximum (the peak).
    Returns (reaches (B, N) bool, largest sampled radius so far (B, N) [m]).
    """
    om = np.asarray(omega, dtype=float).reshape(-1)
    Z, zs, z0, lam, amp = _free_parts(p, om, offset_m)
    B, n = p.B, p.n
    peak_mode = level is None       # run until nothing later can exceed the running maximum
    level = np.full((B, n), np.inf) if peak_mode else np.broadcast_to(np.asarray(level, dtype=float), (B, n))
    steady = np.abs(zs) + np.abs(Z)
    amp_abs = np.abs(amp)                              # (B, N, 2N)
    running = np.abs(z0 + 0.0)
    yes = (running >= level) | (steady >= level)
    no = ~yes & (steady + amp_abs.sum(axis=-1) < (running if peak_mode else level))
    rel = np.abs(lam.imag - om[:, None]).max(axis=1) + np.abs(om) + 1e-12
    dt = 2.0 * math.pi / (samples_per_period * rel)   # (B,)
    t0 = np.zeros(B)
    j = np.arange(chunk)
    while True:
        und = ~(yes | no).all(axis=1) & (t0 < duration_s)
        b = np.flatnonzero(und)
        if b.size == 0:
            break
        t = np.minimum(t0[b, None] + dt[b, None] * j[None, :], duration_s)           # (b, J)
        ph = np.exp((lam[b][:, None, :] - 1j * om[b][:, None, None]) * t[:, :, None])  # (b, J, 2N)
        zr = Z[b][:, None, :] + np.exp(-1j * om[b][:, None] * t)[:, :, None] * zs[b][:, None, :] \
            + np.einsum("bjk,bik->bji", ph, amp[b])
        running[b] = np.maximum(running[b], np.abs(zr).max(axis=1))
        t_next = t[:, -1]
        bound = steady[b] + np.einsum("bik,bk->bi", amp_abs[b], np.exp(lam[b].real[:, :] * t_next[:, None]))
        yes[b] |= running[b] >= level[b]
        no[b] |= ~yes[b] & (bound < (running[b] if peak_mode else level[b]))
        t0[b] = t_next + dt[b]
        done_time = t0[b] >= duration_s
        no[b[done_time]] |= ~yes[b[done_time]]
    return yes, running


def transient_peak(p: ChainArrays, omega: np.ndarray, duration_s: float, offset_m: np.ndarray | None = None,
                   samples_per_period: int = 12) -> np.ndarray:
    """Largest sampled radius [m] (B, N) of the wall-free start from rest over
    ``duration_s`` (see :func:`transient_reaches`, asked for an unreachable level)."""
    _, peak = transient_reaches(p, omega, None, duration_s, offset_m, samples_per_period)
    return peak
