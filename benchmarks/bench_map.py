"""Speed of operating maps on Dask (issue 6).

(a) Cells per second with one and with two local worker processes (and serially in this
    process), on the same cells: the paper's two-disc model, 8 speeds x 5 unbalances =
    40 cells of 1000 s.  The clusters are started and warmed up (kernels compiled or
    loaded from the Numba cache) before the clock starts, so the figures are the steady
    throughput; the three configurations are run ``--repeats`` times interleaved and the
    best of each is reported (other processes on a shared machine only ever slow a run
    down); the scaling is the median over the rounds of cells/s(2 workers) / cells/s(1
    worker) measured in the same round.
(c) The method ratio (issue 14): the cells of (a) with rk4 (the reference) and with
    ``--method`` (default rk4w) on the same two local workers, interleaved ``--repeats``
    times, best of each; the ratio of cells/s, and the regime of every cell and disc
    compared.  Must: ratio ≥ 2 and every regime the same (exit status 1 otherwise).
(b) The 20 x 20 rotary speed x hook load map of the five-stabiliser string (preset
    paper-drillstring, 0.005-0.1 Hz x 2.06-3.5 MN, default dwell 4000 s) on a new
    LocalCluster of two workers, timed end to end (reduction, cluster start, warm-up,
    400 cells, assembly), as ``drillwhirl map`` does it.

    python benchmarks/bench_map.py [--skip-a] [--skip-b] [--skip-c] [--method M] [--repeats N] [--out DIR]
                                   [--json FILE]

On a shared machine the load of other processes lowers both figures; the load average
is printed with them.
"""
from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

import numpy as np


def _load() -> str:
    try:
        return " ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        return "n/a"


def part_a(tmp: str, repeats: int = 3) -> dict:
    from drillwhirl.case import load_case
    from drillwhirl.map import CellStore, MapSpec, build_tasks, compute_cells
    from drillwhirl.cluster import open_client
    from drillwhirl.map.execute import _warm, warm_up

    spec = MapSpec(case=load_case("paper-two-disc"), speeds_hz=tuple(np.linspace(0.1, 0.24, 8)),
                   parameter="unbalance", values=tuple(np.linspace(0.5, 2.5, 5)), dwell_s=1000.0)
    tasks = build_tasks(spec)[0]
    out = {"cells": len(tasks), "dwell_s": 1000.0, "repeats": repeats}
    _warm(tasks[0])                                   # this process, for the serial reference
    clients = {}
    try:
        for w in (1, 2):
            clients[w] = open_client(workers=w)
            warm_up(clients[w][0], tasks[0])
        rates = {"serial": [], 1: [], 2: []}
        for r in range(repeats):                       # interleaved, so a busy spell hits all three
            for mode in ("serial", 1, 2):
                store = CellStore(os.path.join(tmp, f"{mode}-{r}"))
                t0 = time.perf_counter()
                if mode == "serial":
                    compute_cells(tasks, store, serial=True)
                else:
                    info = compute_cells(tasks, store, client=clients[mode][0])
                    assert info["computed"] == len(tasks) and info["workers"] == mode
                rates[mode].append(len(tasks) / (time.perf_counter() - t0))
    finally:
        for w in sorted(clients, reverse=True):       # LIFO: each client restores the dask config it found
            c, cl = clients[w]
            c.close()
            cl.close()
    for mode, key in (("serial", "serial"), (1, "workers_1"), (2, "workers_2")):
        out[f"{key}_cells_per_s"] = max(rates[mode])
        out[f"{key}_cells_per_s_all"] = [round(v, 3) for v in rates[mode]]
    paired = [b / a for a, b in zip(rates[1], rates[2])]       # same round: same neighbours
    out["scaling_all"] = [round(v, 3) for v in paired]
    out["scaling_2_over_1"] = float(np.median(paired))
    out["scaling_best_of"] = out["workers_2_cells_per_s"] / out["workers_1_cells_per_s"]
    out["load_average"] = _load()
    return out


