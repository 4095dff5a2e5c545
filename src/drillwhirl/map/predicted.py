"""Theory beside the simulated map: the predicted regime of every cell
(:func:`drillwhirl.theory.predict_map`), its agreement with the simulated regime, and the
predicted map alone (``drillwhirl map --predict-only``: no time integration, seconds for
10⁴ cells).

The prediction is made for exactly the map's chains, speeds and start (``initial``), with
the start from rest run for the map's dwell from its initial offset.  Agreement is counted
on the most harmful regime over the discs, with rolling and slipping backward whirl as
one regime (the map's ``safe`` distinction); a disagreeing cell lies **on a boundary**
when a one-step shift of either map reconciles it (:func:`drillwhirl.theory.agreement`).
"""
from __future__ import annotations

import json

import numpy as np
import xarray as xr

from .._version import __version__
from ..model.modes import lateral_modes
from ..model.chain import DiscChain
from ..theory import ScreenCriteria, agreement, predict_map
from .spec import MapSpec, map_chains

__all__ = ["add_prediction", "predict_cells", "predicted_map"]


def _criteria(spec: MapSpec) -> ScreenCriteria:
    return ScreenCriteria(dwell_s=spec.dwell(), initial_offset_fraction=spec.initial_offset_fraction)


def _predict(spec: MapSpec, chains: list[DiscChain]) -> xr.Dataset:
    p = spec.param
    return predict_map(chains, np.asarray(spec.speeds_hz, float), spec.initial, parameter=p.name,
                       values=np.asarray(spec.values, float), units=p.units, long_name=p.long_name,
                       criteria=_criteria(spec))


def predicted_map(spec: MapSpec) -> xr.Dataset:
    """The predicted map of ``spec`` alone: regimes over (speed, parameter, disc), the most
    harmful one over the discs, ``safe`` (no predicted backward whirl), the chains' radius,
    clearance and lateral frequencies (the figures' guides) and the case attrs."""
    chains, case_attrs, variables = map_chains(spec)
    ds = _predict(spec, chains)
    pname = spec.param.name
    worst = ds["predicted_worst_regime"].values
    ds["safe"] = (("speed", pname), (~np.isin(worst, (3, 4))).astype(np.int8),
                  {"units": "1", "long_name": "predicted safe operating point: no disc whirls backward",
                   "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "unsafe safe"})
    ds["radius_m"] = ((pname, "disc"), np.array([np.asarray(c.radius, float) for c in chains]),
                      {"units": "m", "long_name": "disc radius R"})
    ds["clearance_m"] = ((pname, "disc"), np.array([np.asarray(c.clearance, float) for c in chains]),
                         {"units": "m", "long_name": "radial clearance delta"})
    ds["lateral_mode_hz"] = ((pname, "mode"), np.array([lateral_modes(c).frequency_hz for c in chains]),
                             {"units": "Hz", "long_name": "lateral natural frequency of the chain without contact"})
    ds = ds.assign_coords(mode=("mode", np.arange(1, chains[0].n + 1), {"units": "1", "long_name": "lateral mode"}))
    for k, v in (variables or {}).items():
        dims = (pname, "critical_line") if k == "critical_speed_hz" else (pname,)
        ds[k] = (dims, np.asarray(v, float), {"units": "Hz" if k == "critical_speed_hz" else "", "long_name": k})
    ds.attrs.update({k: v for k, v in case_attrs.items() if k not in ds.attrs})
    ds.attrs.update({"drillwhirl_version": __version__, "case": spec.case.name, "case_kind": spec.case.kind,
                     "dwell_s": spec.dwell(), "initial_offset_fraction": float(spec.initial_offset_fraction),
                     "n_cells": int(worst.size),
                     "title": f"drillwhirl predicted map of {spec.case.name}: rotary speed x {pname} (theory)"})
    return ds


def predict_cells(spec: MapSpec, chains: list[DiscChain]) -> xr.Dataset:
    """The theory's prediction of every cell of ``spec`` (what :func:`add_prediction`
    merges); it does not depend on the simulated cells, so it can be computed beside them."""
    return _predict(spec, chains)


def add_prediction(ds: xr.Dataset, spec: MapSpec, chains: list[DiscChain], pred: xr.Dataset | None = None) -> xr.Dataset:
    """``ds`` (a simulated map) with ``predicted_regime``, ``predicted_worst_regime``,
    ``predicted_drop_hz``, ``prediction_agrees`` (1 where the most harmful regimes agree)
    and the agreement summary in ``attrs["prediction_agreement_json"]``.  ``pred``: the
    :func:`predict_cells` of ``spec`` if already computed."""
    if pred is None:
        pred = _predict(spec, chains)
    pname = spec.param.name
    sim = ds["worst_regime"].transpose("speed", pname).values
    q = pred["predicted_worst_regime"].transpose("speed", pname).values
    ok = ds["status"].transpose("speed", pname).values == 0
    summary = agreement(np.where(ok, sim, q), q)
    s, pq = sim.astype(np.int64).copy(), q.astype(np.int64).copy()
    s[s == 4], pq[pq == 4] = 3, 3
    out = ds.assign({k: pred[k] for k in ("predicted_regime", "predicted_worst_regime", "predicted_drop_hz")})
    out["prediction_agrees"] = (("speed", pname), (s == pq).astype(np.int8),
                                {"units": "1", "long_name": "the predicted most harmful regime equals the simulated "
                                 "one (rolling and slipping backward whirl as one)"})
    out.attrs.update(ds.attrs)
    out.attrs["prediction_method"] = pred.attrs["method"]
    out.attrs["prediction_agree_fraction"] = float(summary["agree_fraction"])
    out.attrs["prediction_agreement_json"] = json.dumps({k: v for k, v in summary.items()}, sort_keys=True)
    return out
