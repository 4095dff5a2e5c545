"""§3 (Table 3, Fig. 8–10): the finite-element string's claims, decided by criteria.

Input: the beam Dataset (:func:`drillwhirl.beam.beam_dataset`), whose hook-load grid
includes the minimum hook load and the study's 3.5 MN.  Criteria:

* weight — the FE weight equals the closed form g Σ ρ_k A_k L_k of Table 3 as printed
  (A = π/4 (d_o² − d_i²), no buoyancy) to 1e-9 relative (the two are the same sum, so
  only rounding may separate them);
* minimum hook load — ω₁² vanishes there: the zero of ω₁²(H), extrapolated from H_min
  with the slope to the next grid hook load, lies within 1e-6 H_min of H_min; the bit is
  in compression (weight on bit > 0) and the neutral point inside the string;
* 3.5 MN — the axial force at the bit at the study hook load must be compressive;
* frequencies rise with hook load — no mode's frequency falls between neighbouring grid
  hook loads above H_min;
* antinode — the distance of the first mode's antinode from mid-string at the largest
  hook load is at least one depth sample below that at H_min, and never grows by more
  than one sample from one hook load to the next.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .criteria import Allowed, Claim, Criterion, fmt
from .paper import HOOK_LOAD_STUDY_N, TABLE3

__all__ = ["beam_claims", "table3_weight_n"]


def table3_weight_n(gravity_m_s2: float) -> float:
    """Weight of the string of Table 3 as printed [N]: g Σ ρ_k π/4 (d_o² − d_i²) L_k."""
    t = TABLE3
    return float(gravity_m_s2 * sum(rho * math.pi / 4 * (do**2 - di**2) * L for rho, do, di, L in zip(
        t["density_kg_m3"], t["outer_diameter_m"], t["inner_diameter_m"], t["length_m"])))


def _at(bds: xr.Dataset, var: str, h: float) -> xr.DataArray:
    return bds[var].sel(hook_load=h, method="nearest")


def beam_claims(bds: xr.Dataset) -> list[Claim]:
    out = []
    w = float(bds["weight_n"].values)
    g = float(bds.attrs.get("gravity_m_s2", 9.81))
    rho_f = float(bds.attrs.get("fluid_density_kg_m3", 0.0))
    w3 = table3_weight_n(g)
    out.append(Claim("weight", "§3, Table 3", "string self-weight (not stated; follows from Table 3)",
                     f"{w / 1e6:.4f} MN from the FE string ({int(bds.attrs.get('n_elements', 0))} elements, fluid "
                     f"density {fmt(rho_f)} kg/m³); Table 3 in closed form gives {w3 / 1e6:.4f} MN",
                     (Criterion("|FE weight − closed form of Table 3| / closed form", abs(w - w3) / w3,
                                Allowed.at_most(1e-9), f"the same sum g Σ ρ A L (g = {fmt(g)} m/s², no buoyancy); "
                                "only rounding separates them"),),
                     {"weight_n": w, "table3_weight_n": w3}))
    h = bds["hook_load"].values
    hmin = float(bds["min_hook_load_n"].values)
    w2 = bds["omega_squared"].isel(mode=0).values
    i0 = int(np.argmin(np.abs(h - hmin)))
    slope = (w2[i0 + 1] - w2[i0]) / (h[i0 + 1] - h[i0]) if i0 + 1 < h.size else math.nan
    zero = h[i0] - w2[i0] / slope if math.isfinite(slope) and slope > 0 else math.nan
    offset = abs(zero - hmin) / hmin
    wob = float(_at(bds, "weight_on_bit_n", hmin).values)
    npt = float(_at(bds, "neutral_point_m", hmin).values)
    length = float(bds.attrs.get("length_m", np.nanmax(bds["z_m"].values)))
    out.append(Claim("hmin", "§3, Fig. 8–9", "a minimum hook load exists at which the first natural frequency is "
                     "almost zero, with the lower part of the string in compression",
                     f"H_min = {hmin / 1e6:.4f} MN: ω₁² = {w2[i0]:.3g} rad²/s² there, weight on bit "
                     f"{wob / 1e6:.4f} MN, neutral point {fmt(npt)} m deep (string {fmt(length)} m)",
                     (Criterion("distance of the zero of ω₁²(H) from H_min, relative", offset,
                                Allowed.at_most(1e-6),
                                "ω₁² extrapolated linearly to zero from H_min with the slope to the next grid "
                                "hook load; H_min is an eigenvalue of the pencil, exact to rounding"),
                      Criterion("weight on bit at H_min", wob, Allowed.at_least(0.0, open_=True),
                                "the bit is in compression when the axial force there is negative", "N"),
                      Criterion("depth of the neutral point at H_min", npt, Allowed(0.0, length, True, True),
                                "strictly inside the string: tension above, compression below", "m")),
                     {"min_hook_load_n": hmin, "weight_on_bit_n": wob, "neutral_point_m": npt}))
    h35 = HOOK_LOAD_STUDY_N
    n_bit = float(_at(bds, "axial_force_n", h35).isel(z=-1).values)
    h_near = float(bds["hook_load"].sel(hook_load=h35, method="nearest").values)
    out.append(Claim("h35", "§3.1", f"the study hook load {h35 / 1e6:g} MN induces compression at the bottom drill "
                     "collar",
                     f"the string weighs {w / 1e6:.3f} MN, so at {h_near / 1e6:g} MN the axial force at the bit is "
                     f"{n_bit / 1e6:+.3f} MN ({'compression' if n_bit < 0 else 'tension'}); compression at the bit "
                     f"needs H < {w / 1e6:.3f} MN and the string buckles below H_min = {hmin / 1e6:.3f} MN "
                     "(data not tuned)",
                     (Criterion(f"axial force at the bit at {h_near / 1e6:g} MN", n_bit, Allowed.at_most(0.0, True),
                                "compression is a negative axial force (tension positive)", "N"),),
                     {"bit_axial_force_n": n_bit, "weight_n": w, "min_hook_load_n": hmin}))
    sel = h > hmin * (1 + 1e-12)
    f = bds["frequency_hz"].values
    drops = int(np.sum(np.diff(f[np.r_[i0, np.flatnonzero(sel)]], axis=0) <= 0))
    f1 = f[:, 0]
    out.append(Claim("f1_hook", "§3, Fig. 8", "bending frequencies rise with hook load (the first from zero at H_min)",
                     f"f1 rises from {fmt(float(f1[i0]))} Hz at {h[i0] / 1e6:.3f} MN to {fmt(float(f1[-1]))} Hz at "
                     f"{h[-1] / 1e6:.3f} MN; modes 1–{f.shape[1]} over {int(sel.sum()) + 1} hook loads",
                     (Criterion("grid intervals where some mode's frequency does not rise", drops, Allowed.one_of(0),
                                "K(H) = K_e + K_g0 + H K_g1 with K_g1 ⪰ 0: every ω² is non-decreasing in H"),),
                     {"f1_first": float(f1[i0]), "f1_last": float(f1[-1]), "drops": drops}))
    shp = np.abs(bds["mode_shape"].isel(mode=0).values)
    z = bds["z_m"].values
    dz = float(np.max(np.diff(z)))
    dist = np.abs(z[np.argmax(shp, axis=1)] - 0.5 * length)
    order = np.r_[i0, np.flatnonzero(sel)]
    d_first, d_last = float(dist[order[0]]), float(dist[order[-1]])
    grow = float(np.max(np.diff(dist[order]))) if order.size > 1 else math.nan
    zpk = z[np.argmax(shp, axis=1)]
    out.append(Claim("antinode", "§3, Fig. 10", "with higher hook load the antinode of the first mode shifts "
                     "towards the centre of the string",
                     f"antinode depth {zpk[order[0]]:.0f} m at {h[order[0]] / 1e6:.3f} MN, {zpk[order[-1]]:.0f} m at "
                     f"{h[order[-1]] / 1e6:.3f} MN (string {length:.0f} m, centre {0.5 * length:.0f} m)",
                     (Criterion("distance of the antinode from the centre at the largest hook load", d_last,
                                Allowed.at_most(d_first - dz), f"at least one depth sample ({fmt(dz)} m) closer than "
                                f"at H_min ({fmt(d_first)} m)", "m"),
                      Criterion("largest growth of that distance between neighbouring hook loads", grow,
                                Allowed.at_most(dz), "the shift is monotone to within one depth sample", "m")),
                     {"antinode_first_m": float(zpk[order[0]]), "antinode_last_m": float(zpk[order[-1]])}))
    return out
