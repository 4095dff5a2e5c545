"""Benchmark: the 8-1/2 in preset BHA's operating map, rpm x WOB (17 x 9 cells), on the
local Dask cluster (2 workers), from rest; target <= 5 min wall on the 2-core machine.

    python benchmarks/bench_bha_map.py [--out DIR] [--workers 2]

Runs ``drillwhirl map bha-8.5in-vertical --speeds 40rpm:200rpm:17 --weights-on-bit
5klbf:29klbf:9`` through the library (the same path), writes the map and its figures and
prints the wall time, the cells' summed CPU time and the regime counts.  The preset's
listed components buoy to 30.5 klbf, so the WOB axis stops at 29 klbf (the preset's
own 15 klbf is its middle).
"""
from __future__ import annotations

import argparse
import json
import logging
import tempfile
import time
from pathlib import Path

import numpy as np

from drillwhirl.case import load_case
from drillwhirl.map import MapSpec, run_map
from drillwhirl.netcdf import write_dataset
from drillwhirl.plots import plot_dataset
from drillwhirl.regime.classify import regime_counts
from drillwhirl.units import parse_range

TARGET_S = 300.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--case", default="bha-8.5in-vertical")
    ap.add_argument("--weights-on-bit", default="5klbf:29klbf:9")
    args = ap.parse_args()
    logging.getLogger("distributed").setLevel(logging.ERROR)
    out = Path(args.out or tempfile.mkdtemp(prefix="bench-bha-map-"))
    out.mkdir(parents=True, exist_ok=True)
    lo, hi, n = parse_range(args.weights_on_bit, "force", "--weights-on-bit")
    case = load_case(args.case)
    spec = MapSpec(case=case, speeds_hz=tuple(np.linspace(40.0, 200.0, 17) / 60.0), parameter="weight_on_bit",
                   values=tuple(np.linspace(lo, hi, n)))
    t0 = time.perf_counter()
    ds = run_map(spec, out / "map.cells", workers=args.workers)
    wall = time.perf_counter() - t0
    write_dataset(ds, out / "map.nc")
    figs = plot_dataset(ds, out / "figures")
    prov = json.loads(ds.attrs["provenance_json"])
    res = {"case": args.case, "cells": int(ds.attrs["n_cells"]), "computed": prov["computed"],
           "workers": prov.get("workers"), "wall_s": round(wall, 1), "cells_cpu_s": round(prov["cell_wall_s"], 1),
           "dwell_s": ds.attrs["dwell_s"], "stations": int(ds.sizes["disc"]),
           "diverged_cells": int(ds.attrs["diverged_cells"]), "safe_cells": int(ds["safe"].values.sum()),
           "worst_regimes": regime_counts(ds["worst_regime"].values), "target_s": TARGET_S,
           "met": wall <= TARGET_S, "figures": [str(p) for p in figs]}
    (out / "bench_bha_map.json").write_text(json.dumps(res, indent=2))
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
