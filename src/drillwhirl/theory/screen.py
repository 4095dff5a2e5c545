"""Predicted regimes over a (speed × parameter) grid, without time integration.

Regime codes are those of :data:`drillwhirl.regime.classify.REGIMES`.  Per cell (drive
speed Ω, chain of one parameter value) and disc, with the criteria of
:class:`ScreenCriteria`:

**Rolling whirl available** (``rolling``): the in-phase rolling backward-whirl branch
(:mod:`drillwhirl.theory.rolling`; every disc on the same side, the family of the
backward-whirl start and — for the paper's chain — the only stable one) has an
admissible state at Ω: wall pressed, friction sufficient with the tanh slip, stable,
no lift-off under the unbalance.  It is called rolling (3) when its slip ratio
V/(ΩR) ≤ ``rolling_slip_ratio`` and its kinematic ratio κ = |ω|δ/(RΩ) is within
``rolling_whirl_tolerance`` of 1 — the classifier's own rule — else slipping (4).

**Start from rest** (``initial='quiescent'``, the map's start at rest at
``initial_offset_fraction`` × δ from the axis):

1. the wall-free transient from rest reaches (1 + ``capture_overshoot``) δ within the
   dwell at some disc (*capture reach*, :func:`~drillwhirl.theory.linear.transient_reaches`),
   and no stable full annular rub continues from the contact onset at Ω
   (:func:`~drillwhirl.theory.synchronous.rub_stability_scan`), and the rolling whirl
   is available → backward whirl (3/4) on the rolling discs;
2. otherwise, on the discs whose *steady* wall-free orbit reaches δ (the forcing keeps
   the disc at the wall) or whose start hits the capture level → impacts (1) (a stable
   forward rub or a failed capture: the nearly elastic wall keeps a start from rest
   bouncing);
3. otherwise → no contact (0): a transient that only grazes the wall does not stay.

**Started rolling** (``initial='backward-whirl'``): backward whirl (3/4) wherever the
rolling whirl is available; elsewhere the disc leaves the wall and the start-from-rest
rules 2-3 apply.

``capture_overshoot`` is the one calibrated number: the simulated two-disc maps capture a
start from rest into dry whip when the wall-free transient overshoots the clearance by
≳ 13 % (above the resonance, where a forward rub state exists and is unstable) and not
when it only grazes it (docs/theory.md, calibrated on the speed × unbalance map from rest
and checked on the speed × friction map).  Not predicted: torsional stick-slip (5).
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from typing import Sequence

import numpy as np
import scipy.linalg
import xarray as xr

from ..errors import InputError
from ..model.chain import DiscChain
from ..regime.classify import BACKWARD_ROLLING, BACKWARD_SLIPPING, IMPACTS, NAMES, NO_CONTACT, RegimeThresholds
from ._access import lateral_frequencies_hz
from .linear import steady_response, transient_reaches
from .params import ChainArrays, check_static, stack, static_offset
from .predict import METHOD
from .rolling import Family, rolling_branch, whirl_grid
from .synchronous import rub_stability_scan

TWO_PI = 2.0 * np.pi
INITIALS = ("quiescent", "backward-whirl")


@dataclass(frozen=True)
class ScreenCriteria:
    """Named criteria of the predicted regime (see the module docstring).

    Attributes
    ----------
    capture_overshoot : float
        Overshoot of the wall-free start from rest beyond the clearance that captures
        it into backward whirl [-].  Default 0.13 (calibrated, docs/theory.md).
    rolling_slip_ratio, rolling_whirl_tolerance : float
        Rolling (3) vs slipping (4), the classifier's defaults (0.1, 0.1).
    dwell_s : float
        Time a cell runs [s] (the start from rest must reach the wall within it).
    initial_offset_fraction : float
        Radial offset of the start from rest, fraction of the clearance (map default 0.01).
    whirl_points : int
        Points of the rolling branch per chain (whirl rates, clustered at the floor).
    stability_tol : float
        Largest real part of an eigenvalue still called stable [1/s] (default 0).
    """

    capture_overshoot: float = 0.13
    rolling_slip_ratio: float = RegimeThresholds.rolling_slip_ratio            # the classifier's own
    rolling_whirl_tolerance: float = RegimeThresholds.rolling_whirl_tolerance  # defaults
    dwell_s: float = 1000.0
    initial_offset_fraction: float = 0.01
    whirl_points: int = 128
    stability_tol: float = 0.0

    def __post_init__(self):
        for name in ("capture_overshoot", "rolling_slip_ratio", "rolling_whirl_tolerance", "dwell_s",
                     "initial_offset_fraction", "stability_tol"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) and v >= 0):
                raise InputError(f"criteria.{name}", v, "a finite number >= 0")
        if not self.dwell_s > 0:
            raise InputError("criteria.dwell_s", self.dwell_s, "a duration > 0 s")
        if not (isinstance(self.whirl_points, int) and self.whirl_points >= 8):
            raise InputError("criteria.whirl_points", self.whirl_points, "an integer >= 8")


def in_phase_family(n: int) -> Family:
    """Every disc on the wall, all on the same side (the backward-whirl start)."""
    return Family(mode=1, sign=np.ones(n), contact=np.ones(n, dtype=bool), ref=0)


def rolling_at_speeds(p: ChainArrays, speeds: np.ndarray, criteria: ScreenCriteria) -> dict[str, np.ndarray]:
    """The in-phase rolling whirl of every chain at the drive speeds ``speeds`` [rad/s].

    A speed is covered when it lies between the speeds of two neighbouring admissible
    branch points; the state there is interpolated linearly in Ω on the fastest-whirling
    (least slipping) covering segment.  Returns ``available`` (S, B) bool,
    ``slip_ratio`` and ``kappa`` (S, B, N), ``whirl`` (S, B) [rad/s] and ``drop`` (B,)
    [rad/s]: the lowest admissible speed of the stretch connected to the fastest point."""
    sp = np.asarray(speeds, dtype=float)
    fam = in_phase_family(p.n)
    f1 = np.array([_first_mode_hz(p, b) for b in range(p.B)])
    rates = whirl_grid(p, fam, np.full(p.B, sp.max()), f1[:, None], K=criteria.whirl_points)
    br = rolling_branch(p, fam, rates)
    ad = br.admissible(criteria.stability_tol)                           # (B, K)
    Om = br.speed                                                        # (B, K)
    seg = ad[:, :-1] & ad[:, 1:]
    lo = np.fmin(Om[:, :-1], Om[:, 1:])
    hi = np.fmax(Om[:, :-1], Om[:, 1:])
    cover = seg[None] & (sp[:, None, None] >= lo[None]) & (sp[:, None, None] <= hi[None])   # (S, B, K-1)
    avail = cover.any(axis=2)
    k = cover.argmax(axis=2)                                             # first = fastest whirl
    bi = np.arange(p.B)[None, :]
    o0, o1 = Om[bi, k], Om[bi, k + 1]
    w = np.where(o1 != o0, (sp[:, None] - o0) / np.where(o1 != o0, o1 - o0, 1.0), 0.0)
    def interp(a):
        a0, a1 = a[bi, k], a[bi, k + 1]
        if a.ndim == 3:
            return a0 + w[..., None] * (a1 - a0)
        return a0 + w * (a1 - a0)
    with np.errstate(invalid="ignore", divide="ignore"):
        slip_ratio = interp(br.slip) / (sp[:, None, None] * p.R[None])
        kappa = np.abs(interp(br.whirl))[..., None] * p.delta[None] / (p.R[None] * sp[:, None, None])
    drop = np.full(p.B, np.nan)
    for b in range(p.B):
        if ad[b, 0]:
            end = int(np.argmin(ad[b])) if not ad[b].all() else ad.shape[1]
            drop[b] = np.nanmin(Om[b, :end])
    return {"available": avail, "slip_ratio": np.where(avail[..., None], slip_ratio, np.nan),
            "kappa": np.where(avail[..., None], kappa, np.nan), "whirl": np.where(avail, interp(br.whirl), np.nan),
            "drop": drop, "branch": br}


def _first_mode_hz(p: ChainArrays, b: int) -> float:
    w2 = scipy.linalg.eigh(p.K[b], np.diag(p.Mt[b]), eigvals_only=True)
    return float(np.sqrt(max(w2[0], 0.0)) / TWO_PI)


def predicted_regime(chains: Sequence[DiscChain] | DiscChain, speeds_hz, initial: str = "quiescent",
                     lateral_force_n=None, criteria: ScreenCriteria | None = None) -> dict[str, np.ndarray]:
    """Predicted regime codes over (speed, chain, disc).

    Parameters
    ----------
    chains : DiscChain or sequence of DiscChain
        One chain per parameter value (equal numbers of discs).
    speeds_hz : array_like (S,)
        Drive speeds [Hz] (> 0).
    initial : {'quiescent', 'backward-whirl'}
        Start of every cell (see the module docstring).
    lateral_force_n : array_like (N,) or (N, 2), optional
        Constant lateral force per disc [N] (default zero).
    criteria : ScreenCriteria, optional

    Returns
    -------
    dict with ``regime`` (S, P, N) int8 and the diagnostics ``forward_max_radius_m``
    (S, P, N), ``start_reaches_capture`` (S, P, N) bool, ``start_peak_m`` (S, P, N),
    ``rolling_available`` (S, P) bool, ``rolling_slip_ratio``/``rolling_kappa`` (S, P, N),
    ``rolling_whirl_hz`` (S, P), ``forward_rub_stable`` (S, P) bool, ``drop_hz`` (P,).
    """
    cr = criteria or ScreenCriteria()
    if initial not in INITIALS:
        raise InputError("initial", initial, f"one of {', '.join(INITIALS)}")
    sp_hz = np.asarray(speeds_hz, dtype=float).reshape(-1)
    if sp_hz.size == 0 or not np.all(np.isfinite(sp_hz)) or np.any(sp_hz <= 0):
        raise InputError("speeds_hz", sp_hz.tolist(), "drive speeds > 0 Hz")
    p = stack(chains, lateral_force_n)
    check_static(p)
    S, P, n = sp_hz.size, p.B, p.n
    om = TWO_PI * sp_hz
    order = np.argsort(om)
    # --- wall-free forward response: steady and from rest -----------------------------
    cells = p.take(np.tile(np.arange(P), S))                   # speed-major
    om_c = np.repeat(om, P)
    Z, _ = steady_response(cells, om_c)
    steady = (np.abs(static_offset(cells)) + np.abs(Z)).reshape(S, P, n)
    offset = cr.initial_offset_fraction * cells.delta
    reach, peak = transient_reaches(cells, om_c, (1.0 + cr.capture_overshoot) * cells.delta, cr.dwell_s, offset)
    reach, peak = reach.reshape(S, P, n), peak.reshape(S, P, n)
    wall = p.wall[None, :, None]
    keeps = wall & (steady >= p.delta[None])
    # --- rolling whirl and forward rub -----------------------------------------------
    roll = {"available": np.zeros((S, P), bool), "slip_ratio": np.full((S, P, n), np.nan),
            "kappa": np.full((S, P, n), np.nan), "whirl": np.full((S, P), np.nan), "drop": np.full(P, np.nan)}
    rub = np.zeros((S, P), dtype=bool)
    if p.wall.any():
        r = rolling_at_speeds(p, om[order], cr)
        inv = np.argsort(order)
        roll = {k: (v[inv] if k not in ("drop", "branch") else v) for k, v in r.items()}
        roll["available"] &= p.wall[None, :]
        if initial == "quiescent":
            rub = rub_stability_scan(p, om[order])[inv]
    rolling_code = np.where((roll["slip_ratio"] <= cr.rolling_slip_ratio)
                            & (np.abs(roll["kappa"] - 1.0) <= cr.rolling_whirl_tolerance),
                            BACKWARD_ROLLING, BACKWARD_SLIPPING).astype(np.int8)
    hit = reach & wall                                         # the start from rest hits hard
    code = np.where(keeps | hit, IMPACTS, NO_CONTACT).astype(np.int8)
    if initial == "quiescent":
        capture = hit.any(axis=2) & ~rub & roll["available"]
    else:
        capture = roll["available"]
    code = np.where(capture[..., None], rolling_code, code).astype(np.int8)
    return {"regime": code, "forward_max_radius_m": steady, "start_reaches_capture": reach, "start_peak_m": peak,
            "rolling_available": roll["available"], "rolling_slip_ratio": roll["slip_ratio"],
            "rolling_kappa": roll["kappa"], "rolling_whirl_hz": roll["whirl"] / TWO_PI,
            "forward_rub_stable": rub, "drop_hz": roll["drop"] / TWO_PI}


def regime_flag_attrs(long_name: str) -> dict:
    """CF flag attributes of a regime variable (the codes of drillwhirl.regime)."""
    codes = sorted(NAMES)
    return {"long_name": long_name, "units": "1", "flag_values": np.array(codes, dtype=np.int8),
            "flag_meanings": " ".join(NAMES[c] for c in codes)}


_SEVERITY = (BACKWARD_ROLLING, BACKWARD_SLIPPING, 5, IMPACTS, 2, NO_CONTACT, -1)


def worst(codes: np.ndarray, axis: int = -1) -> np.ndarray:
    """Most harmful code along ``axis`` (the order of drillwhirl.regime.SEVERITY_ORDER)."""
    rank = {c: r for r, c in enumerate(_SEVERITY)}
    lut = np.array([rank[c] for c in range(-1, 6)])
    r = lut[np.asarray(codes, dtype=np.int64) + 1].min(axis=axis)
    return np.array(_SEVERITY, dtype=np.int8)[r]


def predict_map(chains: Sequence[DiscChain], speeds_hz, initial: str = "quiescent", parameter: str = "parameter",
                values=None, units: str = "1", long_name: str | None = None, lateral_force_n=None,
                criteria: ScreenCriteria | None = None) -> xr.Dataset:
    """The predicted map over (speed, ``parameter``) as an xarray Dataset.

    Parameters as :func:`predicted_regime`, plus the name, values, units and long name of
    the parameter axis (one value per chain).  Variables: ``predicted_regime`` (speed,
    parameter, disc), ``predicted_worst_regime`` (speed, parameter) and the diagnostics,
    each with ``units`` and ``long_name``; the criteria and assumptions in the attrs.
    """
    chains = [chains] if isinstance(chains, DiscChain) else list(chains)
    vals = np.arange(len(chains), dtype=float) if values is None else np.asarray(values, dtype=float)
    if vals.shape != (len(chains),):
        raise InputError("values", np.asarray(values).tolist(), f"{len(chains)} values, one per chain")
    cr = criteria or ScreenCriteria()
    r = predicted_regime(chains, speeds_hz, initial, lateral_force_n, cr)
    d3, d2 = ("speed", parameter, "disc"), ("speed", parameter)
    delta = np.array([np.asarray(c.clearance, float) for c in chains])
    data = {
        "predicted_regime": (d3, r["regime"], regime_flag_attrs("predicted whirl regime of the disc")),
        "predicted_worst_regime": (d2, worst(r["regime"]), regime_flag_attrs("most harmful predicted regime over the discs")),
        "forward_max_radius_over_clearance": (d3, r["forward_max_radius_m"] / delta[None], {
            "units": "1", "long_name": "largest radius of the steady wall-free unbalance orbit / clearance"}),
        "start_peak_over_clearance": (d3, r["start_peak_m"] / delta[None], {
            "units": "1", "long_name": "largest radius of the wall-free start from rest / clearance "
                                       "(sampled until decided against the capture level)"}),
        "start_reaches_capture": (d3, r["start_reaches_capture"].astype(np.int8), {
            "units": "1", "long_name": "wall-free start from rest reaches (1 + capture_overshoot) x clearance"}),
        "rolling_available": (d2, r["rolling_available"].astype(np.int8), {
            "units": "1", "long_name": "an admissible in-phase rolling backward whirl exists at this speed"}),
        "rolling_slip_ratio": (d3, r["rolling_slip_ratio"], {
            "units": "1", "long_name": "slip of the rolling state / surface speed, V / (Omega R)"}),
        "rolling_whirl_hz": (d2, r["rolling_whirl_hz"], {"units": "Hz", "long_name": "whirl of the rolling state"}),
        "forward_rub_stable": (d2, r["forward_rub_stable"].astype(np.int8), {
            "units": "1", "long_name": "a stable full annular rub continues from the contact onset at this speed"}),
        "predicted_drop_hz": ((parameter,), r["drop_hz"], {
            "units": "Hz", "long_name": "lowest speed of the in-phase rolling whirl connected to high speeds"}),
        "kinematic_floor_hz": ((parameter,), np.array([lateral_frequencies_hz(c)[0] * float(np.mean(
            np.asarray(c.clearance) / np.asarray(c.radius))) for c in chains]), {
            "units": "Hz", "long_name": "first lateral natural frequency x delta / R"}),
    }
    coords = {"speed": ("speed", np.asarray(speeds_hz, float), {"units": "Hz", "long_name": "rotary (drive) speed"}),
              parameter: (parameter, vals, {"units": units, "long_name": long_name or parameter}),
              "disc": ("disc", np.arange(chains[0].n), {"units": "1", "long_name": "disc index (0 = top)"})}
    attrs = {"drillwhirl_kind": "predicted_map", "initial": initial, "parameter": parameter,
             "method": METHOD["name"], "assumptions": "; ".join(METHOD["assumptions"]),
             "criteria_json": json.dumps(asdict(cr), sort_keys=True)}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def agreement(simulated: np.ndarray, predicted: np.ndarray, merge_backward: bool = True) -> dict:
    """Compare two regime grids (speed, parameter) cell by cell.

    A disagreeing cell c is **on a boundary** when a one-step shift of either map
    reconciles it: a neighbour one grid step away (±1 in speed or parameter) has the
    predicted code equal to the simulated code of c, or the simulated code equal to the
    predicted code of c (the two maps put the boundary between the same two regimes at
    most one step apart).  The stricter count ``off_predicted_boundary`` uses the first
    condition only.  With ``merge_backward`` rolling (3) and slipping (4) count as one
    regime (backward whirl, the map's ``safe`` distinction).  Returns cells, agree,
    agree_fraction, off_boundary, off_predicted_boundary and the disagreements
    (i, j, simulated, predicted, on_boundary, on_predicted_boundary)."""
    s = np.asarray(simulated, dtype=np.int64).copy()
    q = np.asarray(predicted, dtype=np.int64).copy()
    if s.shape != q.shape or s.ndim != 2:
        raise InputError("grids", f"{s.shape} / {q.shape}", "two (speed, parameter) grids of the same shape")
    if merge_backward:
        s[s == BACKWARD_SLIPPING] = BACKWARD_ROLLING
        q[q == BACKWARD_SLIPPING] = BACKWARD_ROLLING
    rows = []
    I, J = s.shape
    for i, j in zip(*np.nonzero(s != q)):
        nb = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)) if 0 <= i + di < I and 0 <= j + dj < J]
        strict = any(q[a, b] == s[i, j] for a, b in nb)
        either = strict or any(s[a, b] == q[i, j] for a, b in nb)
        rows.append({"i": int(i), "j": int(j), "simulated": int(s[i, j]), "predicted": int(q[i, j]),
                     "on_boundary": either, "on_predicted_boundary": strict})
    agree = int(np.sum(s == q))
    return {"cells": int(s.size), "agree": agree, "agree_fraction": agree / s.size,
            "off_boundary": int(sum(not r["on_boundary"] for r in rows)),
            "off_predicted_boundary": int(sum(not r["on_predicted_boundary"] for r in rows)), "disagreements": rows}
