"""§2.2 and §4 as operating maps: where backward whirl starts, its hysteresis, the safe window.

Inputs are map Datasets (:func:`drillwhirl.map.run_map`) only; every map carries, per
parameter value, the speeds where the linear unbalance orbit of that value's chain
reaches the wall (``linear_contact_hz``: X = δ; ``linear_contact_from_rest_hz``: 2X = δ)
and its natural frequencies.  Criteria (per parameter value, counted over the map):

* onset from rest — the lowest backward-whirl speed lies in the jump window
  [2X = δ, first grid speed with X ≥ δ + one grid step]; where the grid holds no speed
  with X ≥ δ the map may show no backward whirl;
* hysteresis — started in backward whirl, the lowest backward-whirl speed is at least one
  grid step below the onset from rest (or whirl exists only from that start), and not
  below the kinematic floor f₁ δ/R where rolling can no longer press the wall;
* the safe window follows f₁(H) — the onset from rest lies in the jump window of each
  hook load's chain, every cell below 2X = δ is safe, and the band's lower edge moves by
  more than one grid step between the smallest and the largest hook load.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..map.analysis import backward_speed_range, coexistence, safe_intervals
from .criteria import Allowed, Claim, Criterion, fmt
from .predict import grid_step, window

__all__ = ["map_claims", "onset_check"]


def onset_check(ds: xr.Dataset) -> list[dict]:
    """Per parameter value: the lowest backward-whirl speed, its jump window
    (:class:`~drillwhirl.report.predict.JumpWindow`) and whether it lies inside."""
    p = str(ds.attrs["parameter"])
    sp = ds["speed"].values
    step = grid_step(sp)
    lo = backward_speed_range(ds)["backward_lowest_speed_hz"].values
    early = ds["linear_contact_from_rest_hz"].values
    steady = ds["linear_contact_hz"].values
    end = ds["linear_contact_end_hz"].values if "linear_contact_end_hz" in ds else np.full(steady.shape, np.inf)
    out = []
    for j, v in enumerate(ds[p].values):
        w = window(float(early[j]), float(steady[j]), float(end[j]), sp, step)
        out.append({"value": float(v), "lowest_backward_hz": float(lo[j]), "earliest_hz": w.earliest_hz,
                    "steady_hz": w.steady_hz, "latest_hz": w.latest_hz, "inside": w.admits(float(lo[j]))})
    return out


def _window_text(rows: list[dict], unit_scale: float, unit: str, every: int) -> str:
    return "; ".join(f"{r['value'] / unit_scale:.3g}{unit}: {fmt(r['lowest_backward_hz'])} Hz in "
                     f"[{fmt(r['earliest_hz'])}, {fmt(r['latest_hz'])}]" for r in rows[::every])


def _onset_criterion(rows: list[dict], step: float) -> Criterion:
    bad = sum(not r["inside"] for r in rows)
    return Criterion(f"parameter values (of {len(rows)}) whose lowest backward-whirl speed from rest is outside its "
                     "jump window", bad, Allowed.one_of(0),
                     "window per value from the linear unbalance response of its chain: from 2X = δ (below the "
                     "resonance a start from rest at most doubles the orbit) to the first grid speed in the band where "
                     f"X ≥ δ plus one grid step ({fmt(step)} Hz); no onset is required where the grid steps over that "
                     "band")


def map_claims(string_map: xr.Dataset, rest: xr.Dataset, backward: xr.Dataset) -> list[Claim]:
    """The paper's speed and hook-load statements as maps (see the module docstring)."""
    out = []
    step2 = grid_step(rest["speed"].values)
    rows = onset_check(rest)
    lo = np.array([r["lowest_backward_hz"] for r in rows])
    f1_rest = rest["lateral_mode_hz"].values[:, 0]
    out.append(Claim("map_onset", "§2.2, §4", "from rest, backward whirl begins near the first lateral natural "
                     "frequency",
                     f"lowest backward-whirl speed per unbalance scale (window): "
                     f"{_window_text(rows, 1.0, '×', 1)}; f1 = {fmt(float(np.nanmin(f1_rest)))}"
                     f"–{fmt(float(np.nanmax(f1_rest)))} Hz",
                     (_onset_criterion(rows, step2),),
                     {"lowest_hz": lo.tolist(), "inside": [r["inside"] for r in rows]}))
    p = str(rest.attrs["parameter"])
    lob = backward_speed_range(backward)["backward_lowest_speed_hz"].values
    f1 = rest["lateral_mode_hz"].values[:, 0]
    r_over_d = np.max(rest["radius_m"].values / rest["clearance_m"].values, axis=1)
    floor = f1 / r_over_d
    co = coexistence(rest, backward)
    nh = int(co.hysteresis.values.sum())
    below = [bool(np.isfinite(b) and (np.isnan(a) or b <= a - step2 * (1 - 1e-6))) for a, b in zip(lo, lob)]
    above_floor = [bool(np.isfinite(b) and b >= fl * (1 - 1e-9)) for b, fl in zip(lob, floor)]
    out.append(Claim("map_hysteresis", "§2.2, Fig. 4b", "started in backward whirl the string keeps whirling "
                     "backward below the onset from rest (the hysteresis of the sweeps, as a map)",
                     "lowest backward-whirl speed from backward whirl / from rest: " + "; ".join(
                         f"{v:.3g}×: {fmt(b)} / {fmt(a)} Hz" for v, a, b in zip(rest[p].values, lo, lob))
                     + f"; kinematic floor f1 δ/R = {fmt(float(np.min(floor)))}–{fmt(float(np.max(floor)))} Hz; "
                     f"{nh} of {co.hysteresis.size} cells hold both states",
                     (Criterion(f"parameter values (of {len(lo)}) where the backward start does not whirl at least one "
                                "grid step below the onset from rest", sum(not b for b in below), Allowed.one_of(0),
                                f"one grid step = {fmt(step2)} Hz"),
                      Criterion(f"parameter values (of {len(lo)}) whose backward-start whirl reaches below the "
                                "kinematic floor f1 δ/R", sum(not a for a in above_floor), Allowed.one_of(0),
                                "rolling at −(R/δ)Ω presses the wall only while (R/δ)Ω ≥ f1")),
                     {"lowest_backward_start_hz": lob.tolist(), "hysteretic_cells": nh}))
    out.append(_window_claim(string_map))
    return out


