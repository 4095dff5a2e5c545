"""The map Dataset: every cell's per-disc reductions, regimes, safety and provenance."""
from __future__ import annotations

import json

import numpy as np
import xarray as xr

from .._version import __version__
from ..model.chain import DiscChain
from ..model.modes import lateral_modes
from ..theory.wall import wall_band_hz, wall_speed_hz
from ..regime.classify import BACKWARD, add_regimes, regime_attrs, worst_regime
from ..sweep.reductions import STEP_VARS as SV
from .cells import STATUS_OK, CellTask
from .incline import BHA_VARS
from .spec import STRING_VARS, MapSpec

__all__ = ["map_dataset"]


def map_dataset(spec: MapSpec, tasks: list[CellTask], chains: list[DiscChain], results: dict[str, dict],
             case_attrs: dict | None = None, provenance: dict | None = None,
             variables: dict | None = None) -> xr.Dataset:
    """The map Dataset from the cell results (``results[key]``).

    Dimensions ``speed`` [Hz], ``<parameter>`` (e.g. ``hook_load`` [N]), ``disc`` and
    ``mode``.  Per cell and disc every per-step reduction of the runner (contact
    fraction, whirl and peak frequency, peak normal force, slip, spin …), ``regime``
    (CF flags) and the bending indicators; per cell ``status``, ``safe`` (no backward whirl
    at any disc), ``worst_regime`` and ``time_step_s``; per parameter value the disc
    ``radius_m``, ``clearance_m``, the lateral natural frequencies ``lateral_mode_hz`` and
    the speeds where the linear unbalance orbit reaches the wall, ``linear_contact_hz``
    (X = δ, the first band ending at ``linear_contact_end_hz``) and
    ``linear_contact_from_rest_hz`` (2X = δ), see
    :mod:`drillwhirl.theory.wall`.
    """
    p = spec.param
    pname = p.name
    S, P = len(spec.speeds_hz), len(spec.values)
    n = chains[0].n
    arr = {k: np.full((S, P, n), np.nan) for k in SV}
    status = np.full((S, P), -1, dtype=np.int8)
    dt = np.full((S, P), np.nan)
    steps = np.zeros((S, P), dtype=np.int64)
    messages = []
    for t in tasks:
        r = results.get(t.key)
        dt[t.i, t.j] = t.options.solver.dt if t.options.solver.dt is not None else np.nan
        if r is None:
            continue
        for k in SV:
            arr[k][t.i, t.j] = r[k]
        status[t.i, t.j] = r["status"]
        steps[t.i, t.j] = r.get("solver_steps", 0)
        if r["status"] != STATUS_OK and r.get("message"):
            messages.append(f"speed {t.speed_hz:g} Hz, {pname} {t.value:g}: {r['message']}")
    data = {}
    for k, (units, long) in SV.items():
        data[k] = (("speed", pname, "disc"), arr[k], {"units": units, "long_name": long})
    data["radius_m"] = ((pname, "disc"), np.array([np.asarray(c.radius, float) for c in chains]),
                        {"units": "m", "long_name": "disc radius R"})
    data["clearance_m"] = ((pname, "disc"), np.array([np.asarray(c.clearance, float) for c in chains]),
                           {"units": "m", "long_name": "radial clearance delta"})
    if any(c.has_lateral_force for c in chains):       # gravity: the low-side regime needs it
        data["lateral_force_n"] = ((pname, "disc"), np.array([np.hypot(c.force_x, c.force_y) for c in chains]),
                                   {"units": "N", "long_name": "constant lateral force on the disc (its weight "
                                    "component toward the low side)"})
    modes = np.array([lateral_modes(c).frequency_hz for c in chains])
    data["lateral_mode_hz"] = ((pname, "mode"), modes,
                               {"units": "Hz", "long_name": "lateral natural frequency of the chain without contact"})
    band = np.array([wall_band_hz(c) for c in chains])
    data["linear_contact_hz"] = ((pname,), band[:, 0], {
        "units": "Hz", "long_name": "lowest speed at which the steady linear unbalance orbit reaches the clearance "
        "(X = delta at some disc; NaN: never)"})
    data["linear_contact_end_hz"] = ((pname,), band[:, 1], {
        "units": "Hz", "long_name": "speed at which the steady linear unbalance orbit falls below the clearance again "
        "(end of the first band from linear_contact_hz)"})
    data["linear_contact_from_rest_hz"] = ((pname,), np.array([wall_speed_hz(c, 2.0) for c in chains]), {
        "units": "Hz", "long_name": "lowest speed at which twice the linear unbalance orbit reaches the clearance "
        "(2X = delta: the most a start from rest can reach; NaN: never)"})
    for k, v in (variables or {}).items():
        if k == "critical_speed_hz":
            data[k] = ((pname, "critical_line"), np.asarray(v, float),
                       {"units": "Hz", "long_name": "critical rotary speed of the critical-speed analysis (labels in "
                        "attrs critical_line_labels)"})
            continue
        units, long = STRING_VARS[k] if k in STRING_VARS else BHA_VARS[k]
        data[k] = ((pname,), np.asarray(v, float), {"units": units, "long_name": long})
    data["status"] = (("speed", pname), status,
                      {"units": "1", "long_name": "cell status", "flag_values": np.array([-1, 0, 1], dtype=np.int8),
                       "flag_meanings": "missing ok diverged"})
    data["time_step_s"] = (("speed", pname), dt, {"units": "s", "long_name": "integrator time step of the cell"})
    data["solver_steps"] = (("speed", pname), steps, {"units": "1", "long_name": "accepted integrator steps"})
    names = chains[0].disc_names()
    coords = {
        "speed": ("speed", np.asarray(spec.speeds_hz, float), {"units": "Hz", "long_name": "rotary (drive) speed"}),
        pname: (pname, np.asarray(spec.values, float), {"units": p.units, "long_name": p.long_name}),
        "disc": ("disc", np.arange(n), {"units": "1", "long_name": "disc index (0 = top)"}),
        "disc_name": ("disc", np.array(names, dtype=object), {"long_name": "disc name"}),
        "mode": ("mode", np.arange(1, n + 1), {"units": "1", "long_name": "lateral mode number"}),
    }
    ds = xr.Dataset(data, coords=coords)
    ds = add_regimes(ds, spec.thresholds)
    reg = ds["regime"].transpose("speed", pname, "disc").values
    backward = np.isin(reg, BACKWARD).any(axis=-1)
    safe = ((status == STATUS_OK) & ~backward).astype(np.int8)
    ds["backward_whirl_discs"] = (("speed", pname), np.isin(reg, BACKWARD).sum(axis=-1).astype(np.int8),
                                  {"units": "1", "long_name": "number of discs in backward whirl"})
    ds["safe"] = (("speed", pname), safe,
                  {"units": "1", "long_name": "safe operating point: the cell ran and no disc whirls backward",
                   "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "unsafe safe"})
    wattrs = regime_attrs(spec.thresholds)
    wattrs["long_name"] = "most harmful regime over the discs"
    ds["worst_regime"] = (("speed", pname), worst_regime(reg, axis=-1), wattrs)
    c = spec.case
    opts = tasks[0].options
    attrs = {
        "drillwhirl_kind": "map",
        "drillwhirl_version": __version__,
        "title": f"drillwhirl operating map of {c.name}: rotary speed x {pname}",
        "case": c.name,
        "case_source": getattr(c, "source", ""),
        "case_kind": c.kind,
        "parameter": pname,
        "parameter_units": p.units,
        "parameter_long_name": p.long_name,
        "initial": spec.initial,
        "initial_offset_fraction": float(spec.initial_offset_fraction),
        "dwell_s": spec.dwell(),
        "settle_fraction": opts.spectrum.settle_fraction,
        "spectrum_resolution_hz": opts.spectrum.resolution_hz(spec.dwell()),
        "samples_per_s": opts.samples_per_s,
        "solver_method": opts.solver.method,
        "n_disc": n,
        "n_cells": S * P,
        "completed_cells": int(np.sum(status >= 0)),
        "diverged_cells": int(np.sum(status == 1)),
        "regime_thresholds_json": json.dumps(spec.thresholds.to_dict(), sort_keys=True),
        "run_options_json": json.dumps(opts.to_dict(), sort_keys=True, default=str),
        "safe_definition": "a cell is safe when it ran and no disc is in backward whirl (rolling or slipping)",
        "initial_condition": ("quiescent: discs at rest at initial_offset_fraction x clearance from the axis, "
                              "spinning with the drive" if spec.initial == "quiescent" else
                              "backward-whirl: discs on the wall, rolling backwards without slip"),
    }
    if spec.excite_mode is not None:
        attrs["excite_mode"] = int(spec.excite_mode)
    if spec.stabilisers is not None:
        attrs["stabilisers"] = int(spec.stabilisers)
    if messages:
        attrs["diverged_json"] = json.dumps(messages)
    for k, v in (case_attrs or {}).items():
        attrs.setdefault(k, v)
    attrs["provenance_json"] = json.dumps(provenance or {}, sort_keys=True, default=str)
    ds.attrs.update(attrs)
    return ds
