"""Speed of the five-stabiliser §3.1 sweep (issue 4).

The preset ``paper-drillstring`` at its hook load (2.1 MN), mode 1, the §3.1 programme
(0.005 → 0.04 Hz, +0.005 Hz every 500 s: 8 steps, 4000 s simulated) through the same path
as ``drillwhirl sweep`` (reduction from the FE string, mode tuning, auto step, run,
contact onsets).  Target: <= 30 s on the 2-core machine.

Printed: the wall time of the first run in the process (includes loading the compiled
kernels), of a second, warm run, and -- as a baseline measured in the same process --
the same programme with the adaptive ``dopri5`` (rtol 1e-6) and, for scale, the run at
half the automatic step; ratios against the warm rk4 run, and the contact order found by
each.  The first stabiliser to touch (250 m, the mode-1 antinode) and the onset speeds
agree between the integrators; the order of the other four, which follow within about
15 s of each other in the 0.03 Hz step, does not (see docs/reduce.md).

    python benchmarks/bench_string.py [--skip-baseline]
"""
from __future__ import annotations

import argparse
import time
import warnings


def _run(case, **over):
    from drillwhirl.study import run_case_sweep

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        ds = run_case_sweep(case, run_over=over, progress=False)
        return time.perf_counter() - t0, ds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--skip-baseline", action="store_true", help="only the rk4 runs")
    args = ap.parse_args()
    from drillwhirl.case import load_case

    case = load_case("paper-drillstring")
    rows = []
    cold, ds = _run(case)
    rows.append(("rk4 auto step, first run in process", cold, ds))
    warm, ds = _run(case)
    rows.append(("rk4 auto step, warm", warm, ds))
    dt = float(ds.attrs["dt_s"])
    if not args.skip_baseline:
        w, d = _run(case, dt_s=dt / 2)
        rows.append((f"rk4 at dt/2 = {dt / 2:.3g} s", w, d))
        w, d = _run(case, method="dopri5", rtol=1e-6)
        rows.append(("dopri5 rtol 1e-6 (baseline)", w, d))
    steps = ds.sizes["step"]
    print(f"paper-drillstring, mode {ds.attrs.get('excite_mode')}, hook load {ds.attrs['hook_load_n'] / 1e6:.3g} MN, "
          f"{steps} steps x {float(ds.dwell_s.values[0]):g} s, auto dt = {dt:.4g} s")
    print(f"{'run':40s} {'wall (s)':>9s} {'/ warm rk4':>11s} {'integrator steps':>17s}")
    for label, w, d in rows:
        print(f"{label:40s} {w:9.2f} {w / warm:11.2f} {int(d.attrs.get('solver_accepted_steps', 0)):17d}")
        print(f"    contact order: {d.attrs['contact_order_text']}")
    verdict = "OK" if cold <= 30.0 else "TOO SLOW"
    print(f"target: five-disc section 3.1 sweep <= 30 s: {cold:.2f} s (first run) -> {verdict}")


if __name__ == "__main__":
    main()
