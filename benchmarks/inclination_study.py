"""The inclination study (docs/inclination.md): gravity against backward whirl.

    python benchmarks/inclination_study.py --out DIR [--workers 2] [--skip-bha]

1. Two-disc preset with gravity (each disc weighs (M + m) g = 10.30 N, no buoyancy):
   speed × inclination map started in backward whirl, 0-3° in 0.25° steps (the edge of
   the backward-whirl region to 0.25°), its trend, and the static force-balance bound
   M̃(R/δ)²Ω²δ − (Kδ)ᵢ > W sin α at every speed; the same map from rest.
2. The 8-1/2 in preset BHA: rpm × WOB from rest (benchmarks/bench_bha_map.py's map), with
   the critical speeds on the figure.

Writes the maps (netCDF), the figures, ``inclination_study.json`` and
``inclination_study.md`` (the tables of docs/inclination.md) into DIR.
"""
from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path

import numpy as np

from drillwhirl.case import load_case
from drillwhirl.cluster import close_client, open_client
from drillwhirl.map import MapSpec, run_map
from drillwhirl.netcdf import write_dataset
from drillwhirl.plots import plot_dataset
from drillwhirl.plots.map import plot_map_pair
from drillwhirl.regime.classify import NAMES, regime_counts
from drillwhirl.report.claims_incline import inclination_claims, inclination_edges
from drillwhirl.theory import friction_gravity_bound_deg, rolling_wall_force_n, static_gravity_bound_deg

SPEEDS = tuple(np.round(np.arange(0.06, 0.3201, 0.02), 4))
INCLINATIONS = tuple(np.round(np.arange(0.0, 3.001, 0.25), 4))


def two_disc(out: Path, client) -> dict:
    case = load_case("paper-two-disc")
    res = {}
    maps = {}
    for start in ("backward-whirl", "quiescent"):
        spec = MapSpec(case=case, speeds_hz=SPEEDS, parameter="inclination", values=INCLINATIONS, initial=start)
        t0 = time.perf_counter()
        ds = run_map(spec, client=client)
        write_dataset(ds, out / f"two_disc_inclination_{start}.nc")
        maps[start] = ds
        res[f"wall_s_{start}"] = round(time.perf_counter() - t0, 1)
        plot_dataset(ds, out / f"figures_two_disc_{start}")
    plot_map_pair(maps["quiescent"], maps["backward-whirl"], out, "two_disc_inclination_pair.png")
    bw = maps["backward-whirl"]
    bound = static_gravity_bound_deg(case.chain, SPEEDS, case.weights_n)
    res["edges"] = inclination_edges(bw)
    res["static_bound_deg"] = bound.tolist()
    res["friction_bound_deg"] = friction_gravity_bound_deg(case.chain, SPEEDS, case.weights_n).tolist()
    res["rolling_wall_force_n"] = rolling_wall_force_n(case.chain, SPEEDS).min(axis=1).tolist()
    res["weight_n"] = case.weights_n.tolist()
    res["claims"] = [c.as_dict() for c in inclination_claims(bw, bound)]
    worst = bw["worst_regime"].transpose("speed", "inclination").values
    res["regimes_backward_start"] = [[NAMES[int(c)] for c in row] for row in worst]
    res["regimes_rest"] = [[NAMES[int(c)] for c in row]
                           for row in maps["quiescent"]["worst_regime"].transpose("speed", "inclination").values]
    # what the orbit does near the edge: min/max wall force and contact fraction over the discs
    for k in ("contact_fraction", "mean_normal_force_n", "max_normal_force_n", "whirl_hz"):
        res[k] = bw[k].transpose("speed", "inclination", "disc").values.tolist()
    return res


def bha(out: Path, client) -> dict:
    case = load_case("bha-8.5in-vertical")
    spec = MapSpec(case=case, speeds_hz=tuple(np.linspace(40.0, 200.0, 17) / 60.0), parameter="weight_on_bit",
                   values=tuple(np.linspace(5.0, 29.0, 9) * 4448.2216152605))
    t0 = time.perf_counter()
    ds = run_map(spec, client=client)
    wall = time.perf_counter() - t0
    write_dataset(ds, out / "bha_8.5in_rpm_wob.nc")
    plot_dataset(ds, out / "figures_bha")
    worst = ds["worst_regime"].transpose("speed", "weight_on_bit").values
    return {"wall_s": round(wall, 1), "stations": ds["disc_name"].values.tolist(),
            "station_kind": ds.attrs.get("station_kind"), "dwell_s": ds.attrs["dwell_s"],
            "worst": [[NAMES[int(c)] for c in row] for row in worst], "counts": regime_counts(worst),
            "diverged_cells": int(ds.attrs["diverged_cells"]), "safe_cells": int(ds["safe"].values.sum()),
            "critical_line_labels": ds.attrs.get("critical_line_labels", "")}


def markdown(res: dict) -> str:
    td = res["two_disc"]
    e = td["edges"]
    lines = ["| speed (Hz) | mean rolling wall force N̄ (N) | static bound (°) | friction estimate (°) | measured "
             "edge (°) | first inclination without backward whirl (°) |", "|---:|---:|---:|---:|---:|---:|"]
    for f, b, fb, n, a, nx in zip(e["speed_hz"], td["static_bound_deg"], td["friction_bound_deg"],
                                  td["rolling_wall_force_n"], e["edge_deg"], e["next_deg"]):
        lines.append(f"| {f:.2f} | {n:.3f} | {b:.2f} | {fb:.2f} | {'–' if not np.isfinite(a) else f'{a:.2f}'} | "
                     f"{'–' if not np.isfinite(nx) else f'{nx:.2f}'} |")
    lines += ["", "backward cells per inclination: " + str(e["backward_cells_per_inclination"]), ""]
    for c in td["claims"]:
        lines.append(f"* **{c['key']}** ({c['status']}): {c['measured']}")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-bha", action="store_true")
    args = ap.parse_args()
    logging.getLogger("distributed").setLevel(logging.ERROR)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    client, cluster = open_client(workers=args.workers)
    try:
        res = {"two_disc": two_disc(out, client)}
        if not args.skip_bha:
            res["bha"] = bha(out, client)
    finally:
        close_client(client, cluster)
    (out / "inclination_study.json").write_text(json.dumps(res, indent=1, default=float))
    (out / "inclination_study.md").write_text(markdown(res))
    print(markdown(res))


if __name__ == "__main__":
    main()
