"""The equations of motion of the disc chain in a rotating frame (numpy, batched).

This is the model of :mod:`drillwhirl.model.dynamics` written for analysis instead of
integration.  With the disc centre z = x + i y, the frame rotating at the rate ϖ
(``frame_rate``, rad/s) carries the coordinates w = e^{−iϖt} z, so

    z = e^{iϖt} w,   ż = e^{iϖt}(ẇ + iϖ w),   ẅ = e^{−iϖt} z̈ − 2iϖ ẇ + ϖ² w.

z̈ and θ̈ come from the inertial equations (drive at the constant speed Ω, Ψ = Ω t,
Ψ̈ = 0; a = Ψ + θ + φ; spin Ω_s = Ω + θ̇):

    M̃ ẍ − μ sin a θ̈ = μ Ω_s² cos a + F_x
    M̃ ÿ + μ cos a θ̈ = μ Ω_s² sin a + F_y
    −μ sin a ẍ + μ cos a ÿ + J̃ θ̈ = M_θ

with F = −K z − c ż + F_lat + wall, M_θ = −K_t θ − c_t θ̇ + R F_t, the wall normal force
F_n = k_s (ρ − δ) + c_s ρ̇ along −n̂ and friction F_t = −μ_d tanh(V_rel/V_0) F_n along
t̂ = i n̂, V_rel = Ω_s R + (x ẏ − y ẋ)/ρ [m/s].

The wall and friction depend on ρ, ρ̇ and V_rel only, which do not change under a
rotation, so without unbalance (μ = 0) and lateral force the equations in any rotating
frame are autonomous: a circular whirl at ϖ is an *equilibrium* of the ϖ-frame.  In the
frame of the drive (ϖ = Ω) the unbalance is steady too: forward synchronous whirl, with
or without wall contact, is an equilibrium there.  The unbalance seen from a frame
rotating at ϖ ≠ Ω is periodic at Ω − ϖ, a constant lateral force at −ϖ.

**Contact mode.**  As in the integrators, whether the wall pushes disc i is a discrete
mode given by the caller (``contact``, bool (B, N)): inside a mode the right-hand side is
smooth, so Jacobians are the ones of the smooth branch (and F_n may come out negative,
which the caller checks: "the wall cannot pull").

State layout (as in :mod:`drillwhirl.model.dynamics`, without the work integrals):
q = [w_x(N), w_y(N), θ(N), ẇ_x(N), ẇ_y(N), θ̇(N)], shape (B, 6N).
"""
from __future__ import annotations

import numpy as np

from .params import ChainArrays


def _col(a, B):
    """A per-chain scalar as a (B, 1) column."""
    return np.broadcast_to(np.asarray(a, dtype=float), (B,)).reshape(B, 1)


