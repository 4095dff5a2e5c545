"""Steady branches against the drive speed as one xarray Dataset (a bifurcation diagram).

Branches (``branch`` coordinate, ``branch_id`` per point):

* ``forward_free`` — forward synchronous whirl without contact, closed form on a grid
  that resolves every resonance (exact; :func:`~drillwhirl.theory.synchronous.free_branch`);
* ``forward_rub`` — full annular rub of the first-touching discs, pseudo-arclength
  continuation from the contact onset through its fold
  (:func:`~drillwhirl.theory.synchronous.rub_branch`);
* ``backward_rolling_mode<k>`` — rolling backward whirl of the family of lateral mode k,
  continued in the whirl rate (:func:`~drillwhirl.theory.rolling.rolling_branch`).

Dimensions ``branch_point`` and ``disc``; every variable has ``units`` and ``long_name``;
``exists`` marks the points that satisfy the branch's physical conditions (no wall
reached / F_n ≥ 0 / pressed, friction sufficient, no lift-off) and ``stable`` those whose
Jacobian has no eigenvalue in the right half-plane.  A run-up jumps where the branch it
is on ends or loses stability; a run-down drops at the lower end of the rolling branch.
"""
from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ..model.chain import DiscChain
from ._access import lateral_frequencies_hz
from .linear import contact_intervals_hz, resolving_grid_hz
from .params import check_static, lateral_force_array, stack
from .predict import METHOD, _range
from .rolling import families, rolling_branch, whirl_grid
from .synchronous import free_branch, rub_branch

TWO_PI = 2.0 * np.pi

VARIABLES = {  # name: (units, long_name, per disc)
    "speed_hz": ("Hz", "drive speed", False),
    "whirl_hz": ("Hz", "whirl frequency of the orbit (negative: backward)", False),
    "amplitude_m": ("m", "orbit radius rho of the disc centre", True),
    "phase_rad": ("rad", "angular position of the disc in the branch's rotating frame", True),
    "normal_force_n": ("N", "wall normal force F_n (0 without contact)", True),
    "friction_force_n": ("N", "friction force F_t along the tangent (negative: opposes a positive slip)", True),
    "slip_m_per_s": ("m/s", "slip speed of the contact point V_rel = Omega R + rho omega", True),
    "twist_rad": ("rad", "steady torsion angle relative to the drive", True),
    "friction_ratio": ("1", "friction used / available, |F_t| / (mu_d F_n) (rolling branches)", True),
    "normal_force_modulation_n": ("N", "first-order amplitude of F_n under the unbalance and lateral force "
                                       "(rolling branches)", True),
    "max_real_eig_per_s": ("1/s", "largest real part of the Jacobian's eigenvalues (rolling: without the "
                                  "rotational-symmetry zero)", False),
}