def _window_claim(smap: xr.Dataset) -> Claim:
    p = str(smap.attrs["parameter"])
    sp = smap["speed"].values
    step = grid_step(sp)
    rows = onset_check(smap)
    safe = smap["safe"].transpose("speed", p).values.astype(bool)
    early = smap["linear_contact_from_rest_hz"].values
    unsafe_below = int(sum(np.sum(~safe[(sp < early[j] * (1 - 1e-9)) if np.isfinite(early[j]) else
                                       np.ones(sp.size, bool), j]) for j in range(safe.shape[1])))
    lo = np.array([r["lowest_backward_hz"] for r in rows])
    move = float(lo[-1] - lo[0]) if lo.size > 1 else math.nan
    f1 = smap["lateral_mode_hz"].values[:, 0]
    hooks = smap[p].values
    iv = safe_intervals(smap)
    every = max(1, hooks.size // 4)
    desc = "; ".join(f"{h / 1e6:.2f} MN (f1 {fmt(f, 3)} Hz): " + (", ".join(f"{a:.3g}–{b:.3g} Hz" for a, b in
                                                                              iv[float(h)]) or "none")
                     for h, f in zip(hooks[::every], f1[::every]))
    return Claim("map_window", "§4", "rotary speed and hook load are the operator's levers: tuned together they keep "
                 "the string out of backward whirl",
                 f"{int(safe.sum())} of {safe.size} (speed, hook load) cells are safe at every stabiliser; safe speeds "
                 f"per hook load — {desc}; onset of backward whirl (window) — "
                 f"{_window_text(rows, 1e6, ' MN', every)}",
                 (_onset_criterion(rows, step),
                  Criterion("unsafe cells below the speed where twice the linear orbit reaches the wall", unsafe_below,
                            Allowed.one_of(0), "below 2X = δ no start from rest reaches the wall: the safe window "
                            "under f1(H)"),
                  Criterion("rise of the lowest backward-whirl speed from the smallest to the largest hook load", move,
                            Allowed.at_least(step * (1 - 1e-6)), f"the band moves with f1(H) by at least one grid step "
                            f"({fmt(step)} Hz); f1 goes from {fmt(float(f1[0]))} to {fmt(float(f1[-1]))} Hz", "Hz")),
                 {"safe_cells": int(safe.sum()), "cells": int(safe.size), "lowest_backward_hz": lo.tolist()})
