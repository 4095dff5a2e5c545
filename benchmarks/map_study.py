"""Operating-map study (issue 6): where backward whirl starts, its hysteresis, the safe window.

1. Two-disc model (preset paper-two-disc, mode 1): rotary speed 0.03-0.33 Hz (31) x
   unbalance (eccentric-mass scale) 0.25-2.5 (10), from the quiescent start and from the
   backward-whirl start: backward whirl begins near the first natural frequency
   (0.155 Hz) from rest and, once established, persists far below it (hysteresis).
   The same speeds x friction coefficient 0.05-0.6 (12), both starts.
2. Five-stabiliser string (preset paper-drillstring, mode 1): rotary speed 0.005-0.1 Hz
   (20) x hook load 2.06-3.5 MN (20), both starts: the backward-whirl band follows the
   first natural frequency f_1(H); the safe window is the rest of the map (and, robustly,
   the cells that stay safe from both starts).
3. (``--check-dwell``) the quiescent two-disc map again with twice the dwell: the share of
   cells whose regimes do not change.

Every map is written as netCDF with its figures (``drillwhirl plot`` equivalents) and the
hysteresis figure; the numbers quoted in the docs are printed and saved as JSON.

    python benchmarks/map_study.py --out DIR [--workers N] [--skip-two-disc] [--skip-friction]
                                   [--skip-string] [--check-dwell]
"""
from __future__ import annotations

import argparse
import json
import os
import time
from dataclasses import replace

import numpy as np


def _map(spec, out, name, workers):
    from drillwhirl.map import cells_path, run_map
    from drillwhirl.plots.map import plot_map
    from drillwhirl.netcdf import write_dataset

    path = os.path.join(out, f"{name}.nc")
    t0 = time.perf_counter()
    ds = run_map(spec, cells_path(path), workers=workers, progress=True)
    write_dataset(ds, path)
    plot_map(ds, os.path.join(out, name))
    print(f"  {name}: {ds.attrs['n_cells']} cells, dwell {ds.attrs['dwell_s']:g} s, {time.perf_counter() - t0:.0f} s",
          flush=True)
    return ds


def _bands(ds):
    """Per parameter value: (lowest, highest) speed with backward whirl at any disc."""
    from drillwhirl.map import backward_speed_range

    r = backward_speed_range(ds)
    p = ds.attrs["parameter"]
    return {float(v): (None if np.isnan(lo) else float(lo), None if np.isnan(hi) else float(hi))
            for v, lo, hi in zip(ds[p].values, r["backward_lowest_speed_hz"].values,
                                 r["backward_highest_speed_hz"].values)}


def two_disc(out, workers, check_dwell):
    from drillwhirl.case import load_case
    from drillwhirl.map import MapSpec, coexistence
    from drillwhirl.plots.map import plot_map_pair
    from drillwhirl.regime.classify import NAMES

    case = load_case("paper-two-disc")
    spec = MapSpec(case=case, speeds_hz=tuple(np.round(np.linspace(0.03, 0.33, 31), 4)), parameter="unbalance",
                   values=tuple(np.round(np.linspace(0.25, 2.5, 10), 4)))
    q = _map(spec, out, "two_disc_unbalance_quiescent", workers)
    b = _map(replace(spec, initial="backward-whirl"), out, "two_disc_unbalance_backward", workers)
    plot_map_pair(q, b, os.path.join(out, "two_disc_unbalance"))
    c = coexistence(q, b)
    f1 = float(q["lateral_mode_hz"].values[:, 0].mean())
    res = {"f1_hz": f1, "f1_delta_over_R_hz": f1 * 0.01 / 0.05, "dwell_s": q.attrs["dwell_s"],
           "quiescent_backward_band_hz": _bands(q), "backward_start_backward_band_hz": _bands(b),
           "hysteresis_cells": int(c["hysteresis"].sum()), "cells": int(q.attrs["n_cells"]),
           "regime_counts_quiescent": {NAMES[k]: int((q["worst_regime"] == k).sum()) for k in NAMES},
           "regime_counts_backward": {NAMES[k]: int((b["worst_regime"] == k).sum()) for k in NAMES}}
    onsets = [v[0] for v in res["quiescent_backward_band_hz"].values() if v[0] is not None]
    lows = [v[0] for v in res["backward_start_backward_band_hz"].values() if v[0] is not None]
    res["quiescent_onset_range_hz"] = [min(onsets), max(onsets)] if onsets else None
    res["backward_start_lowest_hz"] = [min(lows), max(lows)] if lows else None
    if check_dwell:
        q2 = _map(replace(spec, dwell_s=2 * q.attrs["dwell_s"]), out, "two_disc_unbalance_quiescent_2x_dwell", workers)
        same = (q2["regime"].values == q["regime"].values).all(axis=-1)
        res["dwell_check_same_regime_fraction"] = float(same.mean())
    return res