def branches(chain: DiscChain, speeds_hz=None, lateral_force_n=None, whirl_points: int = 200) -> xr.Dataset:
    """The steady branches of ``chain`` over the speed range of ``speeds_hz`` (see
    :func:`~drillwhirl.theory.predict.predict` for the default range), with stability.

    Returns an xarray Dataset (dims ``branch_point``, ``disc``; coordinate ``branch``
    naming the branches) that can be written to netCDF as it is."""
    f_lo, f_hi = _range(chain, speeds_hz)
    p = stack(chain, lateral_force_n)
    check_static(p)
    n = chain.n
    rows: list[dict] = []
    names: list[str] = []

    def add(name: str, d: dict, exists, stable):
        names.append(name)
        P = len(d["speed_hz"])
        full = {k: np.full((P, n), np.nan) if per else np.full(P, np.nan) for k, (_, _, per) in VARIABLES.items()}
        for k, v in d.items():
            full[k] = np.asarray(v, dtype=float)
        full["branch_id"] = np.full(P, len(names) - 1, dtype=np.int16)
        full["exists"] = np.asarray(exists, dtype=np.int8)
        full["stable"] = np.asarray(stable, dtype=np.int8)
        rows.append(full)

    # forward synchronous without contact
    grid = resolving_grid_hz(chain, f_lo, f_hi, n_base=400)
    fb = free_branch(chain, grid, lateral_force_n)
    zero = np.zeros((grid.size, n))
    add("forward_free", {"speed_hz": grid, "whirl_hz": grid, "amplitude_m": fb["max_radius_m"],
                         "phase_rad": fb["phase_rad"], "normal_force_n": zero, "friction_force_n": zero,
                         "twist_rad": fb["twist_rad"], "max_real_eig_per_s": fb["max_real_eig"]},
        exists=~(fb["touches"] & chain.contact.enabled).any(axis=1), stable=fb["max_real_eig"] < 0)
    if chain.contact.enabled:
        onset = [iv[0][0] if iv else None for iv in contact_intervals_hz(chain, f_lo, f_hi, lateral_force_n)]
        rb = rub_branch(chain, onset, f_hi)
        if rb is not None and rb.speed.size > 1:
            f = rb.speed / TWO_PI
            fn_ok = np.all(np.where(rb.contact, rb.normal_force >= -1e-12, True), axis=1)
            add("forward_rub", {"speed_hz": f, "whirl_hz": f, "amplitude_m": rb.radius, "phase_rad": rb.phase,
                                "normal_force_n": np.where(rb.contact, rb.normal_force, 0.0),
                                "friction_force_n": np.where(rb.contact, rb.friction_force, 0.0),
                                "slip_m_per_s": np.where(rb.contact, rb.slip, np.nan), "twist_rad": rb.twist,
                                "max_real_eig_per_s": rb.max_real_eig},
                exists=fn_ok, stable=rb.max_real_eig < 0)
        freqs = lateral_frequencies_hz(chain)
        for fam in families(chain):
            rates = whirl_grid(p, fam, np.array([TWO_PI * f_hi]), freqs[None], K=whirl_points)
            br = rolling_branch(p, fam, rates)
            ok = br.solved[0]
            if ok.sum() < 2:
                continue
            ch = br.checks()
            sel = lambda a: a[0][ok]
            on = sel(br.contact)
            add(f"backward_rolling_mode{fam.mode}", {
                "speed_hz": sel(br.speed) / TWO_PI, "whirl_hz": sel(br.whirl) / TWO_PI,
                "amplitude_m": sel(br.radius), "phase_rad": sel(br.phase),
                "normal_force_n": np.where(on, sel(br.normal_force), 0.0),
                "friction_force_n": np.where(on, sel(br.friction_force), 0.0),
                "slip_m_per_s": np.where(on, sel(br.slip), np.nan), "twist_rad": sel(br.twist),
                "friction_ratio": np.where(on, sel(br.friction_ratio), np.nan),
                "normal_force_modulation_n": np.where(on, sel(br.fn_modulation), 0.0),
                "max_real_eig_per_s": sel(br.max_real_eig)},
                exists=sel(ch["pressed"]) & sel(ch["friction"]) & sel(ch["no_lift_off"]), stable=sel(ch["stable"]))
    cat = {k: np.concatenate([r[k] for r in rows]) for k in rows[0]}
    data = {}
    for k, (units, long, per) in VARIABLES.items():
        data[k] = (("branch_point", "disc") if per else ("branch_point",), cat[k], {"units": units, "long_name": long})
    data["branch_id"] = (("branch_point",), cat["branch_id"], {
        "units": "1", "long_name": "index of the branch of the point (see the branch coordinate)",
        "flag_values": np.arange(len(names), dtype=np.int16), "flag_meanings": " ".join(names)})
    data["exists"] = (("branch_point",), cat["exists"], {
        "units": "1", "long_name": "the point satisfies its branch's physical conditions",
        "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "no yes"})
    data["clearance_m"] = (("disc",), np.asarray(chain.clearance, float), {"units": "m", "long_name": "radial clearance"})
    data["radius_m"] = (("disc",), np.asarray(chain.radius, float), {"units": "m", "long_name": "disc radius R"})
    data["stable"] = (("branch_point",), cat["stable"], {
        "units": "1", "long_name": "no eigenvalue of the Jacobian in the right half-plane",
        "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "unstable stable"})
    coords = {"branch_point": ("branch_point", np.arange(cat["branch_id"].size), {"units": "1", "long_name": "point index"}),
              "disc": ("disc", np.arange(n), {"units": "1", "long_name": "disc index (0 = top)"}),
              "branch": ("branch", np.array(names, dtype=object), {"long_name": "branch name"})}
    attrs = {"drillwhirl_kind": "branches", "method": METHOD["name"], "assumptions": "; ".join(METHOD["assumptions"]),
             "speed_range_hz": [f_lo, f_hi], "lateral_force_n_json": json.dumps(lateral_force_array(lateral_force_n, n).tolist()),
             "contact_json": json.dumps({"stiffness": chain.contact.stiffness, "damping": chain.contact.damping,
                                         "friction": chain.contact.friction,
                                         "slip_velocity": chain.contact.slip_velocity,
                                         "enabled": bool(chain.contact.enabled)})}
    return xr.Dataset(data, coords=coords, attrs=attrs)
