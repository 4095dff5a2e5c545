"""Predicted against simulated regimes and boundaries of the two-disc preset (issue 13).

    python benchmarks/theory_study.py --out DIR [--workers N] [--only NAME ...]

Computes (and caches in DIR, so a rerun only assembles the tables):

* the four simulated maps of docs/maps.md — speed 0.03-0.33 Hz (31) × unbalance
  ×0.25-×2.5 (10) and × friction μ_d 0.05-0.6 (12), from rest and from backward whirl,
  1000 s per cell — and the predicted maps of :func:`drillwhirl.theory.predict_map` on the
  same grids; per map the agreement (cells where predicted = simulated regime, with the
  predicted rolling/slipping distinction merged into "backward whirl" as in the map's
  ``safe`` variable, and separately with the full codes) and every disagreement with its
  distance (in grid steps) to the nearest predicted boundary;
* the drop speed at V_0 = 1e-3 and 1e-2 m/s: backward-whirl-start cells every 0.0005 Hz
  around the predicted drop, the lowest speed that still whirls backward;
* the mode-1 forward contact onset: a run-up at the paper's step (0.0016 Hz, 500 s dwell)
  from four steps below the predicted onset, the first step with continuous contact.

Writes DIR/theory_study.json and prints the tables quoted in docs/theory.md.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np

MAPS = {
    "unbalance_quiescent": ("unbalance", np.linspace(0.25, 2.5, 10), "quiescent"),
    "unbalance_backward": ("unbalance", np.linspace(0.25, 2.5, 10), "backward-whirl"),
    "friction_quiescent": ("friction", np.linspace(0.05, 0.6, 12), "quiescent"),
    "friction_backward": ("friction", np.linspace(0.05, 0.6, 12), "backward-whirl"),
}
SPEEDS = np.round(np.linspace(0.03, 0.33, 31), 6)


def simulated_map(name: str, out: str, workers: int | None):
    import xarray as xr

    from drillwhirl.case import load_case
    from drillwhirl.map import MapSpec, run_map
    from drillwhirl.netcdf import write_dataset

    path = os.path.join(out, f"sim_{name}.nc")
    if os.path.exists(path):
        return xr.load_dataset(path)
    param, values, initial = MAPS[name]
    spec = MapSpec(case=load_case("paper-two-disc"), speeds_hz=tuple(float(s) for s in SPEEDS), parameter=param,
                   values=tuple(float(v) for v in values), initial=initial, dwell_s=1000.0)
    t0 = time.perf_counter()
    ds = run_map(spec, os.path.join(out, f"sim_{name}.cells"), serial=workers is None, workers=workers)
    ds.attrs["study_wall_s"] = time.perf_counter() - t0
    write_dataset(ds, path)
    return ds


def predicted_map(name: str):
    from drillwhirl.case import load_case
    from drillwhirl.map.params import get_parameter
    from drillwhirl.theory import predict_map

    param, values, initial = MAPS[name]
    base = load_case("paper-two-disc").chain
    p = get_parameter(param)
    chains = [p.apply(base, float(v)) for v in values]
    return predict_map(chains, SPEEDS, initial=initial, parameter=param, values=values)


def compare(sim, pred, param: str) -> dict:
    from drillwhirl.theory.screen import agreement

    s = sim["worst_regime"].transpose("speed", param).values
    q = pred["predicted_worst_regime"].transpose("speed", param).values
    out = agreement(s, q)
    out["exact_codes"] = {k: v for k, v in agreement(s, q, merge_backward=False).items() if k != "disagreements"}
    out["table"] = {"speeds_hz": sim["speed"].values.tolist(), "values": sim[param].values.tolist(),
                    "simulated": s.tolist(), "predicted": q.tolist()}
    return out


def drop_scan(v0: float, out: str) -> dict:
    """Backward-whirl-start cells every 0.0005 Hz from 0.85 to 1.15 × the predicted drop."""
    from drillwhirl.case import load_case
    from drillwhirl.integrate.solver import SolverOptions
    from drillwhirl.model.stability import auto_time_step
    from drillwhirl.sweep.programme import hold
    from drillwhirl import RunOptions, run_programme
    from drillwhirl.regime.classify import BACKWARD, regimes
    from drillwhirl.theory import predict

    path = os.path.join(out, f"drop_{v0:g}.json")
    if os.path.exists(path):
        with open(path) as fh:
            return json.load(fh)
    chain = load_case("paper-two-disc").chain.with_contact(slip_velocity=v0)
    pr = predict(chain, speeds_hz=(0.01, 0.4))
    drop = pr["drop_hz"]
    speeds = np.round(np.arange(0.85 * drop, 1.15 * drop, 0.0005), 5)
    rows = []
    for f in speeds:
        opts = RunOptions(solver=SolverOptions("rk4", dt=auto_time_step(chain, float(f))), initial="backward-whirl")
        ds = run_programme(chain, hold(float(f), 1000.0), opts)
        reg = regimes(ds).values[0]
        rows.append({"speed_hz": float(f), "regime": [int(r) for r in reg],
                     "whirl_hz": ds.whirl_hz.values[0].tolist(), "contact_fraction": ds.contact_fraction.values[0].tolist()})
    bw = [r["speed_hz"] for r in rows if any(c in BACKWARD for c in r["regime"])]
    res = {"slip_velocity_m_per_s": v0, "predicted_drop_hz": drop, "scan_step_hz": 0.0005,
           "simulated_lowest_backward_hz": min(bw) if bw else None, "cells": rows}
    with open(path, "w") as fh:
        json.dump(res, fh, indent=1)
    return res


def onset_runup(out: str) -> dict:
    """Run-up at the paper's step from four steps below the predicted onset."""
    from drillwhirl.case import load_case
    from drillwhirl.sweep.programme import SweepSpec
    from drillwhirl.study import run_case_sweep
    from drillwhirl.theory import predict

    path = os.path.join(out, "onset.json")
    if os.path.exists(path):
        with open(path) as fh:
            return json.load(fh)
    case = load_case("paper-two-disc")
    pr = predict(case.chain, speeds_hz=(0.01, 0.4))
    onset = min(v for v in pr["forward_contact_onset_hz"] if v is not None)
    step = 0.0016
    start = 0.096 + step * math.floor((onset - 0.096) / step - 4)     # on the paper's grid
    spec = SweepSpec(start_hz=start, stop_hz=start + 8 * step, step_hz=step, dwell_s=500.0, direction="up")
    ds = run_case_sweep(case, excite_mode=1, spec=spec)
    cf = ds.contact_fraction.values
    k = next((k for k in range(cf.shape[0]) if np.all(cf[k] >= 0.99)), None)
    res = {"predicted_onset_hz": onset, "paper_step_hz": step, "speeds_hz": ds.speed_hz.values.tolist(),
           "contact_fraction": cf.tolist(), "simulated_continuous_contact_hz": None if k is None else
           float(ds.speed_hz.values[k])}
    with open(path, "w") as fh:
        json.dump(res, fh, indent=1)
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--workers", type=int, default=None, help="Dask workers for the simulated maps (default: serial)")
    ap.add_argument("--only", nargs="*", default=None, help="maps/onset/drop to compute (default: all)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    todo = a.only or list(MAPS) + ["onset", "drop"]
    report = {}
    for name in MAPS:
        if name not in todo:
            continue
        sim = simulated_map(name, a.out, a.workers)
        t0 = time.perf_counter()
        pred = predicted_map(name)
        tp = time.perf_counter() - t0
        pred.to_netcdf(os.path.join(a.out, f"pred_{name}.nc"))
        c = compare(sim, pred, MAPS[name][0])
        c["predict_wall_s"] = tp
        c["simulate_wall_s"] = float(sim.attrs.get("study_wall_s", float("nan")))
        report[name] = c
        print(f"{name}: agreement {c['agree_fraction']:.3f} ({c['agree']}/{c['cells']}), "
              f"off-boundary disagreements {c['off_boundary']} (strict: {c['off_predicted_boundary']}), "
              f"exact codes {c['exact_codes']['agree']}/{c['cells']}; predicted in {tp:.2f} s, "
              f"simulated in {c['simulate_wall_s']:.0f} s", flush=True)
    if "onset" in todo:
        report["onset"] = onset_runup(a.out)
        print("onset", {k: v for k, v in report["onset"].items() if k.endswith("_hz")}, flush=True)
    if "drop" in todo:
        report["drop"] = [drop_scan(v, a.out) for v in (1e-3, 1e-2)]
        for d in report["drop"]:
            print("drop", {k: v for k, v in d.items() if k != "cells"}, flush=True)
    with open(os.path.join(a.out, "theory_study.json"), "w") as fh:
        json.dump(report, fh, indent=1, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())
