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
   except the zero eigenvalue of the rotational symmetry, which is deflated exactly
   (:mod:`drillwhirl.theory.perturbation`);
4. **no lift-off under the unbalance**: seen from the ω-frame the unbalance is a force
   μΩ² at the rate ν = Ω − ω (and a constant lateral force one at −ω); its first-order
   response q₁ = Re(Q e^{iνt}), (iν − A) Q = G, modulates the normal force by
   |∂F_n/∂q · Q|, which must stay below F_n.  Where that response's slip swing
   |∂V/∂q · Q| exceeds the linear range V_0 of the tanh law, it is recomputed with
   saturated friction (no slope in V, the describing-function limit), which removes the
   rolling-torsion resonance (torsion with the inertia J̃ + M̃R² of a rolling disc) that
   only the friction's rolling constraint creates; the point is flagged ``saturated``.

The branch is parametrised by the whirl rate |ω| (from fast to slow) with Ω as an
unknown, which passes the fold of Ω without a turning point; one branch per *family*
(the sign pattern of a lateral mode shape: which discs whirl on the same side).  The
discs on the wall form an active set: a disc the chain would have to pull (F_n < 0)
leaves the wall and follows the chain freely, a free disc outside its clearance is put
back (:func:`_solve_active`).  The steady equations are solved by
:mod:`drillwhirl.theory.rolling_solve`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.chain import DiscChain
from ._access import lateral_shapes
from .frame import rotating_rhs
from .params import ChainArrays
from .perturbation import stability_and_modulation
from .rolling_solve import ideal_guess, solve_steady, state_of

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


@dataclass(frozen=True)
class RollingBranch:
    """A rolling backward-whirl branch of B chains sampled at K whirl rates.

    Arrays have shape (B, K) or (B, K, N); NaN where the branch was not found.
    Attributes: ``whirl`` ω [rad/s] (< 0), ``speed`` drive Ω [rad/s], ``radius`` ρ [m],
    ``phase`` β [rad], ``normal_force`` F_n [N], ``friction_force`` F_t [N] (along t̂),
    ``slip`` V [m/s], ``friction_ratio`` |F_t|/(μ_d F_n), ``twist`` θ [rad],
    ``max_real_eig`` the largest real part of the Jacobian's eigenvalues without the
    symmetry zero [1/s], ``fn_modulation`` |δF_n| of the unbalance and lateral force
    [N], ``slip_modulation`` |δV| [m/s], ``saturated`` (B, K) where they are those of
    saturated friction, ``contact`` (B, K, N) the discs on the wall
    (an active set: a disc the chain would have to pull leaves the wall), ``solved``
    (B, K) bool, the ``family`` and the chains' slip speeds ``V0`` (B,) [m/s]."""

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
    contact: np.ndarray
    solved: np.ndarray
    V0: np.ndarray
    saturated: np.ndarray

    def checks(self, stability_tol: float = 0.0) -> dict[str, np.ndarray]:
        """The rolling conditions (B, K) as bools: ``pressed`` (F_n ≥ 0 on every disc on
        the wall — the active set keeps the others inside the clearance), ``friction``
        (friction ratio < 1), ``stable`` (max real part ≤ ``stability_tol``),
        ``no_lift_off`` (F_n − |δF_n| > 0 on every disc on the wall), and, for
        information, ``saturated`` (the first-order slip swing exceeded V_0, so |δF_n| is
        the response with saturated friction, see :mod:`drillwhirl.theory.perturbation`)."""
        c = self.contact
        with np.errstate(invalid="ignore"):
            pressed = self.solved & np.all(np.where(c, self.normal_force >= 0, True), axis=-1) & c.any(axis=-1)
            friction = self.solved & np.all(np.where(c, self.friction_ratio, 0.0) < 1.0, axis=-1)
            stable = self.solved & (self.max_real_eig <= stability_tol)
            lift = self.solved & np.all(np.where(c, self.normal_force - self.fn_modulation, np.inf) > 0, axis=-1)
        return {"pressed": pressed, "friction": friction, "stable": stable, "no_lift_off": lift,
                "saturated": self.solved & self.saturated}

    def admissible(self, stability_tol: float = 0.0) -> np.ndarray:
        """All four conditions (B, K)."""
        ch = self.checks(stability_tol)
        return ch["pressed"] & ch["friction"] & ch["stable"] & ch["no_lift_off"]


