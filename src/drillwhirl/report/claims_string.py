"""§3.1 (Fig. 11): which stabiliser touches first, against the excited mode shape.

Inputs: string sweep Datasets (with the outputs of
:func:`drillwhirl.reduce.outputs.add_string_outputs`: per-stabiliser first-contact times
from the saved series, the chain's mode shapes) and the beam Dataset (the section
boundaries and the FE first mode).  Criteria per swept mode k:

* before any contact the orbit is the forced response of the tuned mode, whose shape is
  φ_k: the first stabiliser to touch is the one with the largest |φ_k,i|/δ_i;
* "not at the same instant": the first contact group — the stabilisers touching within
  :func:`~drillwhirl.report.predict.simultaneity_s` of the first — does not hold them all;
* mode 1 only: the first contact is in the drill-collar section (below the section joint
  of the beam Dataset), where the FE first mode at the run's hook load peaks as well.

Only the first place of the contact order is predicted: after the first contact the
motion is no longer the linear mode shape, and the order in which the others follow is an
impact cascade (it changes with dt, integrator, V_0, docs/reduce.md).  It is reported
beside the amplitude order, with the number of pairs touching against it, not judged.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .criteria import Allowed, Claim, Criterion, fmt
from .predict import saved_interval_s, simultaneity_s

__all__ = ["contact_groups", "string_claims"]


def contact_groups(times: np.ndarray, speeds: np.ndarray, interval_s: float) -> list[list[int]]:
    """Stabilisers grouped by first-contact time: each group holds the stabilisers touching
    within the simultaneity tolerance of the group's first (at its contact speed);
    stabilisers that never touch are left out."""
    order = [int(i) for i in np.argsort(np.where(np.isfinite(times), times, np.inf)) if np.isfinite(times[i])]
    groups: list[list[int]] = []
    while order:
        first = order[0]
        tol = simultaneity_s(speeds[first], interval_s)
        g = [i for i in order if times[i] <= times[first] + tol]
        groups.append(g)
        order = [i for i in order if i not in g]
    return groups


def _discordant(groups: list[list[int]], amp: np.ndarray, n: int) -> int:
    """Pairs (i earlier, j later or never) with |φ_i| < |φ_j|: touching against the amplitude order."""
    rank = np.full(n, len(groups))
    for g, members in enumerate(groups):
        rank[members] = g
    return int(sum(1 for i in range(n) for j in range(n) if rank[i] < rank[j] and amp[i] < amp[j]))


def _mode_claim(ds: xr.Dataset, bds: xr.Dataset | None) -> list[Claim]:
    mode = int(ds.attrs.get("excite_mode", 1))
    n = ds.sizes["disc"]
    depth = np.asarray(ds.attrs.get("stabiliser_depths_m", np.arange(n)), dtype=float)
    t = ds["contact_onset_time_s"].values
    f = ds["contact_onset_speed_hz"].values
    touched = np.isfinite(t)
    key = f"fig11_mode{mode}"
    top = float(np.nanmax(ds["speed_hz"].values))
    if not touched.any():
        return [Claim(key, "§3.1, Fig. 11", f"mode {mode}: contact order of the stabilisers",
                      f"no stabiliser reaches the wall up to {fmt(top)} Hz",
                      reason="no stabiliser reached the wall in this run")]
    shape = ds["lateral_mode_shape"].sel(mode=mode).values
    amp = np.abs(shape) / ds["clearance_m"].values
    biggest = tuple(int(i) + 1 for i in np.flatnonzero(amp >= amp.max() * (1 - 1e-9)))
    dt = saved_interval_s(ds)
    groups = contact_groups(t, f, dt)
    first = groups[0][0]
    tol = simultaneity_s(f[first], dt)
    disc = _discordant(groups, amp, n)
    seq = " → ".join(", ".join(f"{depth[i]:.0f} m ({t[i]:.1f} s, {f[i]:.3g} Hz)" for i in g) for g in groups)
    never = [f"{depth[i]:.0f} m" for i in range(n) if not touched[i]]
    amp_order = ", ".join(f"{depth[i]:.0f} m ({abs(shape[i]):.3g})" for i in np.argsort(-amp, kind="stable"))
    last = ds.sizes["step"] - 1
    k_first = int(ds["contact_onset_step"].values[first]) if "contact_onset_step" in ds else -1
    approach = ""
    if k_first > 0 and "rho_max_over_clearance" in ds:
        r = ds["rho_max_over_clearance"].values[k_first - 1]
        j = int(np.argmax(r))
        approach = (f"; closest approach in the step before ({fmt(float(ds['speed_hz'].values[k_first - 1]))} Hz): "
                    f"{depth[j]:.0f} m at ρ/δ = {r[j]:.5f}")
    names = str(ds["regime"].attrs.get("flag_meanings", "")).split()
    codes = [int(v) for v in np.atleast_1d(ds["regime"].attrs.get("flag_values", []))]
    reg = [names[codes.index(int(c))] if int(c) in codes else str(int(c)) for c in ds["regime"].values[last]]
    criteria = (
        Criterion("first stabiliser to touch (1 = top)", first + 1, Allowed.one_of(*biggest),
                  f"largest |φ_{mode}|/δ of the run's chain (shape {np.round(shape, 3).tolist()}): before any "
                  "contact the orbit is the tuned mode's forced response"),
        Criterion("stabilisers in the first contact group", len(groups[0]), Allowed.at_most(n - 1),
                  f"'not at the same instant': touching within {fmt(tol)} s of the first (half a forward-whirl "
                  f"period at {fmt(f[first])} Hz plus one saved interval {fmt(dt)} s) counts as together"),
    )
    out = [Claim(key, "§3.1, Fig. 11",
                 f"mode {mode}: contact is not initiated at the same instant at all stabilisers; the one that touches "
                 "first follows the excited mode shape (largest deflection)",
                 f"contact groups in order: {seq}" + (f"; never: {', '.join(never)}" if never else "") + approach
                 + f"; amplitude order |φ_{mode}|: {amp_order}; {disc} pair(s) touch against the amplitude order "
                 f"(reported, not judged); regime at {fmt(float(ds['speed_hz'].values[last]))} Hz: {', '.join(reg)}",
                 criteria,
                 {"first": first + 1, "largest_amplitude": list(biggest), "onset_time_s": t.tolist(),
                  "onset_speed_hz": f.tolist(), "groups": [[i + 1 for i in g] for g in groups],
                  "discordant_pairs": disc})]
    if mode == 1 and bds is not None:
        tops = np.atleast_1d(np.asarray(bds.attrs.get("section_top_m", [0.0]), dtype=float))
        joint = float(tops[-1]) if tops.size > 1 else math.nan
        hook = float(ds.attrs.get("hook_load_n", np.nan))
        shp = np.abs(bds["mode_shape"].sel(mode=1).sel(hook_load=hook, method="nearest").values)
        z = bds["z_m"].values
        z_pk = float(z[int(np.argmax(shp))])
        h_used = float(bds["hook_load"].sel(hook_load=hook, method="nearest").values)
        out.append(Claim("fig11_collar", "§3.1", "the first contact happens in the drill-collar section, where the "
                         "buckled string deflects most",
                         f"first contact at {depth[first]:.0f} m; the collar starts at {fmt(joint)} m; the FE first "
                         f"mode at {h_used / 1e6:.3f} MN peaks at {z_pk:.0f} m",
                         (Criterion("depth of the first contact", float(depth[first]), Allowed.at_least(joint, True),
                                    "below the pipe/collar joint of the string", "m"),
                          Criterion("depth of the FE first-mode antinode at the run's hook load", z_pk,
                                    Allowed.at_least(joint, True), "below the pipe/collar joint of the string", "m")),
                         {"first_depth_m": float(depth[first]), "antinode_m": z_pk}))
    return out


def string_claims(sweeps: dict, bds: xr.Dataset | None = None) -> list[Claim]:
    """Fig. 11 claims of every string sweep (``{name: Dataset}``), in name order."""
    out = []
    for name in sorted(sweeps):
        ds = sweeps[name]
        if "contact_onset_time_s" in ds and "lateral_mode_shape" in ds:
            out += _mode_claim(ds, bds)
    return out
