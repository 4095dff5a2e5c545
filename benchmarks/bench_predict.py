"""Predict-only map speed against simulated map cells (issue 13).

    python benchmarks/bench_predict.py [--speeds 100] [--values 100] [--sim-cells 4] [--repeats 3]

Times the predicted map of ``drillwhirl map … --predict-only``
(:func:`drillwhirl.map.predicted_map`: the chains of the grid, then
:func:`drillwhirl.theory.predict_map`) on a speeds × unbalance grid of the two-disc
preset (0.03-0.33 Hz × ×0.25-×2.5, from rest and started rolling; best of ``--repeats``
after one warm-up), and a few simulated map cells of the same grid in the same process
(1000 s each, the map's default dwell, through :func:`drillwhirl.map.cells.run_cell`;
kernels warmed up first), and prints both rates and their ratio.

Criterion (written): the predicted 100 × 100 map (10⁴ cells) must take ≤ 5 s for each
start, measured as the CPU time of this process (``time.process_time``, best of the
repeats): on the shared 2-core development machine other jobs inflate the wall time by up
to 2×, which measures them, not this code.  The wall time is printed beside it, and
``--wall`` makes the criterion use it instead.  The script exits 1 if the criterion fails.
"""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np

TARGET_S = 5.0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=int, default=100)
    ap.add_argument("--values", type=int, default=100)
    ap.add_argument("--sim-cells", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--wall", action="store_true", help="judge the 5 s target on wall time instead of CPU time")
    a = ap.parse_args(argv)

    from drillwhirl.case import load_case
    from drillwhirl.map.params import get_parameter
    from drillwhirl.map import MapSpec, build_tasks, predicted_map
    from drillwhirl.map.cells import run_cell

    case = load_case("paper-two-disc")
    p = get_parameter("unbalance")
    values = np.linspace(0.25, 2.5, a.values)
    speeds = np.linspace(0.03, 0.33, a.speeds)
    cells = a.speeds * a.values

    def grid(initial, sp=speeds, vals=values):
        return MapSpec(case=case, speeds_hz=tuple(sp), parameter=p.name, values=tuple(vals), initial=initial)

    predicted_map(grid("quiescent", speeds[:5], values[:2]))                        # imports, first calls
    times, walls = {}, {}
    for initial in ("quiescent", "backward-whirl"):
        best, best_wall = np.inf, np.inf
        for _ in range(a.repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            ds = predicted_map(grid(initial))
            best = min(best, time.process_time() - c0)
            best_wall = min(best_wall, time.perf_counter() - t0)
        times[initial], walls[initial] = best, best_wall
        n_bw = int(np.isin(ds["predicted_worst_regime"].values, (3, 4)).sum())
        print(f"predict-only {a.speeds} x {a.values} = {cells} cells, start {initial}: {best:.2f} s CPU, "
              f"{best_wall:.2f} s wall ({cells / best_wall:,.0f} cells/s wall; {n_bw} cells in backward whirl)")
    # simulated cells of the same grid, same process
    idx = np.linspace(0, a.speeds - 1, a.sim_cells).astype(int)
    spec = MapSpec(case=case, speeds_hz=tuple(float(speeds[i]) for i in idx), parameter="unbalance",
                   values=(float(values[a.values // 2]),), dwell_s=1000.0)
    tasks, *_ = build_tasks(spec)
    run_cell(tasks[0].__class__(**{**tasks[0].__dict__, "dwell_s": 10.0}) if hasattr(tasks[0], "__dict__")
             else tasks[0])                                                        # compile / load kernels
    t0, c0 = time.perf_counter(), time.process_time()
    for t in tasks:
        run_cell(t)
    sim_wall = (time.perf_counter() - t0) / len(tasks)
    sim = (time.process_time() - c0) / len(tasks)
    print(f"simulated map cell (1000 s dwell), mean of {len(tasks)}: {sim:.2f} s CPU, {sim_wall:.2f} s wall "
          f"({1 / sim:.2f} cells/s CPU)")
    worst = max((walls if a.wall else times).values())
    ratio = (cells / max(times.values())) / (1 / sim)
    print(f"predict-only / simulated throughput (CPU): {ratio:,.0f} x")
    kind = "wall" if a.wall else "CPU"
    ok = worst <= TARGET_S
    print(f"criterion: predict-only {cells} cells <= {TARGET_S:.0f} s {kind} for each start: "
          f"{'PASS' if ok else 'FAIL'} ({worst:.2f} s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