def whirl_grid(p: ChainArrays, fam: Family, top_speed: np.ndarray, freqs_hz: np.ndarray, K: int = 240) -> np.ndarray:
    """Whirl rates |ω| (B, K) [rad/s], from 1.02 (R/δ)Ω_top down to just above the
    family's floor rate, clustered quadratically toward the floor (where the fold is)."""
    lo = floor_rate(p, fam, freqs_hz) * (1.0 + 1e-6)
    hi = np.maximum(1.02 * np.max(p.R / p.delta, axis=1) * top_speed, 1.5 * lo)
    s = np.linspace(1.0, 0.0, K) ** 2
    return lo[:, None] + (hi - lo)[:, None] * s[None, :]


def _solve_active(p0: ChainArrays, W: np.ndarray, guess: np.ndarray, contact: np.ndarray, ref: int):
    """Solve with the active contact set: a disc on the wall with F_n < 0 is released
    (the most negative first), a free disc outside the clearance is put on the wall,
    and the point is solved again (at most N + 1 rounds)."""
    n = p0.n
    U, ok = solve_steady(p0, W, guess, contact, ref)
    contact = contact.copy()
    for _ in range(n + 1):
        x = U[:, :n]
        y = np.insert(U[:, n:2 * n - 1], ref, 0.0, axis=1)
        rho = np.hypot(x, y)
        fn = p0.ks[:, None] * (rho - p0.delta)
        pull = ok[:, None] & contact & (fn < 0)
        out = ok[:, None] & ~contact & (rho > p0.delta)
        change = pull.any(axis=1) | out.any(axis=1)
        if not change.any():
            break
        b = np.flatnonzero(change)
        worst = np.argmin(np.where(pull[b], fn[b], np.inf), axis=1)
        has_pull = pull[b].any(axis=1)
        contact[b[has_pull], worst[has_pull]] = False
        contact[b[~has_pull]] |= out[b[~has_pull]]
        empty = ~contact[b].any(axis=1)
        U2, ok2 = solve_steady(p0.take(b), W[b], U[b], contact[b], ref)
        U[b], ok[b] = U2, ok2 & ~empty
    return U, ok, contact


def rolling_branch(p: ChainArrays, fam: Family, rates: np.ndarray, eig: bool = True) -> RollingBranch:
    """Continue the rolling branch of ``fam`` over the whirl rates |ω| ``rates`` (B, K),
    from the first (fastest; guess: ideal rolling) to the last, each solution (with a
    secant predictor) the guess of the next.  Until a chain's branch is found every point
    starts from ideal rolling; where a found branch is lost the point is retried once from
    ideal rolling, and the chain stops after 3 failed points in a row."""
    B, n = p.B, p.n
    K = rates.shape[1]
    p0 = p.without_unbalance().without_lateral_force()
    W = -np.asarray(rates, dtype=float)
    U = np.zeros((B, K, 2 * n))
    C = np.zeros((B, K, n), dtype=bool)
    solved = np.zeros((B, K), dtype=bool)
    base = np.broadcast_to(fam.contact, (B, n)).copy()
    prev = ideal_guess(p0, fam.sign, base, rates[:, 0])
    prev2 = None
    have = np.zeros(B, dtype=bool)
    contact = base.copy()
    fails = np.zeros(B, dtype=int)
    ever = np.zeros(B, dtype=bool)
    for k in range(K):
        idx = np.flatnonzero(~ever | (fails < 3))
        if idx.size == 0:
            break
        g = np.where(have[idx, None], prev[idx], ideal_guess(p0.take(idx), fam.sign, base[idx], rates[idx, k]))
        if prev2 is not None:                     # secant predictor in the whirl rate
            two = have[idx] & np.isfinite(prev2[idx]).all(axis=1)
            dw = (W[idx, k] - W[idx, k - 1]) / np.where(W[idx, k - 1] != W[idx, k - 2], W[idx, k - 1] - W[idx, k - 2], 1.0)
            g = np.where(two[:, None], prev[idx] + dw[:, None] * (prev[idx] - prev2[idx]), g)
        Uk, ok, ck = _solve_active(p0.take(idx), W[idx, k], g, contact[idx], fam.ref)
        retry = np.flatnonzero(~ok & have[idx])    # a lost branch: try ideal rolling once
        if retry.size:
            gi = ideal_guess(p0.take(idx[retry]), fam.sign, base[idx[retry]], rates[idx[retry], k])
            U2, ok2, c2 = _solve_active(p0.take(idx[retry]), W[idx[retry], k], gi, base[idx[retry]], fam.ref)
            Uk[retry], ok[retry], ck[retry] = U2, ok2, c2
        U[idx, k], C[idx, k], solved[idx, k] = Uk, ck, ok
        prev2 = np.where(have[:, None], prev, np.nan)
        good = idx[ok]
        prev[good] = Uk[ok]
        contact[good] = ck[ok]
        have[:] = False
        have[good] = True
        ever[good] = True
        fails[good] = 0
        fails[idx[~ok]] += 1
    return _evaluate(p, fam, W, U, C, solved, eig)


