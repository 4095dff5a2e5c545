"""Reading maps: where backward whirl starts, the safe window, coexisting states.

Functions take map Datasets (:func:`drillwhirl.map.run.run_map`) and return DataArrays,
Datasets or plain summaries; they compute no dynamics.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..errors import InputError
from ..regime.classify import BACKWARD, regime_attrs


def _param(ds: xr.Dataset) -> str:
    if ds.attrs.get("drillwhirl_kind") != "map":
        raise InputError("dataset", ds.attrs.get("drillwhirl_kind"), "a drillwhirl map Dataset")
    return str(ds.attrs["parameter"])


def backward_any(ds: xr.Dataset) -> xr.DataArray:
    """1 where at least one disc whirls backward (rolling or slipping), per (speed, parameter)."""
    p = _param(ds)
    return (ds["backward_whirl_discs"] > 0).astype(np.int8).transpose("speed", p)


def backward_speed_range(ds: xr.Dataset) -> xr.Dataset:
    """Per parameter value, the lowest and highest speed [Hz] with backward whirl at any disc
    (NaN when none), and the number of such cells."""
    p = _param(ds)
    bw = backward_any(ds).values.astype(bool)
    sp = ds["speed"].values
    lo = np.array([sp[bw[:, j]].min() if bw[:, j].any() else np.nan for j in range(bw.shape[1])])
    hi = np.array([sp[bw[:, j]].max() if bw[:, j].any() else np.nan for j in range(bw.shape[1])])
    return xr.Dataset({
        "backward_lowest_speed_hz": ((p,), lo, {"units": "Hz", "long_name": "lowest speed with backward whirl"}),
        "backward_highest_speed_hz": ((p,), hi, {"units": "Hz", "long_name": "highest speed with backward whirl"}),
        "backward_cells": ((p,), bw.sum(axis=0).astype(np.int64), {"units": "1",
                                                                    "long_name": "cells with backward whirl"}),
    }, coords={p: ds[p]})


def safe_intervals(ds: xr.Dataset) -> dict[float, list[tuple[float, float]]]:
    """Per parameter value, the runs of consecutive safe speeds as (first, last) [Hz]."""
    p = _param(ds)
    safe = ds["safe"].transpose("speed", p).values.astype(bool)
    sp = ds["speed"].values
    out = {}
    for j, v in enumerate(ds[p].values):
        runs, start = [], None
        for i in range(sp.size):
            if safe[i, j] and start is None:
                start = i
            if start is not None and (i == sp.size - 1 or not safe[i + 1, j]):
                runs.append((float(sp[start]), float(sp[i])))
                start = None
        out[float(v)] = runs
    return out


def coexistence(a: xr.Dataset, b: xr.Dataset) -> xr.Dataset:
    """Compare two maps of the same grid from different initial conditions.

    Returns ``worst_a``, ``worst_b`` (most harmful regime over the discs), ``differs`` (1
    where some disc ends in a different regime: coexisting states) and ``hysteresis`` (1
    where ``b`` whirls backward at some disc and ``a`` does not), over (speed, parameter).
    """
    p = _param(a)
    if _param(b) != p or a.sizes != b.sizes or not np.allclose(a["speed"], b["speed"]) \
            or not np.allclose(a[p], b[p]):
        raise InputError("maps", f"{a.attrs.get('initial')} / {b.attrs.get('initial')}", "two maps of the same grid")
    ra = a["regime"].transpose("speed", p, "disc").values
    rb = b["regime"].transpose("speed", p, "disc").values
    differs = (ra != rb).any(axis=-1).astype(np.int8)
    hyst = (np.isin(rb, BACKWARD).any(axis=-1) & ~np.isin(ra, BACKWARD).any(axis=-1)).astype(np.int8)
    wa = regime_attrs()
    return xr.Dataset({
        "worst_a": (("speed", p), a["worst_regime"].transpose("speed", p).values,
                    dict(wa, long_name=f"most harmful regime, start {a.attrs.get('initial')}")),
        "worst_b": (("speed", p), b["worst_regime"].transpose("speed", p).values,
                    dict(wa, long_name=f"most harmful regime, start {b.attrs.get('initial')}")),
        "differs": (("speed", p), differs, {"units": "1", "long_name": "some disc ends in a different regime"}),
        "hysteresis": (("speed", p), hyst, {"units": "1", "long_name":
                                            f"backward whirl from the {b.attrs.get('initial')} start only"}),
    }, coords={"speed": a["speed"], p: a[p]},
        attrs={"initial_a": str(a.attrs.get("initial")), "initial_b": str(b.attrs.get("initial")),
               "parameter": p, "drillwhirl_kind": "map_comparison"})
