r"""Per-stabiliser contact onset of a sweep Dataset (which stabiliser touches first, and when).

Reads only the sweep Dataset contract (:mod:`drillwhirl.sweep.dataset`):
``rho_over_clearance(time, disc)``, ``drive_speed_hz(time)``, ``step_of_time(time)``,
``contact_fraction(step, disc)``, ``rho_max_over_clearance(step, disc)``, ``speed_hz(step)``,
``step_start_s(step)``.  Returns, per disc:

* ``contact_onset_time_s`` -- first saved sample with :math:`\rho/\delta > 1` (the wall
  pushes only there) (s; NaN if the disc never touches).  The saved series is a
  decimation of the integrator output, so the resolution is one saved interval
  (attr ``contact_onset_resolution_s``); an impact shorter than that can be missed;
* ``contact_onset_speed_hz`` -- drive speed at that sample (Hz);
* ``contact_onset_step`` -- its speed step (-1 if none);
* ``contact_order`` -- 1 for the first disc to touch, 2 for the next, ... (discs touching
  at the same sample share a rank); 0 = never;
* ``sustained_contact_speed_hz`` / ``sustained_contact_time_s`` -- speed and start time of
  the first step whose analysed part has ``contact_fraction >= sustained_fraction``
  (default 0.9) (NaN if none);
* ``max_penetration_over_clearance`` -- :math:`\max(\rho - \delta)/\delta` over the run.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

__all__ = ["SUSTAINED_FRACTION", "contact_onsets", "order_text"]

#: Contact fraction above which a step counts as sustained contact.
SUSTAINED_FRACTION = 0.9


def _rank(times: np.ndarray) -> np.ndarray:
    order = np.zeros(times.size, dtype=np.int64)
    ok = np.isfinite(times)
    if ok.any():
        uniq = np.unique(times[ok])
        order[ok] = np.searchsorted(uniq, times[ok]) + 1
    return order


def contact_onsets(ds: xr.Dataset, sustained_fraction: float = SUSTAINED_FRACTION) -> xr.Dataset:
    """Contact onset variables of a sweep Dataset (see the module docstring).

    Returns
    -------
    xarray.Dataset
        Variables over ``disc`` plus attrs ``contact_onset_resolution_s`` and
        ``contact_order_text``.
    """
    nd = ds.sizes["disc"]
    t = ds["time"].values
    rho = ds["rho_over_clearance"].values.reshape(-1, nd)
    spd = ds["drive_speed_hz"].values
    stp = ds["step_of_time"].values
    onset_t = np.full(nd, np.nan)
    onset_f = np.full(nd, np.nan)
    onset_k = np.full(nd, -1, dtype=np.int64)
    for i in range(nd):
        hit = np.flatnonzero(rho[:, i] > 1.0)
        if hit.size:
            j = int(hit[0])
            onset_t[i], onset_f[i], onset_k[i] = t[j], spd[j], int(stp[j])
    cf = ds["contact_fraction"].values.reshape(-1, nd)
    sus_f = np.full(nd, np.nan)
    sus_t = np.full(nd, np.nan)
    for i in range(nd):
        k = np.flatnonzero(cf[:, i] >= sustained_fraction)
        if k.size:
            sus_f[i] = float(ds["speed_hz"].values[k[0]])
            sus_t[i] = float(ds["step_start_s"].values[k[0]])
    rmax = ds["rho_max_over_clearance"].values.reshape(-1, nd)
    pen = np.clip(np.nanmax(rmax, axis=0) - 1.0, 0.0, None) if rmax.size else np.zeros(nd)
    order = _rank(onset_t)
    res = float(np.median(np.diff(t))) if t.size > 1 else float("nan")
    d = ("disc",)
    out = xr.Dataset(
        {
            "contact_onset_time_s": (d, onset_t, {"units": "s", "long_name": "time of the first wall contact "
                                                  "(rho/delta > 1 in the saved series)"}),
            "contact_onset_speed_hz": (d, onset_f, {"units": "Hz", "long_name": "drive speed at the first wall contact"}),
            "contact_onset_step": (d, onset_k, {"units": "1", "long_name": "speed step of the first wall contact "
                                                "(-1: never)"}),
            "contact_order": (d, order, {"units": "1", "long_name": "order of first contact (1 = first; equal "
                                         "ranks touch at the same sample; 0 = never)"}),
            "sustained_contact_speed_hz": (d, sus_f, {"units": "Hz", "long_name": f"speed of the first step with "
                                                      f"contact fraction >= {sustained_fraction:g}"}),
            "sustained_contact_time_s": (d, sus_t, {"units": "s", "long_name": f"start of the first step with "
                                                    f"contact fraction >= {sustained_fraction:g}"}),
            "max_penetration_over_clearance": (d, pen, {"units": "1", "long_name": "largest wall penetration "
                                                         "(rho - delta)/delta over the run"}),
        },
        coords={"disc": ds["disc"].values},
    )
    names = ds["disc_name"].values if "disc_name" in ds else np.array([f"disc {i + 1}" for i in range(nd)])
    out.attrs["contact_onset_resolution_s"] = res
    out.attrs["sustained_contact_fraction"] = float(sustained_fraction)
    out.attrs["contact_order_text"] = order_text(out, names)
    return out


def order_text(onsets: xr.Dataset, names) -> str:
    """``"1: name at t s, f Hz; 2: ..."`` in contact order; ``"no contact"`` if none."""
    order = onsets["contact_order"].values
    idx = [i for i in np.argsort(np.where(order > 0, order, np.iinfo(np.int64).max), kind="stable") if order[i] > 0]
    if not idx:
        return "no contact"
    t = onsets["contact_onset_time_s"].values
    f = onsets["contact_onset_speed_hz"].values
    return "; ".join(f"{order[i]}: {names[i]} at {t[i]:.1f} s, {f[i]:.4g} Hz" for i in idx)
