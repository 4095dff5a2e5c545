"""Rolling backward whirl (dry whip) of an N-disc chain: steady states and their checks.

**Steady state.**  Without unbalance and lateral force, every disc whirls on a circle at
one common rate ω < 0 (backward): z_i = r_i e^{iωt}, r_i = ρ_i e^{iβ_i}.  In the frame
rotating at ω this is an equilibrium (:mod:`drillwhirl.theory.frame`), so per disc

    (K − ω² M̃ + iω C) r = n̂ ⊙ (−F_n + i F_t),          n̂_i = r_i/ρ_i          [N]
    F_n,i = k_s (ρ_i − δ_i) ≥ 0        (ρ̇ = 0: wall penetration ρ = δ + F_n/k_s)
    F_t,i = −μ_d tanh(V_i/V_0) F_n,i,   V_i = Ω R_i + ρ_i ω                      [m/s]
    K_t θ = R F_t                       (constant twist; θ̇ = 0, spin = drive speed Ω)

For one disc or a symmetric chain the radial and tangential parts read
F_n = (M̃ω² − k)ρ (the wall supplies the centripetal force the shaft does not) and
|F_t| = |ω| c ρ (friction drives the whirl against the lateral damping).  Rolling needs

1. **the wall pressed**, F_n,i ≥ 0 at every contact disc: ω² ≥ ω_n² for a modal pattern,
   i.e. Ω ≥ f_n δ/R (the kinematic floor);
2. **friction available ≥ friction needed**, tanh(V/V_0) = |F_t|/(μ_d F_n) < 1, with the
   slip V = V_0 artanh(|ω| c ρ/(μ_d F_n)) the tanh law needs; the kinematics then give
   ω = −(Ω R − V)/ρ, so Ω(ω) = (V − ρω)/R has a minimum (a fold) where the slip demand
   grows faster than the rolling speed falls: the **drop** of a run-down (V_0 → 0
   recovers Coulomb's μ_d(M̃ω² − k) = |ω| c);
3. **stability** of the equilibrium of the ω-frame: every eigenvalue of the 6N×6N
   Jacobian (lateral, torsion, with the frozen contact mode) in the left half-plane,
   except the zero eigenvalue of the rotational symmetry;
4. **no lift-off under the unbalance**: seen from the ω-frame the unbalance is a force
   μΩ² at the rate ν = Ω − ω (and a constant lateral force one at −ω); its first-order
   response q₁ = Re(Q e^{iνt}), (iν − A) Q = G, modulates the normal force by
   |∂F_n/∂q · Q|, which must stay below F_n.  The test is applied where the first-order
   response is self-consistent, i.e. its slip oscillation |∂V/∂q · Q| stays within the
   linear range V_0 of the tanh law; beyond it friction saturates and detunes the
   rolling-torsion resonance (torsion with the inertia J̃ + M̃R² of a rolling disc) that
   amplified the forcing, and the point is flagged ``saturated`` instead.

The branch is parametrised by the whirl rate |ω| (from fast to slow) with Ω as an
unknown, which passes the fold of Ω without a turning point; one branch per *family*
(the sign pattern of a lateral mode shape: which discs whirl on the same side).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.chain import DiscChain
from ._access import lateral_frequencies_hz, lateral_shapes
from .frame import first_harmonic, jacobian, rotating_rhs, state_scale
from .params import ChainArrays

TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class Family:
    """A family of rolling states: discs with ``sign`` +1 whirl on the same side of the
    hole as disc ``ref``, −1 on the opposite side; ``contact`` marks the discs assumed on
    the wall (the others follow the chain freely)."""

    mode: int
    sign: np.ndarray
    contact: np.ndarray
    ref: int


def families(chain: DiscChain, node_fraction: float = 0.05) -> list[Family]:
    """One family per lateral mode: the sign pattern of its shape; a disc whose modal
    amplitude is below ``node_fraction`` of the largest (a node) is left off the wall."""
    shapes = lateral_shapes(chain)
    out = []
    for k in range(shapes.shape[1]):
        phi = shapes[:, k]
        big = np.abs(phi) >= node_fraction * np.abs(phi).max()
        ref = int(np.argmax(np.abs(phi)))
        sign = np.where(phi * phi[ref] >= 0, 1.0, -1.0)
        out.append(Family(mode=k + 1, sign=sign, contact=big, ref=ref))
    return out


def floor_rate(p: ChainArrays, fam: Family, freqs_hz: np.ndarray) -> np.ndarray:
    """Whirl rate [rad/s] (B,) below which the family cannot press the wall: ω_n of its
    mode (the kinematic floor is Ω = ω_n δ/R)."""
    return TWO_PI * np.broadcast_to(freqs_hz[..., fam.mode - 1], (p.B,)).astype(float)


# --------------------------------------------------------------------- steady solve
def _state(p: ChainArrays, U: np.ndarray, ref: int) -> np.ndarray:
    """Rotating-frame state q (B, 6N) of the unknowns U = [Re r, Im r without ref, Ω]."""
    n = p.n
    re = U[:, :n]
    im = np.insert(U[:, n:2 * n - 1], ref, 0.0, axis=1)
    z = np.zeros((p.B, 4 * n))
    return np.concatenate([re, im, z], axis=1)


def _residual(p0: ChainArrays, U, omega_w, contact, ref):
    """M̃ ẅ of the state at rest in the ω-frame, from the general equations (a check)."""
    q = _state(p0, U, ref)
    dq = rotating_rhs(p0, q, omega_w, U[:, -1], 0.0, contact)
    n = p0.n
    return np.concatenate([dq[:, 3 * n:4 * n], dq[:, 4 * n:5 * n]], axis=1) * np.concatenate([p0.Mt, p0.Mt], axis=1)


def residual_and_jacobian(p0: ChainArrays, U: np.ndarray, omega_w: np.ndarray, contact: np.ndarray, ref: int):
    """Residual R (B, 2N) [N] of the rolling equilibrium and its exact Jacobian (B, 2N, 2N).

    With w = x + i y the disc positions in the ω-frame (ẇ = 0, so ρ̇ = 0 and
    V = ΩR + ωρ), R = (M̃ω² − K − iωC) w − F_n n̂ + F_t t̂ per disc (real and imaginary
    parts stacked), F_n = k_s(ρ − δ), F_t = −μ_d tanh(V/V_0) F_n.  The unknowns are
    U = [x (N), y without the reference disc (N − 1), Ω]; derivatives:
    ∂F_n/∂w = k_s n̂, ∂V/∂w = ω n̂, ∂n̂/∂w = (I − n̂n̂ᵀ)/ρ, ∂t̂/∂w = J(I − n̂n̂ᵀ)/ρ,
    ∂F_t/∂w = −μ_d (T' ω F_n + T k_s) n̂, ∂F_t/∂Ω = −μ_d T' R F_n (T = tanh, T' its
    derivative in V).  Checked against the general equations in the tests."""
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
    cols = [j for j in range(2 * n + 1) if j != n + ref]
    return R, J[:, :, cols]


def solve_steady(p0: ChainArrays, omega_w: np.ndarray, U0: np.ndarray, fam: Family, max_iter: int = 30,
                 tol: float = 1e-11) -> tuple[np.ndarray, np.ndarray]:
    """Newton's method (exact Jacobian) for the rolling equilibrium at whirl rates
    ``omega_w`` (B,) [rad/s] from the guess ``U0`` (B, 2N).  ``p0`` must carry no
    unbalance and no lateral force.

    Returns the solution U (B, 2N) and a bool (B,) that is True where Newton converged
    (scaled step < ``tol`` and residual below 1e-9 of the centripetal force scale)."""
    U = U0.copy()
    n = p0.n
    contact = np.broadcast_to(fam.contact, (p0.B, n))
    sc = np.concatenate([p0.delta, p0.delta[:, :n - 1], (np.abs(omega_w) * p0.delta[:, 0] / p0.R[:, 0])[:, None]],
                        axis=1)
    fscale = (p0.Mt * omega_w[:, None] ** 2 * p0.delta).max(axis=1) + p0.ks * 1e-12
    ok = np.zeros(p0.B, dtype=bool)
    active = np.ones(p0.B, dtype=bool)
    for _ in range(max_iter):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        pa = p0.take(idx) if idx.size < p0.B else p0
        r, J = residual_and_jacobian(pa, U[idx], omega_w[idx], contact[idx], fam.ref)
        try:
            step = np.linalg.solve(J, -r[..., None])[..., 0]
        except np.linalg.LinAlgError:
            step = np.stack([np.linalg.lstsq(J[k], -r[k], rcond=None)[0] for k in range(idx.size)])
        # damp steps that would move a radius by more than 20 % of the clearance
        big = np.abs(step / sc[idx]).max(axis=1)
        lam = np.minimum(1.0, 0.2 / np.maximum(big, 1e-300))
        U[idx] += lam[:, None] * step
        done = big * lam < tol
        bad = ~np.all(np.isfinite(U[idx]), axis=1)
        ok[idx[done & ~bad]] = True
        active[idx[done | bad]] = False
    res = np.abs(residual_and_jacobian(p0, U, omega_w, contact, fam.ref)[0]).max(axis=1)
    ok &= res < 1e-9 * fscale
    return U, ok


@dataclass(frozen=True)
class RollingBranch:
    """A rolling backward-whirl branch of B chains sampled at K whirl rates.

    Arrays have shape (B, K) or (B, K, N); NaN where the branch does not exist.
    Attributes: ``whirl`` ω [rad/s] (< 0), ``speed`` drive Ω [rad/s], ``radius`` ρ [m],
    ``phase`` β [rad], ``normal_force`` F_n [N], ``friction_force`` F_t [N] (along t̂),
    ``slip`` V [m/s], ``friction_ratio`` |F_t|/(μ_d F_n), ``twist`` θ [rad],
    ``max_real_eig`` the largest real part of the Jacobian's eigenvalues without the
    symmetry zero [1/s], ``fn_modulation`` |δF_n| of the unbalance and lateral force
    [N], ``slip_modulation`` |δV| [m/s], ``solved`` (B, K) bool, the ``family`` and
    the chains' slip speeds ``V0`` (B,) [m/s]."""

    family: Family
    whirl: np.ndarray
    speed: np.ndarray
    radius: np.ndarray
    phase: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    slip: np.ndarray
    friction_ratio: np.ndarray
    twist: np.ndarray
    max_real_eig: np.ndarray
    fn_modulation: np.ndarray
    slip_modulation: np.ndarray
    solved: np.ndarray
    V0: np.ndarray | None = None

    def checks(self, stability_tol: float = 0.0) -> dict[str, np.ndarray]:
        """The rolling conditions (B, K) as bools: ``pressed`` (F_n ≥ 0 on every
        contact disc), ``friction`` (friction ratio < 1), ``stable`` (max real part ≤
        ``stability_tol``), ``no_lift_off`` (F_n − |δF_n| > 0 on every contact disc,
        tested where the first-order response is self-consistent) and ``saturated``
        (the first-order slip oscillation |δV| exceeds V_0 at some contact disc: the tanh
        law is outside its linear range, friction saturates and detunes the resonance
        that amplified the forcing, so the first-order margin is no evidence of lift-off
        and is not applied)."""
        c = self.family.contact
        fn = np.where(c, self.normal_force, np.inf)
        V0 = self.V0[:, None, None] if self.V0 is not None else np.inf
        with np.errstate(invalid="ignore"):
            pressed = self.solved & np.all(fn >= 0, axis=-1)
            friction = self.solved & np.all(np.where(c, self.friction_ratio, 0.0) < 1.0, axis=-1)
            stable = self.solved & (self.max_real_eig <= stability_tol)
            sat = self.solved & np.any(np.where(c, self.slip_modulation > V0, False), axis=-1)
            lift = self.solved & (np.all(np.where(c, self.normal_force - self.fn_modulation, np.inf) > 0, axis=-1)
                                  | sat)
        return {"pressed": pressed, "friction": friction, "stable": stable, "no_lift_off": lift, "saturated": sat}

    def admissible(self, stability_tol: float = 0.0) -> np.ndarray:
        """All four conditions (B, K)."""
        ch = self.checks(stability_tol)
        return ch["pressed"] & ch["friction"] & ch["stable"] & ch["no_lift_off"]


def whirl_grid(p: ChainArrays, fam: Family, top_speed: np.ndarray, freqs_hz: np.ndarray, K: int = 240) -> np.ndarray:
    """Whirl rates |ω| (B, K) [rad/s], from 1.02 (R/ρ)Ω_top down to just above the
    family's floor rate, clustered quadratically toward the floor (where the fold is)."""
    lo = floor_rate(p, fam, freqs_hz) * (1.0 + 1e-6)
    hi = np.maximum(1.02 * np.max(p.R / p.delta, axis=1) * top_speed, 1.5 * lo)
    s = np.linspace(1.0, 0.0, K) ** 2
    return lo[:, None] + (hi - lo)[:, None] * s[None, :]


def rolling_branch(p: ChainArrays, fam: Family, rates: np.ndarray, eig: bool = True) -> RollingBranch:
    """Continue the rolling branch of ``fam`` over the whirl rates |ω| ``rates`` (B, K),
    from the first (fastest, guess: ideal rolling at ρ = δ) to the last, each solution
    the guess of the next.  A chain's branch ends at its first failed Newton solve or
    where the slip would exceed the surface speed (friction ratio → 1)."""
    B, n = p.B, p.n
    K = rates.shape[1]
    p0 = p.without_unbalance().without_lateral_force()
    W = -np.asarray(rates, dtype=float)
    U = np.zeros((B, K, 2 * n))
    solved = np.zeros((B, K), dtype=bool)
    sign = fam.sign
    guess = np.concatenate([(sign * p.delta), np.zeros((B, n - 1)),
                            (rates[:, 0] * np.mean(p.delta / p.R, axis=1))[:, None]], axis=1)
    alive = np.ones(B, dtype=bool)
    prev = guess.copy()
    prev2 = None
    for k in range(K):
        idx = np.flatnonzero(alive)
        if idx.size == 0:
            break
        g = prev[idx]
        if prev2 is not None and k >= 2:          # secant predictor in the whirl rate
            dw = (W[idx, k] - W[idx, k - 1]) / np.where(W[idx, k - 1] != W[idx, k - 2],
                                                         W[idx, k - 1] - W[idx, k - 2], 1.0)
            g = prev[idx] + dw[:, None] * (prev[idx] - prev2[idx])
        Uk, ok = solve_steady(p0.take(idx), W[idx, k], g, fam)
        if not ok.all():                          # retry from the previous point itself
            bad = ~ok
            U2, ok2 = solve_steady(p0.take(idx[bad]), W[idx[bad], k], prev[idx[bad]], fam)
            Uk[bad], ok[bad] = U2, ok2
        U[idx, k] = Uk
        solved[idx, k] = ok
        prev2 = prev.copy()
        prev[idx[ok]] = Uk[ok]
        alive[idx[~ok]] = False
    return _evaluate(p, fam, W, U, solved, eig)


def _evaluate(p: ChainArrays, fam: Family, W: np.ndarray, U: np.ndarray, solved: np.ndarray,
              eig: bool) -> RollingBranch:
    """Forces, slip, twist, stability and lift-off margin at every solved point."""
    B, K = W.shape
    n = p.n
    flat = np.repeat(np.arange(B), K)
    pf = p.take(flat)
    Uf = U.reshape(B * K, 2 * n)
    Wf = W.reshape(-1)
    sol = solved.reshape(-1)
    nan = np.full((B * K, n), np.nan)
    out = {k: nan.copy() for k in ("radius", "phase", "fn", "ft", "slip", "ratio", "twist", "mod", "vmod")}
    maxre = np.full(B * K, np.nan)
    speed = np.where(sol, Uf[:, -1], np.nan)
    idx = np.flatnonzero(sol)
    if idx.size:
        pa = pf.take(idx)
        p0 = pa.without_unbalance().without_lateral_force()
        q = _state(p0, Uf[idx], fam.ref)
        contact = np.broadcast_to(fam.contact, (idx.size, n))
        om_w, om_d = Wf[idx], Uf[idx, -1]
        _, parts = rotating_rhs(p0, q, om_w, om_d, 0.0, contact, parts=True)
        ft = parts["ft"]
        tw = np.einsum("bij,bj->bi", np.linalg.pinv(p0.Kt), p0.R * ft)
        q[:, 2 * n:3 * n] = tw
        out["radius"][idx] = parts["rho"]
        out["phase"][idx] = np.arctan2(q[:, n:2 * n], q[:, :n])
        out["fn"][idx] = parts["fn"]
        out["ft"][idx] = ft
        out["slip"][idx] = parts["vrel"]
        with np.errstate(invalid="ignore", divide="ignore"):
            out["ratio"][idx] = np.where(contact, np.abs(ft) / (p0.mud[:, None] * parts["fn"]), 0.0)
        out["twist"][idx] = tw
        if eig:
            mr, mod, vmod = _stability_and_modulation(pa, p0, q, om_w, om_d, contact)
            maxre[idx] = mr
            out["mod"][idx] = mod
            out["vmod"][idx] = vmod
    shape = (B, K)
    r = lambda a: a.reshape(shape + (n,))
    return RollingBranch(family=fam, whirl=np.where(solved, W, np.nan), speed=speed.reshape(shape),
                         radius=r(out["radius"]), phase=r(out["phase"]), normal_force=r(out["fn"]),
                         friction_force=r(out["ft"]), slip=r(out["slip"]), friction_ratio=r(out["ratio"]),
                         twist=r(out["twist"]), max_real_eig=maxre.reshape(shape),
                         fn_modulation=r(out["mod"]), slip_modulation=r(out["vmod"]), solved=solved, V0=p.V0.copy())


def _stability_and_modulation(pa: ChainArrays, p0: ChainArrays, q, om_w, om_d, contact):
    """Largest real eigenvalue without the symmetry zero (B,) and |δF_n| (B, N)."""
    n = p0.n
    sc = state_scale(p0, om_w)
    f = lambda qq: rotating_rhs(p0, qq, om_w, om_d, 0.0, contact)
    A = jacobian(f, q, sc)
    lam = np.linalg.eigvals(A)
    # drop the eigenvalue of the rotational symmetry (the one closest to zero)
    j0 = np.argmin(np.abs(lam), axis=1)
    keep = np.ones(lam.shape, dtype=bool)
    keep[np.arange(lam.shape[0]), j0] = False
    maxre = np.where(keep, lam.real, -np.inf).max(axis=1)
    # first-order response to the unbalance (rate Ω − ω) and the lateral force (rate −ω)
    def fn_v(qq):
        pt = rotating_rhs(p0, qq, om_w, om_d, 0.0, contact, parts=True)[1]
        return np.concatenate([pt["fn"], pt["vrel"]], axis=1)
    Jfv = jacobian(fn_v, q, sc)                                   # (B, 2N, 6N)
    base = f(q)
    mod = np.zeros((q.shape[0], n))
    vmod = np.zeros((q.shape[0], n))
    eye = np.eye(6 * n)
    for kind, rate in (("unbalance", om_d - om_w), ("lateral", -om_w)):
        if kind == "unbalance":
            if not np.any(pa.mu):
                continue
            pk = pa.without_lateral_force()
        else:
            if not np.any(pa.F):
                continue
            pk = pa.without_unbalance()
        G = first_harmonic(lambda t: rotating_rhs(pk, q, om_w, om_d, t, contact) - base, rate)
        Q = np.linalg.solve(1j * rate[:, None, None] * eye - A, G[..., None])[..., 0]
        d = np.abs(np.einsum("bij,bj->bi", Jfv, Q))
        mod += d[:, :n]
        vmod += d[:, n:]
    return maxre, mod, vmod