def rotating_rhs(p: ChainArrays, q: np.ndarray, frame_rate, drive_rate, t=0.0, contact=None,
                 parts: bool = False, friction_level=None):
    """dq/dt in the frame rotating at ``frame_rate`` [rad/s] (see the module docstring).

    Parameters
    ----------
    p : ChainArrays
        Batch of B chains.
    q : ndarray, shape (B, 6N)
        Rotating-frame state.
    frame_rate, drive_rate : array_like, shape (B,) or scalar
        ϖ and the drive speed Ω [rad/s].
    t : array_like, shape (B,) or scalar
        Time [s]; the drive angle is Ψ = Ω t and the frame angle ϖ t.
    contact : ndarray of bool, shape (B, N), optional
        Contact mode (wall pushing); default ρ > δ where the wall is enabled.
    parts : bool
        Also return a dict with ``fn``, ``ft`` [N], ``vrel`` [m/s], ``rho`` [m] and
        ``spin`` [rad/s], each (B, N).
    friction_level : ndarray (B, N), optional
        Replace tanh(V_rel/V_0) by this fixed value (saturated Coulomb friction,
        F_t = −μ_d · level · F_n, with no dependence on the slip): the large-amplitude
        (describing-function) limit of the tanh law used for forced responses.

    Returns
    -------
    ndarray, shape (B, 6N) (and the dict if ``parts``).
    """
    B, n = p.B, p.n
    q = np.asarray(q, dtype=float)
    wx, wy, th, vwx, vwy, thd = (q[:, k * n:(k + 1) * n] for k in range(6))
    om_f = _col(frame_rate, B)
    om = _col(drive_rate, B)
    tt = _col(t, B)
    ca, sa = np.cos(om_f * tt), np.sin(om_f * tt)
    x = ca * wx - sa * wy
    y = sa * wx + ca * wy
    u = vwx - om_f * wy
    v = vwy + om_f * wx
    vx = ca * u - sa * v
    vy = sa * u + ca * v
    spin = om + thd
    fx = -np.einsum("bij,bj->bi", p.K, x) - p.c * vx + p.F[..., 0]
    fy = -np.einsum("bij,bj->bi", p.K, y) - p.c * vy + p.F[..., 1]
    tq = -np.einsum("bij,bj->bi", p.Kt, th) - p.ct * thd
    rho = np.hypot(x, y)
    safe = np.where(rho > 0, rho, 1.0)
    nx = np.where(rho > 0, x / safe, 1.0)
    ny = np.where(rho > 0, y / safe, 0.0)
    rhod = nx * vx + ny * vy
    if contact is None:
        contact = (rho > p.delta) & p.wall[:, None]
    contact = np.asarray(contact, dtype=bool) & p.wall[:, None]
    ks, cs = p.ks[:, None], p.cs[:, None]
    fn = np.where(contact, ks * (rho - p.delta) + cs * rhod, 0.0)
    vrel = spin * p.R + nx * vy - ny * vx
    level = np.tanh(vrel / p.V0[:, None]) if friction_level is None else friction_level
    ft = -p.mud[:, None] * level * fn
    fx = fx - fn * nx - ft * ny
    fy = fy - fn * ny + ft * nx
    tq = tq + p.R * ft
    a = om * tt + th + p.phi
    s, co = np.sin(a), np.cos(a)
    mo2 = p.mu * spin * spin
    b1 = mo2 * co + fx
    b2 = mo2 * s + fy
    schur = p.Jt - p.mu ** 2 / p.Mt
    thdd = (tq + p.mu * (s * b1 - co * b2) / p.Mt) / schur
    ax = (b1 + p.mu * s * thdd) / p.Mt
    ay = (b2 - p.mu * co * thdd) / p.Mt
    awx = ca * ax + sa * ay
    awy = -sa * ax + ca * ay
    wxx = awx + 2.0 * om_f * vwy + om_f ** 2 * wx
    wyy = awy - 2.0 * om_f * vwx + om_f ** 2 * wy
    dq = np.concatenate([vwx, vwy, thd, wxx, wyy, thdd], axis=1)
    if parts:
        return dq, {"fn": fn, "ft": ft, "vrel": vrel, "rho": rho, "spin": spin}
    return dq


def state_scale(p: ChainArrays, rate) -> np.ndarray:
    """Typical size of each state component (B, 6N) for finite-difference steps:
    δ for positions, 0.01 rad for twists, δ·|rate| and 0.01·|rate| for their rates."""
    B, n = p.B, p.n
    r = np.abs(_col(rate, B)) + 1e-3
    d = p.delta
    tw = np.full((B, n), 1e-2)
    return np.concatenate([d, d, tw, d * r, d * r, tw * r], axis=1)


def jacobian(fun, q: np.ndarray, scale: np.ndarray, rel_step: float = 1e-6) -> np.ndarray:
    """Central-difference Jacobian of a batched function ``fun(q) -> (B, m)`` at
    ``q`` (B, k), with steps ``rel_step × scale`` (B, k).  Returns (B, m, k).

    The truncation error is O(h²) relative to the curvature of ``fun`` and the round-off
    O(ε/h); with h = 1e-6 of the state scale both are ~1e-10 of the entries."""
    q = np.asarray(q, dtype=float)
    B, k = q.shape
    cols = []
    for j in range(k):
        h = rel_step * scale[:, j]
        dq = np.zeros_like(q)
        dq[:, j] = h
        cols.append((fun(q + dq) - fun(q - dq)) / (2.0 * h[:, None]))
    return np.stack(cols, axis=-1)


def first_harmonic(fun, period_rate, n_samples: int = 16) -> np.ndarray:
    """Complex amplitude G of the first harmonic of a periodic batched function,
    ``fun(t) ≈ Re(G e^{iνt})`` with ν = ``period_rate`` (B,) [rad/s]; ``fun(t)`` takes a
    (B,) time array and returns (B, m).  Exact for trigonometric polynomials of degree
    < n_samples/2 (discrete Fourier transform over one period)."""
    nu = np.asarray(period_rate, dtype=float)
    acc = 0.0
    for k in range(n_samples):
        ph = 2.0 * np.pi * k / n_samples
        t = ph / nu
        acc = acc + fun(t) * np.exp(-1j * ph)
    return 2.0 * acc / n_samples