def _regimes(tasks, store) -> np.ndarray:
    """Regime code of every cell (rows in task order) and disc, from the stored reductions."""
    from drillwhirl.regime.classify import classify

    codes = []
    for t in tasks:
        r = store.load(t.key)
        codes.append(classify(r["contact_fraction"], r["whirl_hz"], r["slip_mean_m_per_s"], r["spin_mean_hz"],
                              r["spin_min_hz"], t.speed_hz, np.asarray(t.chain.radius), np.asarray(t.chain.clearance),
                              contact_onsets=r["contact_onsets"]))
    return np.array(codes)


def part_c(tmp: str, method: str, repeats: int = 3) -> dict:
    from drillwhirl.case import load_case
    from drillwhirl.cluster import open_client
    from drillwhirl.map import CellStore, MapSpec, build_tasks, compute_cells
    from drillwhirl.map.execute import warm_up

    base = dict(case=load_case("paper-two-disc"), speeds_hz=tuple(np.linspace(0.1, 0.24, 8)), parameter="unbalance",
                values=tuple(np.linspace(0.5, 2.5, 5)), dwell_s=1000.0)
    tasks = {m: build_tasks(MapSpec(**base, run={"method": m}))[0] for m in ("rk4", method)}
    rates = {m: [] for m in tasks}
    cpu = {m: [] for m in tasks}
    stores = {}
    client, cluster = open_client(workers=2)
    try:
        for m in tasks:
            warm_up(client, tasks[m][0])
        for r in range(repeats):
            for m in tasks:
                store = CellStore(os.path.join(tmp, f"c-{m}-{r}"))
                t0 = time.perf_counter()
                info = compute_cells(tasks[m], store, client=client)
                assert info["computed"] == len(tasks[m]) and info["workers"] == 2
                rates[m].append(len(tasks[m]) / (time.perf_counter() - t0))
                cpu[m].append(sum(store.load(t.key)["wall_s"] for t in tasks[m]))
                stores[m] = store
    finally:
        client.close()
        cluster.close()
    # the same cells serially in this process, CPU time (the machine is shared: wall ratios are noisy)
    from drillwhirl.map.cells import run_cell

    serial = {m: [] for m in tasks}
    for r in range(2):
        for m in tasks:
            c0 = time.process_time()
            for t in tasks[m]:
                run_cell(t)
            serial[m].append(time.process_time() - c0)
    ra, rb = _regimes(tasks["rk4"], stores["rk4"]), _regimes(tasks[method], stores[method])
    paired = [b / a for a, b in zip(rates["rk4"], rates[method])]
    return {"cells": len(tasks["rk4"]), "method": method, "rk4_cells_per_s": max(rates["rk4"]),
            "method_cells_per_s": max(rates[method]), "ratio_best_of": max(rates[method]) / max(rates["rk4"]),
            "ratio_per_round": [round(v, 3) for v in paired], "ratio_median": float(np.median(paired)),
            "cell_seconds_ratio": float(min(cpu["rk4"]) / min(cpu[method])),
            "serial_cpu_s": {m: round(min(v), 2) for m, v in serial.items()},
            "serial_cpu_ratio": float(min(serial["rk4"]) / min(serial[method])),
            "regimes_equal": bool(np.array_equal(ra, rb)), "regimes_differ": int(np.sum(ra != rb)),
            "regime_cells": int(ra.size), "load_average": _load()}


