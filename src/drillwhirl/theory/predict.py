"""Regime boundaries of a disc chain from theory: :func:`predict`.

For any :class:`~drillwhirl.model.chain.DiscChain` (two-disc presets, string cases
reduced at a hook load, BHA chains) and a range of drive speeds:

* ``forward_contact_onset_hz`` (per disc): lowest speed at which the steady wall-free
  unbalance orbit reaches the clearance (:mod:`drillwhirl.theory.linear`);
* ``backward_whirl_hz``: speed intervals [lo, hi] where an admissible rolling backward
  whirl exists, over every family of rolling states (:mod:`drillwhirl.theory.rolling`);
* ``drop_hz``: lower end of the backward-whirl interval a run-up jumps into — where a
  run-down leaves backward whirl;
* ``jump_hz``: where a quasi-static run-up enters backward whirl: the first speed from
  the onset up at which the rolling whirl is admissible and no stable full annular rub
  holds the disc in forward whirl (:mod:`drillwhirl.theory.synchronous`);
* ``kinematic_floor_hz`` (per lateral mode): f_n × δ/R, δ/R averaged over the discs
  with the modal mass M̃_i φ_{n,i}² as weight (exact for equal discs);
* ``method``: the approximation and its assumptions.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..model.chain import DiscChain
from ..model.modes import lateral_modes
from ._access import lateral_frequencies_hz
from .linear import contact_intervals_hz
from .params import check_static, stack
from .rolling import RollingBranch, families, rolling_branch, whirl_grid
from .synchronous import rub_stability_scan

TWO_PI = 2.0 * np.pi

METHOD = {
    "name": "steady states in rotating frames: closed-form wall-free response; rolling backward whirl and "
            "full annular rub as equilibria of the whirl frame, continued in speed, stability by Jacobian "
            "eigenvalues; unbalance and lateral force on the rolling state to first order",
    "assumptions": [
        "steady states only: a run-up or run-down is quasi-static (each speed settles before the next)",
        "forward synchronous whirl without wall is the exact steady solution z = z_s + Z exp(i Omega t) with "
        "a constant twist; torsion is otherwise decoupled and the spin equals the drive speed",
        "rolling backward whirl: every contact disc on a circle at one whirl rate, penetration rho = delta + "
        "F_n/k_s, tanh friction with the slip it needs, constant twist K_t theta = R F_t, computed without "
        "unbalance and lateral force (both break the steadiness of the whirl frame)",
        "the unbalance (rate Omega - omega in the whirl frame) and a constant lateral force (rate -omega) "
        "modulate the normal force to first order; rolling requires F_n > |dF_n| at every contact disc",
        "families of rolling states follow the sign patterns of the lateral mode shapes; a disc at a modal "
        "node (|phi| < 5 % of the largest) is left off the wall",
        "stability: eigenvalues of the 6N x 6N Jacobian with the contact mode frozen (no impacts, no "
        "release); the rotational-symmetry zero eigenvalue is excluded",
        "jump on a run-up at the forward contact onset unless a stable full annular rub continues from it; "
        "the full annular rub is computed without lateral force",
        "not predicted: impacts and chaotic bouncing as attractors, torsional stick-slip",
    ],
}


def _range(chain: DiscChain, speeds_hz) -> tuple[float, float]:
    f = lateral_frequencies_hz(chain)
    if speeds_hz is None:
        fpos = f[f > 0]
        top = float(fpos.max()) if fpos.size else 1.0
        return 1e-3 * top, 2.0 * top
    try:
        sp = np.asarray(speeds_hz, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError("speeds_hz", speeds_hz, "drive speeds in Hz (a range (lo, hi) or an array)") from None
    if sp.size < 2 or not np.all(np.isfinite(sp)) or np.any(sp <= 0) or sp.max() <= sp.min():
        raise InputError("speeds_hz", sp.tolist(), "at least two distinct finite speeds > 0 Hz (lo, hi)")
    return float(sp.min()), float(sp.max())


def kinematic_floor_hz(chain: DiscChain) -> list[float]:
    """f_n × (δ/R) per lateral mode [Hz], δ/R weighted by the modal mass M̃_i φ_{n,i}²."""
    modes = lateral_modes(chain)
    f = lateral_frequencies_hz(chain)
    v = np.asarray(modes.mass_normalised, dtype=float)
    ratio = np.asarray(chain.clearance, float) / np.asarray(chain.radius, float)
    w = chain.lateral_mass[:, None] * v ** 2
    return [float(f[k] * (w[:, k] @ ratio) / w[:, k].sum()) for k in range(chain.n)]


def _intervals(br: RollingBranch, f_lo: float, f_hi: float, tol: float = 0.0) -> list[list[float]]:
    """Admissible speed intervals [Hz] of a branch (one chain), clipped to [f_lo, f_hi]."""
    ad = br.admissible(tol)[0]
    Om = br.speed[0] / TWO_PI
    runs, k = [], 0
    K = ad.size
    while k < K:
        if not ad[k]:
            k += 1
            continue
        j = k
        while j + 1 < K and ad[j + 1]:
            j += 1
        if j > k:
            seg = Om[k:j + 1]
            lo, hi = float(np.min(seg)), float(np.max(seg))
            m = int(np.argmin(seg)) + k
            if k < m < j:                       # an interior fold: refine by a parabola in ω
                w = br.whirl[0, m - 1:m + 2]
                c = np.polyfit(w - w[1], Om[m - 1:m + 2], 2)
                if c[0] > 0:
                    lo = min(lo, float(c[2] - c[1] ** 2 / (4 * c[0])))
            runs.append([max(lo, f_lo), min(hi, f_hi)])
        k = j + 1
    runs = [r for r in runs if r[1] > r[0]]
    return _union(runs)


def _union(iv: list[list[float]]) -> list[list[float]]:
    out: list[list[float]] = []
    for lo, hi in sorted(iv):
        if out and lo <= out[-1][1]:
            out[-1][1] = max(out[-1][1], hi)
        else:
            out.append([lo, hi])
    return out


def predict(chain: DiscChain, speeds_hz=None, lateral_force_n=None, whirl_points: int = 200) -> dict:
    """Regime boundaries of ``chain`` between the lowest and highest of ``speeds_hz``.

    Parameters
    ----------
    chain : DiscChain
    speeds_hz : array_like, optional
        Drive speeds [Hz]; their range is examined.  Default 0.001 × to 2 × the highest
        lateral natural frequency.
    lateral_force_n : array_like (N,) or (N, 2), optional
        Constant lateral force per disc [N] (default zero).
    whirl_points : int
        Points of each rolling branch.

    Returns
    -------
    dict with ``forward_contact_onset_hz`` (list per disc, None where none),
    ``forward_contact_hz`` (per disc, intervals), ``backward_whirl_hz`` (intervals),
    ``drop_hz`` and ``jump_hz`` (float or None), ``kinematic_floor_hz`` (per mode),
    ``families`` (per family of rolling states: mode, sign, intervals, lowest speed),
    ``speed_range_hz`` and ``method``.
    """
    if not isinstance(chain, DiscChain):
        raise InputError("chain", type(chain).__name__, "a drillwhirl.model.chain.DiscChain")
    f_lo, f_hi = _range(chain, speeds_hz)
    p = stack(chain, lateral_force_n)
    check_static(p)
    freqs = lateral_frequencies_hz(chain)
    iv_fwd = contact_intervals_hz(chain, f_lo, f_hi, lateral_force_n) if chain.contact.enabled else \
        [[] for _ in range(chain.n)]
    onset = [iv[0][0] if iv else None for iv in iv_fwd]
    fam_out, all_iv = [], []
    inphase_iv: list[list[float]] = []
    if chain.contact.enabled:
        for fam in families(chain):
            rates = whirl_grid(p, fam, np.array([TWO_PI * f_hi]), freqs[None], K=whirl_points)
            br = rolling_branch(p, fam, rates)
            iv = _intervals(br, f_lo, f_hi)
            all_iv += iv
            if np.all(fam.sign > 0):
                inphase_iv = iv
            fam_out.append({"mode": fam.mode, "sign": fam.sign.astype(int).tolist(),
                            "contact": fam.contact.astype(int).tolist(), "backward_whirl_hz": iv,
                            "lowest_hz": iv[0][0] if iv else None})
    bw = _union(all_iv)
    jump = None
    ons = [o for o in onset if o is not None]
    if ons and bw:
        # from just above the onset (where the orbit touches for sure) up: the first speed
        # where the rolling whirl is admissible and no stable rub holds the disc forward
        grid = min(ons) * (1 + 1e-7) + (f_hi - min(ons) * (1 + 1e-7)) * np.linspace(0.0, 1.0, 600)
        held = rub_stability_scan(p.take([0]), TWO_PI * grid)[:, 0]
        for k, f in enumerate(grid):
            if not held[k] and any(lo <= f <= hi for lo, hi in bw):
                jump = float(min(ons)) if k == 0 else float(0.5 * (grid[k - 1] + f))
                break
    drop = None
    if jump is not None:
        for lo, hi in (inphase_iv or bw):
            if lo <= jump <= hi:
                drop = lo
        if drop is None:
            drop = next((lo for lo, hi in bw if lo <= jump <= hi), None)
    return {"forward_contact_onset_hz": onset, "forward_contact_hz": iv_fwd, "backward_whirl_hz": bw,
            "drop_hz": drop, "jump_hz": jump, "kinematic_floor_hz": kinematic_floor_hz(chain), "families": fam_out,
            "speed_range_hz": [f_lo, f_hi], "method": dict(METHOD)}