def _evaluate(p: ChainArrays, fam: Family, W: np.ndarray, U: np.ndarray, C: np.ndarray, solved: np.ndarray,
              eig: bool) -> RollingBranch:
    """Forces, slip, twist, stability and lift-off margin at every solved point."""
    B, K = W.shape
    n = p.n
    flat = np.repeat(np.arange(B), K)
    Uf = U.reshape(B * K, 2 * n)
    Wf = W.reshape(-1)
    Cf = C.reshape(B * K, n)
    sol = solved.reshape(-1)
    nan = np.full((B * K, n), np.nan)
    out = {k: nan.copy() for k in ("radius", "phase", "fn", "ft", "slip", "ratio", "twist", "mod", "vmod")}
    maxre = np.full(B * K, np.nan)
    satf = np.zeros(B * K, dtype=bool)
    speed = np.where(sol, Uf[:, -1], np.nan)
    idx = np.flatnonzero(sol)
    if idx.size:
        pa = p.take(flat[idx])
        p0 = pa.without_unbalance().without_lateral_force()
        q = state_of(p0, Uf[idx], fam.ref)
        contact = Cf[idx]
        om_w, om_d = Wf[idx], Uf[idx, -1]
        _, parts = rotating_rhs(p0, q, om_w, om_d, 0.0, contact, parts=True)
        ft = parts["ft"]
        tw = np.einsum("bij,bj->bi", np.linalg.pinv(p0.Kt), p0.R * ft)
        q[:, 2 * n:3 * n] = tw
        out["radius"][idx] = parts["rho"]
        out["phase"][idx] = np.arctan2(q[:, n:2 * n], q[:, :n])
        out["fn"][idx] = np.where(contact, p0.ks[:, None] * (parts["rho"] - p0.delta), 0.0)
        out["ft"][idx] = ft
        out["slip"][idx] = parts["vrel"]
        with np.errstate(invalid="ignore", divide="ignore"):
            out["ratio"][idx] = np.where(contact, np.abs(ft) / (p0.mud[:, None] * parts["fn"]), 0.0)
        out["twist"][idx] = tw
        if eig:
            mr, mod, vmod, sat = stability_and_modulation(pa, p0, q, om_w, om_d, contact)
            maxre[idx] = mr
            out["mod"][idx] = mod
            out["vmod"][idx] = vmod
            satf[idx] = sat
    shape = (B, K)
    r = lambda a: a.reshape(shape + (n,))
    return RollingBranch(family=fam, whirl=np.where(solved, W, np.nan), speed=speed.reshape(shape),
                         radius=r(out["radius"]), phase=r(out["phase"]), normal_force=r(out["fn"]),
                         friction_force=r(out["ft"]), slip=r(out["slip"]), friction_ratio=r(out["ratio"]),
                         twist=r(out["twist"]), max_real_eig=maxre.reshape(shape), fn_modulation=r(out["mod"]),
                         slip_modulation=r(out["vmod"]), contact=C & solved[..., None], solved=solved, V0=p.V0.copy(),
                         saturated=satf.reshape(shape))
