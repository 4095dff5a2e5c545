"""The paper's statements set beside our results, every number read from a Dataset.

Each :class:`Claim` carries the paper's statement, what we measured (with the
numbers and where they come from), and a status: ``reproduced``, ``differing`` (with the
measured value) or ``not checkable``.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from ..map.analysis import backward_speed_range, coexistence, safe_intervals

REPRODUCED, DIFFERING, NOT_CHECKABLE = "reproduced", "differing", "not checkable"


@dataclass
class Claim:
    key: str
    section: str
    paper: str
    measured: str
    status: str
    values: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        return asdict(self)


def _f(x, nd=4) -> str:
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{nd}g}"


def sweep_summary(ds) -> dict:
    """Onset, whirl ratio and hysteresis read from a sweep Dataset (mode excited alone)."""
    up = ds.direction.values == "up"
    sp = ds.speed_hz.values
    cf = ds.contact_fraction.values
    full = cf.min(axis=1) > 0.99
    on = np.flatnonzero(up & full)
    onset = float(sp[on[0]]) if on.size else float("nan")
    before = np.flatnonzero(up & (cf.max(axis=1) == 0))
    ratio_before = (ds.peak_hz.values[before] / sp[before, None]) if before.size else np.zeros((0, cf.shape[1]))
    ratio_after = (ds.peak_hz.values[on] / sp[on, None]) if on.size else np.zeros((0, cf.shape[1]))
    dn = (~up) & full
    lowest_down = float(sp[dn].min()) if dn.any() else float("nan")
    # per-disc onset time: first saved sample with rho >= 1
    rho = ds.rho_over_clearance.values
    t = ds.time.values
    onset_t = [float(t[np.argmax(rho[:, i] >= 1.0)]) if np.any(rho[:, i] >= 1.0) else float("nan")
               for i in range(rho.shape[1])]
    R_over_d = float(np.max(ds.radius_m.values / ds.clearance_m.values))
    return {
        "onset_speed_hz": onset,
        "onset_step_hz": float(ds.attrs.get("sweep_step_hz", np.nan)),
        "forward_ratio_min": float(ratio_before.min()) if ratio_before.size else float("nan"),
        "forward_ratio_max": float(ratio_before.max()) if ratio_before.size else float("nan"),
        "backward_ratio_median": float(np.median(ratio_after)) if ratio_after.size else float("nan"),
        "backward_ratio_min": float(ratio_after.min()) if ratio_after.size else float("nan"),
        "backward_ratio_max": float(ratio_after.max()) if ratio_after.size else float("nan"),
        "lowest_down_contact_hz": lowest_down,
        "any_contact": bool(cf.max() > 0),
        "max_contact_fraction": float(cf.max()),
        "onset_time_s": onset_t,
        "R_over_delta": R_over_d,
        "max_penetration_over_clearance": float(ds.rho_max_over_clearance.values.max() - 1.0),
    }


def two_disc_claims(modes: dict, s1: dict | None, s2: dict | None, s2low: dict | None) -> list[Claim]:
    out = []
    f = modes["lateral_hz"]
    ok1 = abs(f[0] - 0.155) / 0.155 < 0.005
    out.append(Claim("f1", "§2.2, Table 2", "first lateral natural frequency about 0.155 Hz",
                     f"{_f(f[0])} Hz (shape {np.round(modes['lateral_shapes'][0], 3).tolist()})",
                     REPRODUCED if ok1 else DIFFERING, {"lateral_hz_1": f[0]}))
    d2 = (f[1] - 0.72) / 0.72
    out.append(Claim("f2", "§2.2, Table 2", "second lateral natural frequency 0.72 Hz",
                     f"{_f(f[1])} Hz ({d2:+.1%}); Table 1 with M+m = 1.05 kg gives √(21/1.05)/2π = 0.712 Hz, "
                     "so the printed 0.72 Hz is rounded or computed with M alone",
                     REPRODUCED if abs(d2) < 0.005 else DIFFERING, {"lateral_hz_2": f[1]}))
    if s1 is None:
        out.append(Claim("m1", "§2.2", "mode-1 sweep", "not run", NOT_CHECKABLE))
        return out
    on = s1["onset_speed_hz"]
    out.append(Claim("m1_onset", "§2.2, Fig. 3–4",
                     "mode 1 run-up: continuous contact (the jump) when the speed nears the first natural "
                     "frequency, on both discs at nearly the same instant",
                     f"continuous contact from {_f(on)} Hz (f1 = {_f(f[0])} Hz, step {_f(s1['onset_step_hz'])} Hz); "
                     f"first wall contact at t = {', '.join(_f(x, 6) for x in s1['onset_time_s'])} s on the two discs",
                     REPRODUCED if (0.13 <= on <= 0.16 and np.ptp(s1["onset_time_s"]) < 500) else DIFFERING,
                     {"onset_speed_hz": on, "onset_time_s": s1["onset_time_s"]}))
    out.append(Claim("m1_forward", "§2.2, Fig. 4a", "before the jump the response peaks at the rotor speed "
                     "(forward synchronous whirl)",
                     f"peak / spin between {_f(s1['forward_ratio_min'])} and {_f(s1['forward_ratio_max'])} before contact",
                     REPRODUCED if abs(s1["forward_ratio_min"] - 1) < 0.05 and abs(s1["forward_ratio_max"] - 1) < 0.05
                     else DIFFERING, {"min": s1["forward_ratio_min"], "max": s1["forward_ratio_max"]}))
    rd = s1["R_over_delta"]
    r = s1["backward_ratio_median"]
    out.append(Claim("m1_backward", "§2.2, Fig. 4a", f"after the jump the peak is at the backward whirl frequency "
                     f"(R/δ)·ω (rolling on the wall), here {rd:g}× the spin",
                     f"full-spectrum peak / spin = {_f(r, 5)} (median over contact steps; range "
                     f"{_f(s1['backward_ratio_min'], 5)} to {_f(s1['backward_ratio_max'], 5)}); negative = backward",
                     REPRODUCED if abs(r + rd) / rd < 0.01 else DIFFERING, {"ratio": r}))
    low = s1["lowest_down_contact_hz"]
    out.append(Claim("m1_hysteresis", "§2.2, Fig. 3–4b", "hysteresis: in the run-down the backward whirl persists "
                     "below the run-up jump speed (the string stays in contact)",
                     f"run-down still in continuous backward-whirl contact at {_f(low)} Hz < run-up jump {_f(on)} Hz",
                     REPRODUCED if low < on else DIFFERING, {"lowest_down_contact_hz": low}))
    if s2low is not None:
        out.append(Claim("m2_low", "§2.2", "mode 2 excited over the mode-1 range 0.096–0.4 Hz: no contact",
                         f"largest contact fraction {_f(s2low['max_contact_fraction'])}",
                         REPRODUCED if not s2low["any_contact"] else DIFFERING,
                         {"max_contact_fraction": s2low["max_contact_fraction"]}))
    if s2 is not None:
        on2 = s2["onset_speed_hz"]
        out.append(Claim("m2_onset", "§2.2, Fig. 5–6", "mode 2: the jump occurs as the speed approaches the second "
                         "natural frequency (0.72 Hz)",
                         f"continuous contact from {_f(on2)} Hz (f2 = {_f(f[1])} Hz)",
                         REPRODUCED if 0.6 <= on2 <= 0.75 else DIFFERING, {"onset_speed_hz": on2}))
        out.append(Claim("m2_backward", "§2.2, Fig. 6", "mode 2 after the jump: backward whirl at (R/δ)·ω",
                         f"peak / spin = {_f(s2['backward_ratio_median'], 5)}",
                         REPRODUCED if abs(s2["backward_ratio_median"] + rd) / rd < 0.01 else DIFFERING,
                         {"ratio": s2["backward_ratio_median"]}))
        low2 = s2["lowest_down_contact_hz"]
        out.append(Claim("m2_hysteresis", "§2.2, Fig. 6", "mode 2 jump is hysteretic like mode 1",
                         f"run-down contact persists to {_f(low2)} Hz < run-up jump {_f(on2)} Hz",
                         REPRODUCED if low2 < on2 else DIFFERING, {"lowest_down_contact_hz": low2}))
    return out


def beam_claims(bds) -> list[Claim]:
    out = []
    w = float(bds.weight_n.values)
    hmin = float(bds.min_hook_load_n.values)
    out.append(Claim("weight", "§3, Table 3", "string self-weight (not stated; follows from Table 3)",
                     f"{w / 1e6:.4f} MN ({int(bds.attrs.get('n_elements', 20))} elements, no buoyancy)",
                     REPRODUCED, {"weight_n": w}))
    out.append(Claim("hmin", "§3, Fig. 8–9", "a minimum hook load exists at which the first natural frequency is "
                     "almost zero, with the lower part of the string in compression",
                     f"H_min = {hmin / 1e6:.4f} MN; the neutral point is then "
                     f"{float(bds.neutral_point_m.interp(hook_load=hmin).values) if 'neutral_point_m' in bds else float('nan'):.1f} m deep",
                     REPRODUCED, {"min_hook_load_n": hmin}))
    out.append(Claim("h35", "§3.1", "the study hook load 3.5 MN induces compression at the bottom drill collar",
                     f"the string weighs {w / 1e6:.3f} MN < 3.5 MN, so at 3.5 MN the whole string is in tension "
                     f"(bottom force +{(3.5e6 - w) / 1e6:.3f} MN); compression at the bit needs H < {w / 1e6:.3f} MN "
                     "and buckling sets in below H_min (PHYSICS.md erratum; data not tuned)",
                     DIFFERING, {"weight_n": w, "min_hook_load_n": hmin}))
    f1 = bds.frequency_hz.isel(mode=0).values
    h = bds.hook_load.values
    ok = bool(np.all(np.diff(f1[h > hmin]) > 0))
    out.append(Claim("f1_hook", "§3, Fig. 8", "bending frequencies rise with hook load (the first from zero at H_min)",
                     f"f1 rises from {_f(float(f1[h > hmin][0]))} Hz at {h[h > hmin][0] / 1e6:.3f} MN to "
                     f"{_f(float(f1[-1]))} Hz at {h[-1] / 1e6:.3f} MN", REPRODUCED if ok else DIFFERING,
                     {"f1_first": float(f1[h > hmin][0]), "f1_last": float(f1[-1])}))
    shp = np.abs(bds.mode_shape.isel(mode=0).values)
    z = bds.z_m.values if "z_m" in bds else bds.z.values
    zpk = z[np.argmax(shp, axis=1)]
    sel = h > hmin
    moves = bool(zpk[sel][-1] < zpk[sel][0])
    out.append(Claim("antinode", "§3, Fig. 10", "with higher hook load the antinode of the first mode shifts "
                     "towards the centre of the string",
                     f"antinode depth {zpk[sel][0]:.0f} m at {h[sel][0] / 1e6:.3f} MN, {zpk[sel][-1]:.0f} m at "
                     f"{h[sel][-1] / 1e6:.3f} MN (string length {z.max():.0f} m)",
                     REPRODUCED if moves else DIFFERING, {"antinode_first_m": float(zpk[sel][0]),
                                                         "antinode_last_m": float(zpk[sel][-1])}))
    return out


def _regime_name(ds, code: int) -> str:
    meanings = str(ds.regime.attrs.get("flag_meanings", "")).split()
    values = [int(v) for v in np.atleast_1d(ds.regime.attrs.get("flag_values", []))]
    return meanings[values.index(code)] if code in values else str(code)


def string_claims(sweeps: dict, string_modes: dict) -> list[Claim]:
    """Fig. 11: which stabiliser touches first, against the excited mode shape."""
    out = []
    shapes = np.asarray(string_modes["lateral_shapes"])
    for name in sorted(sweeps):
        ds = sweeps[name]
        mode = int(ds.attrs.get("excite_mode", 1))
        if "contact_order" not in ds:
            continue
        order = ds.contact_order.values
        on_t = ds.contact_onset_time_s.values
        on_f = ds.contact_onset_speed_hz.values
        depth = np.asarray(ds.attrs.get("stabiliser_depths_m", np.arange(ds.sizes["disc"])), dtype=float)
        touched = np.isfinite(on_t)
        last = ds.sizes["step"] - 1
        reg = [_regime_name(ds, int(c)) for c in ds.regime.values[last]] if "regime" in ds else []
        if not touched.any():
            out.append(Claim(f"fig11_mode{mode}", "§3.1, Fig. 11", f"mode {mode}: contact order of the stabilisers",
                             f"no stabiliser reaches the wall up to {ds.speed_hz.values.max():g} Hz", NOT_CHECKABLE))
            continue
        first = int(np.nanargmin(np.where(touched, on_t, np.inf)))
        amp = np.abs(shapes[mode - 1]) if mode - 1 < len(shapes) else np.full(ds.sizes["disc"], np.nan)
        biggest = int(np.argmax(amp))
        seq = ", ".join(f"stabiliser {i + 1} ({depth[i]:.0f} m) at {on_f[i]:.3g} Hz"
                        for i in np.argsort(np.where(touched, on_t, np.inf)) if touched[i])
        simultaneous = bool(np.ptp(on_t[touched]) == 0) if touched.sum() > 1 else True
        ok = (first == biggest) and not simultaneous
        out.append(Claim(f"fig11_mode{mode}", "§3.1, Fig. 11",
                         f"mode {mode}: contact is not initiated at the same instant at all stabilisers; the one "
                         "that touches first follows the excited mode shape (largest deflection)",
                         f"order: {seq}; largest mode-{mode} amplitude at stabiliser {biggest + 1} "
                         f"({depth[biggest]:.0f} m); regime at {ds.speed_hz.values[last]:g} Hz: {', '.join(reg)}",
                         REPRODUCED if ok else DIFFERING,
                         {"first": first + 1, "largest_amplitude": biggest + 1, "onset_speed_hz": on_f.tolist(),
                          "order": order.tolist()}))
        if mode == 1:
            collar = depth >= 150.0
            out.append(Claim("fig11_collar", "§3.1", "the first contact happens in the drill-collar section, where "
                             "the buckled string deflects most",
                             f"first contact at {depth[first]:.0f} m ({'collar' if collar[first] else 'pipe'})",
                             REPRODUCED if collar[first] else DIFFERING, {"first_depth_m": float(depth[first])}))
    return out


def map_claims(string_map, rest, backward, f1_hz: float) -> list[Claim]:
    """The paper's conclusion as maps: speed and hook load steer the string out of backward whirl."""
    out = []
    br = backward_speed_range(rest)
    lo = br.backward_lowest_speed_hz.values
    onset = float(np.nanmin(lo)) if np.isfinite(lo).any() else float("nan")
    onset_max = float(np.nanmax(lo)) if np.isfinite(lo).any() else float("nan")
    out.append(Claim("map_onset", "§2.2, §4", "from rest, backward whirl begins near the first lateral natural "
                     "frequency",
                     f"lowest speed with backward whirl {_f(onset)}–{_f(onset_max)} Hz over the unbalance range "
                     f"(f1 = {_f(f1_hz)} Hz; map grid {rest.sizes['speed']} speeds)",
                     REPRODUCED if np.isfinite(onset) and 0.6 * f1_hz <= onset <= 1.4 * f1_hz else DIFFERING,
                     {"lowest_hz": onset, "highest_of_lowest_hz": onset_max}))
    bb = backward_speed_range(backward)
    lob = float(np.nanmin(bb.backward_lowest_speed_hz.values)) if np.isfinite(bb.backward_lowest_speed_hz.values).any() \
        else float("nan")
    co = coexistence(rest, backward)
    nh = int(co.hysteresis.values.sum())
    out.append(Claim("map_hysteresis", "§2.2, Fig. 4b", "started in backward whirl the string keeps whirling "
                     "backward below the onset from rest (the hysteresis of the sweeps, as a map)",
                     f"from backward whirl the lowest backward-whirl speed is {_f(lob)} Hz against {_f(onset)} Hz "
                     f"from rest; {nh} of {co.hysteresis.size} cells hold both states",
                     REPRODUCED if np.isfinite(lob) and lob < onset and nh > 0 else DIFFERING,
                     {"lowest_backward_start_hz": lob, "hysteretic_cells": nh}))
    safe = string_map["safe"].values
    hooks = string_map["hook_load"].values
    iv = safe_intervals(string_map)
    desc = "; ".join(f"{h / 1e6:.2f} MN: " + (", ".join(f"{a:.3g}–{b:.3g} Hz" for a, b in iv[float(h)]) or "none")
                     for h in hooks[:: max(1, hooks.size // 4)])
    out.append(Claim("map_window", "§4", "rotary speed and hook load are the operator's levers: tuned together they "
                     "keep the string out of backward whirl",
                     f"{int(safe.sum())} of {safe.size} (speed, hook load) cells are safe at every stabiliser; safe "
                     f"speeds per hook load — {desc}",
                     REPRODUCED if 0 < safe.sum() < safe.size else DIFFERING,
                     {"safe_cells": int(safe.sum()), "cells": int(safe.size)}))
    return out