def part_b(tmp: str, outdir: str | None) -> dict:
    from drillwhirl.case import load_case
    from drillwhirl.map import MapSpec, backward_speed_range, run_map
    from drillwhirl.netcdf import write_dataset

    spec = MapSpec(case=load_case("paper-drillstring"), speeds_hz=tuple(np.linspace(0.005, 0.1, 20)),
                   parameter="hook_load", values=tuple(np.linspace(2.06e6, 3.5e6, 20)))
    t0 = time.perf_counter()
    ds = run_map(spec, os.path.join(tmp, "string.cells"), workers=2, progress=True)
    wall = time.perf_counter() - t0
    prov = json.loads(ds.attrs["provenance_json"])
    if outdir:
        write_dataset(ds, os.path.join(outdir, "bench_string_map.nc"))
    rng = backward_speed_range(ds)
    return {"cells": int(ds.attrs["n_cells"]), "dwell_s": ds.attrs["dwell_s"], "wall_s": wall,
            "cells_per_s": ds.attrs["n_cells"] / wall, "cell_compute_s": prov["cell_wall_s"],
            "safe_cells": int(ds["safe"].sum()), "backward_cells": int(rng["backward_cells"].sum()),
            "load_average": _load()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skip-a", action="store_true")
    ap.add_argument("--skip-b", action="store_true")
    ap.add_argument("--out", default=None, help="folder for the string map (bench_string_map.nc)")
    ap.add_argument("--json", default=None, help="write the figures as JSON here")
    ap.add_argument("--repeats", type=int, default=3, help="repetitions of (a) and (c)")
    ap.add_argument("--skip-c", action="store_true")
    ap.add_argument("--method", default="rk4w", help="(c): the method against rk4")
    a = ap.parse_args()
    res = {"cpu_count": os.cpu_count()}
    good = True
    with tempfile.TemporaryDirectory(prefix="bench-map-") as tmp:
        if not a.skip_a:
            r = part_a(tmp, a.repeats)
            res["a"] = r
            print(f"(a) {r['cells']} two-disc cells of {r['dwell_s']:g} s: serial {r['serial_cells_per_s']:.2f} cells/s, "
                  f"1 worker {r['workers_1_cells_per_s']:.2f} cells/s, 2 workers {r['workers_2_cells_per_s']:.2f} cells/s "
                  f"(best of {r['repeats']}) -> scaling {r['scaling_2_over_1']:.2f}x (median of the per-round ratios "
                  f"{r['scaling_all']}; load {r['load_average']})", flush=True)
        if not a.skip_c:
            r = part_c(tmp, a.method, a.repeats)
            res["c"] = r
            ok = r["ratio_median"] >= 2.0 and r["regimes_equal"]
            good &= ok
            print(f"(c) {r['cells']} two-disc cells of 1000 s on 2 workers: rk4 {r['rk4_cells_per_s']:.2f} cells/s, "
                  f"{r['method']} {r['method_cells_per_s']:.2f} cells/s (best of {a.repeats}) -> {r['ratio_median']:.2f}x "
                  f"(median of the per-round ratios {r['ratio_per_round']}; summed cell wall times "
                  f"{r['cell_seconds_ratio']:.2f}x; serially in one process, CPU {r['serial_cpu_s']} -> "
                  f"{r['serial_cpu_ratio']:.2f}x); regimes {'identical' if r['regimes_equal'] else 'DIFFER'} in "
                  f"{r['regime_cells'] - r['regimes_differ']}/{r['regime_cells']} cell-discs (load {r['load_average']})"
                  f"{'' if ok else '  -> MUST FAILS (ratio >= 2, identical regimes)'}", flush=True)
        if not a.skip_b:
            r = part_b(tmp, a.out)
            res["b"] = r
            print(f"(b) 20 x 20 string map (speed x hook load, 5 stabilisers, dwell {r['dwell_s']:g} s) on 2 workers: "
                  f"{r['wall_s']:.1f} s wall ({r['cells_per_s']:.2f} cells/s, {r['cell_compute_s']:.0f} s of cell "
                  f"compute); {r['safe_cells']} safe cells, {r['backward_cells']} with backward whirl "
                  f"(load {r['load_average']})", flush=True)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(res, fh, indent=2)
    return 0 if good else 1


if __name__ == "__main__":
    raise SystemExit(main())
