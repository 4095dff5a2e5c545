"""§2.2 (Table 2, Fig. 3–6): the two-disc claims, each decided by written criteria.

Inputs are sweep Datasets (:mod:`drillwhirl.sweep.dataset`) only; the chain of a run is
read from its ``parameters_json``.  The criteria:

* natural frequencies — within half a unit of the last digit the paper prints;
* the jump (first up step with every disc in backward whirl on the wall) — inside the
  :class:`~drillwhirl.report.predict.JumpWindow` of the linear unbalance response and the
  speed step;
* "at nearly the same instant" — first-contact times of the discs (saved series) within
  :func:`~drillwhirl.report.predict.simultaneity_s`;
* forward synchronous whirl before contact — the full-spectrum peak within one
  resolution cell of the spin;
* backward whirl after the jump — the peak within one resolution cell of −(R/δ)·spin plus
  the shift of the measured penetration (rolling on ρ̄ = δ(1+p) whirls at −R/ρ̄·spin); slip
  is not allowed for;
* hysteresis — the run-down keeps whirling backward at least one speed step below the jump;
* no contact — the largest ρ/δ of the run below 1 and no sample in contact.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..model.modes import lateral_modes
from ..reduce.onset import contact_onsets
from ..theory.wall import wall_ratio, wall_speed_hz
from .criteria import Allowed, Claim, Criterion, fmt
from .paper import MODE1_PROGRAMME, TABLE2_LATERAL_HZ, printed_half_unit
from .predict import (backward_all, contact_free, grid_step, jump_window, saved_interval_s, simultaneity_s,
                      sweep_chain, window)

__all__ = ["mode_claims", "no_contact_claim", "sweep_summary", "table2_claims"]


def sweep_summary(ds: xr.Dataset) -> dict:
    """The measured quantities of a two-disc run-up/run-down that the claims use."""
    up = ds["direction"].values == "up"
    down = ds["direction"].values == "down"
    sp = ds["speed_hz"].values
    step = float(ds.attrs.get("sweep_step_hz", grid_step(sp)))
    chain = sweep_chain(ds)
    win = jump_window(chain, sp[up] if up.any() else sp, step)
    free = contact_free(ds)
    bw = backward_all(ds)
    jump = np.flatnonzero(up & bw)
    onset = float(sp[jump[0]]) if jump.size else math.nan
    k_on = int(jump[0]) if jump.size else ds.sizes["step"]
    res = float(ds.attrs["spectrum_resolution_hz"])
    pre = np.flatnonzero(up & free & (np.arange(sp.size) < k_on))
    fwd = np.abs(ds["peak_hz"].values[pre] - sp[pre, None]) if pre.size else np.zeros((0, 1))
    post = np.flatnonzero(up & bw)
    R, d = ds["radius_m"].values, ds["clearance_m"].values
    ratio = ds["peak_hz"].values[post] / ds["spin_mean_hz"].values[post] if post.size else np.zeros((0, 1))
    spin = ds["spin_mean_hz"].values[post]
    pen = np.abs(ds["rho_mean_over_clearance"].values[post] - 1.0)
    allowance = res + (R / d) * np.abs(spin) * pen
    dev = np.abs(ds["peak_hz"].values[post] + (R / d) * spin) / allowance if post.size else np.zeros((0, 1))
    dn = np.flatnonzero(down & bw)
    on = contact_onsets(ds)
    t_on = on["contact_onset_time_s"].values
    f_on = on["contact_onset_speed_hz"].values
    touched = np.isfinite(t_on)
    return {
        "onset_speed_hz": onset,
        "onset_step_hz": step,
        "jump_window_hz": [win.earliest_hz, win.steady_hz, win.steady_end_hz, win.grid_hz, win.latest_hz],
        "contact_free_up_steps": int(pre.size),
        "forward_peak_deviation_hz": float(fwd.max()) if fwd.size else math.nan,
        "resolution_hz": res,
        "backward_steps": int(post.size),
        "backward_ratio_median": float(np.median(ratio)) if ratio.size else math.nan,
        "backward_ratio_min": float(ratio.min()) if ratio.size else math.nan,
        "backward_ratio_max": float(ratio.max()) if ratio.size else math.nan,
        "backward_deviation_over_allowance": float(dev.max()) if dev.size else math.nan,
        "lowest_down_backward_hz": float(sp[dn].min()) if dn.size else math.nan,
        "onset_time_s": t_on.tolist(),
        "onset_time_spread_s": float(np.ptp(t_on[touched])) if touched.any() else math.nan,
        "first_contact_speed_hz": float(np.nanmin(f_on)) if touched.any() else math.nan,
        "saved_interval_s": saved_interval_s(ds),
        "R_over_delta": float(np.max(R / d)),
        "any_contact": bool(not free.all() or np.nanmax(ds["rho_max_over_clearance"].values) >= 1.0),
        "max_contact_fraction": float(np.nanmax(ds["contact_fraction"].values)),
        "max_rho_over_clearance": float(np.nanmax(ds["rho_max_over_clearance"].values)),
        "max_penetration_over_clearance": float(max(0.0, np.nanmax(ds["rho_max_over_clearance"].values) - 1.0)),
    }


def table2_claims(ds: xr.Dataset) -> list[Claim]:
    """Table 2: the lateral natural frequencies of the chain of ``ds``, against the printed digits."""
    chain = sweep_chain(ds)
    f = lateral_modes(chain).frequency_hz
    m_alone = lateral_modes(chain.with_(eccentric_mass=np.zeros(chain.n))).frequency_hz
    out = []
    for k, printed in enumerate(TABLE2_LATERAL_HZ):
        paper = float(printed)
        half = printed_half_unit(printed)
        crit = Criterion(f"lateral natural frequency {k + 1}", float(f[k]), Allowed(paper - half, paper + half),
                         f"the paper prints {printed} Hz: ± half a unit of its last digit", "Hz")
        out.append(Claim(f"f{k + 1}", "§2.2, Table 2", f"lateral natural frequency {k + 1}: {printed} Hz",
                         f"{fmt(f[k], 5)} Hz ({(f[k] - paper) / paper:+.2%} against {printed} Hz); with M alone "
                         f"(m not moving laterally) {fmt(m_alone[k], 5)} Hz",
                         (crit,), {f"lateral_hz_{k + 1}": float(f[k]), f"lateral_hz_{k + 1}_mass_alone":
                                   float(m_alone[k])}))
    return out


def _jump_criteria(s: dict, mode: int) -> list[Criterion]:
    early, steady, end, grid, latest = s["jump_window_hz"]
    w = window(early, steady, end, [grid] if math.isfinite(grid) else [], s["onset_step_hz"])
    return [Criterion(f"speed of the jump (first run-up step with every disc whirling backward on the wall), "
                      f"mode {mode}", s["onset_speed_hz"], Allowed(early, latest), w.derivation(), "Hz")]


def mode_claims(s: dict | None, mode: int, label: str) -> list[Claim]:
    """The jump, forward and backward whirl and hysteresis of a mode-``mode`` run-up/down."""
    if s is None:
        return [Claim(f"m{mode}", "§2.2", f"mode-{mode} sweep", "not run", reason="the sweep was not run")]
    sec = "§2.2, Fig. 3–4" if mode == 1 else "§2.2, Fig. 5–6"
    on = s["onset_speed_hz"]
    out = []
    crit = _jump_criteria(s, mode)
    tol = simultaneity_s(s["first_contact_speed_hz"], s["saved_interval_s"])
    text = f"first wall contact at t = {', '.join(fmt(x, 7) for x in s['onset_time_s'])} s"
    if mode == 1:
        crit.append(Criterion("spread of the discs' first-contact times", s["onset_time_spread_s"],
                              Allowed.at_most(tol),
                              f"'the same instant': within half a forward-whirl period at the contact speed "
                              f"{fmt(s['first_contact_speed_hz'])} Hz plus one saved interval "
                              f"{fmt(s['saved_interval_s'])} s (onset times from the saved series)", "s"))
    out.append(Claim(f"m{mode}_onset", sec,
                     f"{label}: the jump to continuous contact happens as the speed nears natural frequency {mode}"
                     + (", on both discs at nearly the same instant" if mode == 1 else ""),
                     f"every disc whirls backward on the wall from {fmt(on)} Hz (step {fmt(s['onset_step_hz'])} Hz); "
                     + text, tuple(crit), {"onset_speed_hz": on, "onset_time_s": s["onset_time_s"]}))
    if mode == 1:
        out.append(Claim("m1_forward", "§2.2, Fig. 4a", "before the jump the response peaks at the rotor speed "
                         "(forward synchronous whirl)",
                         f"largest |peak − spin| over {s['contact_free_up_steps']} contact-free run-up steps: "
                         f"{fmt(s['forward_peak_deviation_hz'])} Hz",
                         (Criterion("largest |full-spectrum peak − drive speed| before the jump",
                                    s["forward_peak_deviation_hz"], Allowed.at_most(s["resolution_hz"]),
                                    "one resolution cell of the step's averaged spectrum", "Hz"),),
                         {"deviation_hz": s["forward_peak_deviation_hz"]}))
    rd = s["R_over_delta"]
    out.append(Claim(f"m{mode}_backward", "§2.2, Fig. 4a" if mode == 1 else "§2.2, Fig. 6",
                     f"after the jump the peak is at the backward whirl frequency (R/δ)·ω (rolling), here "
                     f"{fmt(rd)}× the spin, negative",
                     f"full-spectrum peak / spin = {fmt(s['backward_ratio_median'], 5)} (median over "
                     f"{s['backward_steps']} steps; {fmt(s['backward_ratio_min'], 5)} to "
                     f"{fmt(s['backward_ratio_max'], 5)})",
                     (Criterion("largest |peak + (R/δ)·spin| of the run-up steps after the jump, in units of its "
                                "allowance", s["backward_deviation_over_allowance"], Allowed.at_most(1.0),
                                "allowance per step: one resolution cell plus (R/δ)·spin·p, the shift of rolling on "
                                "the measured mean radius δ(1+p); slip is not allowed for"),),
                     {"ratio": s["backward_ratio_median"]}))
    low = s["lowest_down_backward_hz"]
    step = s["onset_step_hz"]
    out.append(Claim(f"m{mode}_hysteresis", "§2.2, Fig. 3–4b" if mode == 1 else "§2.2, Fig. 6",
                     "hysteresis: in the run-down the backward whirl persists below the run-up jump speed",
                     f"run-down whirls backward on the wall down to {fmt(low)} Hz; run-up jump at {fmt(on)} Hz",
                     (Criterion("lowest run-down speed with every disc whirling backward", low,
                                Allowed.at_most(on - step * (1 - 1e-6)),
                                f"at least one speed step ({fmt(step)} Hz) below the run-up jump", "Hz"),),
                     {"lowest_down_backward_hz": low}))
    return out


def no_contact_claim(ds: xr.Dataset | None, s: dict | None) -> list[Claim]:
    """Mode 2 excited over the mode-1 range: the discs never reach the wall."""
    if ds is None or s is None:
        return []
    chain = sweep_chain(ds)
    lo, hi = MODE1_PROGRAMME[0], MODE1_PROGRAMME[1]
    sp = ds["speed_hz"].values
    pred = float(np.max(wall_ratio(chain, sp)))
    first = wall_speed_hz(chain)
    return [Claim("m2_low", "§2.2", f"mode 2 excited over the mode-1 range {fmt(lo)}–{fmt(hi)} Hz: no contact",
                  f"largest ρ/δ {fmt(s['max_rho_over_clearance'])} (linear orbit at most {fmt(pred)} δ; it would "
                  f"reach the wall from {fmt(first)} Hz); largest contact fraction {fmt(s['max_contact_fraction'])}",
                  (Criterion("largest ρ/δ of the run (every step, every disc)", s["max_rho_over_clearance"],
                             Allowed.at_most(1.0, open_=True), "the wall is at ρ = δ"),
                   Criterion("largest contact fraction", s["max_contact_fraction"], Allowed.one_of(0.0),
                             "no analysed sample with the wall pushing")),
                  {"max_contact_fraction": s["max_contact_fraction"], "max_rho_over_clearance":
                   s["max_rho_over_clearance"]})]
