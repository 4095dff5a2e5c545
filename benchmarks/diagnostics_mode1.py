"""Located against sampled contact diagnostics on the paper's mode-1 run-up (issue 15,
item 2): per speed step with any contact, the contact onsets, the largest wall force, the
largest radius and the contact fraction that the kernels accumulate after every step
(what the Dataset now holds) beside the values the 20 Hz output samples give (what it held
before).

    python benchmarks/diagnostics_mode1.py [--method rk4] [--steps-every K] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import math



def main(argv=None) -> int:
    from drillwhirl.case import load_case
    from drillwhirl.study import run_case_sweep
    from drillwhirl.sweep import runner
    from drillwhirl.sweep.programme import SweepSpec
    from drillwhirl.sweep.reductions import count_onsets

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--method", default="rk4")
    ap.add_argument("--steps-every", type=int, default=1)
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    sampled = []
    original = runner.reduce_step

    def spy(t, U, obs, fs, spectrum, clearance, diagnostics, analysed_s):
        """The sampled values the reductions used before (the analysed samples)."""
        i0 = min(int(math.ceil(spectrum.settle_fraction * t.size)), t.size - 8)
        fn, rho = obs["fn"][i0:], obs["rho"][i0:]
        sampled.append({"onsets": count_onsets(fn), "max_fn": fn.max(axis=0), "rho_max": rho.max(axis=0) / clearance,
                        "fraction": (fn > 0).mean(axis=0)})
        return original(t, U, obs, fs, spectrum, clearance, diagnostics, analysed_s)

    runner.reduce_step = spy
    try:
        spec = SweepSpec(start_hz=0.096, stop_hz=0.4, step_hz=0.0016 * a.steps_every, dwell_s=500.0, direction="up")
        ds = run_case_sweep(load_case("paper-two-disc"), excite_mode=1, spec=spec, run_over={"method": a.method})
    finally:
        runner.reduce_step = original
    rows = []
    print(f"mode-1 run-up ({a.method}), steps with any contact; located (now) / sampled at 20 Hz (before):")
    print(f"  {'speed Hz':>8s} {'disc':>4s} {'onsets':>13s} {'max F_n N':>17s} {'rho_max/δ':>17s} {'contact fraction':>19s}")
    for k, s in enumerate(sampled):
        for d in range(ds.sizes["disc"]):
            loc = {"onsets": float(ds.contact_onsets.values[k, d]), "max_fn": float(ds.max_normal_force_n.values[k, d]),
                   "rho_max": float(ds.rho_max_over_clearance.values[k, d]),
                   "fraction": float(ds.contact_fraction.values[k, d])}
            if loc["fraction"] == 0 and loc["onsets"] == 0 and s["max_fn"][d] == 0:
                continue
            row = {"speed_hz": float(ds.speed_hz.values[k]), "disc": d + 1, "located": loc,
                   "sampled": {kk: float(v[d]) for kk, v in s.items()}}
            rows.append(row)
            if k < 40 or loc["fraction"] < 0.99:
                print(f"  {row['speed_hz']:8.4f} {d + 1:4d} {loc['onsets']:6.0f} / {s['onsets'][d]:4.0f} "
                      f"{loc['max_fn']:8.3f} / {s['max_fn'][d]:6.3f} {loc['rho_max']:8.5f} / {s['rho_max'][d]:7.5f} "
                      f"{loc['fraction']:9.5f} / {s['fraction'][d]:7.5f}")
    tot_l = sum(r["located"]["onsets"] for r in rows)
    tot_s = sum(r["sampled"]["onsets"] for r in rows)
    print(f"  total onsets: located {tot_l:.0f}, sampled {tot_s:.0f}; steps where the sampled value said no contact "
          f"but the located one has some: {sum(1 for r in rows if r['sampled']['fraction'] == 0)}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