def two_disc_friction(out, workers):
    from drillwhirl.case import load_case
    from drillwhirl.map import MapSpec, coexistence
    from drillwhirl.plots.map import plot_map_pair

    spec = MapSpec(case=load_case("paper-two-disc"), speeds_hz=tuple(np.round(np.linspace(0.03, 0.33, 31), 4)),
                   parameter="friction", values=tuple(np.round(np.linspace(0.05, 0.6, 12), 4)))
    q = _map(spec, out, "two_disc_friction_quiescent", workers)
    b = _map(replace(spec, initial="backward-whirl"), out, "two_disc_friction_backward", workers)
    plot_map_pair(q, b, os.path.join(out, "two_disc_friction"))
    c = coexistence(q, b)
    return {"quiescent_backward_band_hz": _bands(q), "backward_start_backward_band_hz": _bands(b),
            "hysteresis_cells": int(c["hysteresis"].sum()), "cells": int(q.attrs["n_cells"]),
            "worst_regimes_quiescent": sorted(set(np.unique(q["worst_regime"].values).tolist())),
            "worst_regimes_backward": sorted(set(np.unique(b["worst_regime"].values).tolist()))}


def string(out, workers):
    from drillwhirl.case import load_case
    from drillwhirl.map import MapSpec, coexistence, safe_intervals
    from drillwhirl.plots.map import plot_map_pair

    case = load_case("paper-drillstring")
    spec = MapSpec(case=case, speeds_hz=tuple(np.round(np.linspace(0.005, 0.1, 20), 5)), parameter="hook_load",
                   values=tuple(np.linspace(2.06e6, 3.5e6, 20)))
    q = _map(spec, out, "string_hook_load_quiescent", workers)
    b = _map(replace(spec, initial="backward-whirl"), out, "string_hook_load_backward", workers)
    plot_map_pair(q, b, os.path.join(out, "string_hook_load"))
    c = coexistence(q, b)
    f1 = q["lateral_mode_hz"].values[:, 0]
    both = (q["safe"].values.astype(bool) & b["safe"].values.astype(bool))
    robust = replace_safe(q, both)
    return {"dwell_s": q.attrs["dwell_s"], "min_hook_load_n": q.attrs.get("min_hook_load_n"),
            "string_weight_n": q.attrs.get("string_weight_n"),
            "f1_hz": {float(h): float(f) for h, f in zip(q["hook_load"].values, f1)},
            "quiescent_backward_band_hz": _bands(q), "backward_start_backward_band_hz": _bands(b),
            "safe_intervals_quiescent_hz": {str(k): v for k, v in safe_intervals(q).items()},
            "safe_intervals_both_starts_hz": {str(k): v for k, v in safe_intervals(robust).items()},
            "safe_cells_quiescent": int(q["safe"].sum()), "safe_cells_both": int(both.sum()),
            "hysteresis_cells": int(c["hysteresis"].sum()), "cells": int(q.attrs["n_cells"])}


def replace_safe(ds, safe):
    out = ds.copy()
    out["safe"] = (ds["safe"].dims, safe.astype(np.int8), ds["safe"].attrs)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--skip-two-disc", action="store_true")
    ap.add_argument("--skip-string", action="store_true")
    ap.add_argument("--skip-friction", action="store_true")
    ap.add_argument("--check-dwell", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    res = {}
    if not a.skip_two_disc:
        res["two_disc"] = two_disc(a.out, a.workers, a.check_dwell)
        print(json.dumps({k: v for k, v in res["two_disc"].items() if "band" not in k}, indent=1), flush=True)
    if not a.skip_friction:
        res["two_disc_friction"] = two_disc_friction(a.out, a.workers)
        print(json.dumps(res["two_disc_friction"], indent=1), flush=True)
    if not a.skip_string:
        res["string"] = string(a.out, a.workers)
        print(json.dumps({k: v for k, v in res["string"].items() if k in ("safe_cells_quiescent", "safe_cells_both",
                                                                          "hysteresis_cells", "dwell_s")}, indent=1))
    with open(os.path.join(a.out, "map_study.json"), "w") as fh:
        json.dump(res, fh, indent=1)


if __name__ == "__main__":
    main()
